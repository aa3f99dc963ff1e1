# libFuzzer targets for request decoding/validation and every scene file loader.
#
# A standalone project, configured with clang (libFuzzer is a clang runtime):
#   CC=clang CXX=clang++ cmake -S tests/fuzz -B build-fuzz -G Ninja
#   ninja -C build-fuzz
# scripts/fuzz.sh does both, runs every target for a bounded time and replays the
# regression inputs. Only the sources the targets need are compiled, with
# -fsanitize=fuzzer-no-link,address,undefined; system libraries (protobuf, yaml-cpp,
# OpenCV, Embree) are used as installed, uninstrumented.
cmake_minimum_required(VERSION 3.25)
project(bathyray_fuzz LANGUAGES C CXX)

if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "tests/fuzz needs clang for libFuzzer: configure with CC=clang CXX=clang++ "
                      "(got ${CMAKE_CXX_COMPILER_ID})")
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
# Optimised, with debug info and with assertions (no NDEBUG): CGAL's preconditions and
# our debug-only checks are findings too.
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Fuzz CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_FLAGS_FUZZ "-O1 -g")
set(CMAKE_C_FLAGS_FUZZ "-O1 -g")

get_filename_component(BATHYRAY_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)

find_program(BATHYRAY_FUZZ_CCACHE ccache)
if(BATHYRAY_FUZZ_CCACHE)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${BATHYRAY_FUZZ_CCACHE})
  set(CMAKE_C_COMPILER_LAUNCHER ${BATHYRAY_FUZZ_CCACHE})
endif()

find_package(PkgConfig REQUIRED)
pkg_check_modules(GRPCPP REQUIRED IMPORTED_TARGET grpc++ protobuf)
find_package(embree 3 REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(CGAL REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs)
find_package(yaml-cpp REQUIRED)
find_package(OpenSSL REQUIRED)
find_package(Threads REQUIRED)
pkg_check_modules(GDAL REQUIRED IMPORTED_TARGET gdal)
pkg_check_modules(PROJ REQUIRED IMPORTED_TARGET proj)
find_program(BATHYRAY_PROTOC protoc REQUIRED)

# Every instrumented object: coverage for libFuzzer, ASan, UBSan; a UBSan report aborts
# like an ASan one so that the fuzzer stops on it.
set(BATHYRAY_FUZZ_FLAGS -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
    -fno-omit-frame-pointer -g)
set(BATHYRAY_FUZZ_LINK_FLAGS -fsanitize=fuzzer,address,undefined)
add_compile_options(${BATHYRAY_FUZZ_FLAGS})

# The schema, generated here (messages only: nothing fuzzed needs the gRPC stubs).
file(GLOB BATHYRAY_PROTO_FILES CONFIGURE_DEPENDS ${BATHYRAY_ROOT}/proto/bathyray/v1/*.proto)
set(BATHYRAY_PROTO_OUT ${CMAKE_CURRENT_BINARY_DIR}/gen)
file(MAKE_DIRECTORY ${BATHYRAY_PROTO_OUT})
set(BATHYRAY_PROTO_SRCS)
foreach(proto_file ${BATHYRAY_PROTO_FILES})
  get_filename_component(stem ${proto_file} NAME_WE)
  set(base ${BATHYRAY_PROTO_OUT}/bathyray/v1/${stem})
  add_custom_command(
    OUTPUT ${base}.pb.cc ${base}.pb.h
    COMMAND ${BATHYRAY_PROTOC} -I${BATHYRAY_ROOT}/proto --cpp_out=${BATHYRAY_PROTO_OUT} ${proto_file}
    DEPENDS ${proto_file} ${BATHYRAY_PROTO_FILES}
    COMMENT "protoc ${stem}.proto"
    VERBATIM)
  list(APPEND BATHYRAY_PROTO_SRCS ${base}.pb.cc ${base}.pb.h)
endforeach()
add_library(fuzz_proto_gen STATIC ${BATHYRAY_PROTO_SRCS})
target_include_directories(fuzz_proto_gen PUBLIC ${BATHYRAY_PROTO_OUT})
target_link_libraries(fuzz_proto_gen PUBLIC PkgConfig::GRPCPP)

# The project's own sources, in static libraries: each fuzzer links only the objects it
# references.
add_library(fuzz_proto STATIC
  ${BATHYRAY_ROOT}/proto/frames.cpp
  ${BATHYRAY_ROOT}/proto/proto_conversions.cpp
  ${BATHYRAY_ROOT}/proto/content_hash.cpp
  ${BATHYRAY_ROOT}/proto/message_file.cpp
  ${BATHYRAY_ROOT}/proto/text_scan.cpp
  ${BATHYRAY_ROOT}/proto/scene_upload.cpp
  ${BATHYRAY_ROOT}/proto/seabed_material.cpp
  ${BATHYRAY_ROOT}/proto/checks.cpp
  ${BATHYRAY_ROOT}/proto/number_text.cpp
  ${BATHYRAY_ROOT}/proto/ply_header.cpp
  ${BATHYRAY_ROOT}/proto/geodesy.cpp)
target_include_directories(fuzz_proto PUBLIC ${BATHYRAY_ROOT})
target_link_libraries(fuzz_proto PUBLIC fuzz_proto_gen Eigen3::Eigen OpenSSL::Crypto yaml-cpp
  PkgConfig::PROJ)

# The server sources the targets call: scene readers and builder (the two CGAL
# translation units, object_mesh and xyz_soundings, are the slow ones to compile),
# request validation and what it calls (beam patterns, signal specs, sound-speed
# profiles, side-scan ray budgets, Jerlov water names, camera params), and the acoustic
# renderers fuzz_render_request runs. One library, since these folders call each other.
file(GLOB BATHYRAY_FUZZ_ACOUSTIC_SRCS CONFIGURE_DEPENDS ${BATHYRAY_ROOT}/render_server/acoustic/*.cpp)
add_library(fuzz_server STATIC
  ${BATHYRAY_ROOT}/render_server/scene/elevation_grid.cpp
  ${BATHYRAY_ROOT}/render_server/scene/triangle_mesh.cpp
  ${BATHYRAY_ROOT}/render_server/scene/esri_ascii_grid.cpp
  ${BATHYRAY_ROOT}/render_server/scene/png_heightmap.cpp
  ${BATHYRAY_ROOT}/render_server/scene/xyz_soundings.cpp
  ${BATHYRAY_ROOT}/render_server/scene/object_mesh.cpp
  ${BATHYRAY_ROOT}/render_server/scene/terrain_loader.cpp
  ${BATHYRAY_ROOT}/render_server/scene/gdal_raster.cpp
  ${BATHYRAY_ROOT}/render_server/scene/material_map.cpp
  ${BATHYRAY_ROOT}/render_server/scene/scene_builder.cpp
  ${BATHYRAY_ROOT}/render_server/scene/scene_memory_estimate.cpp
  ${BATHYRAY_ROOT}/render_server/scene/scene.cpp
  ${BATHYRAY_ROOT}/render_server/scene/embree_scene.cpp
  ${BATHYRAY_ROOT}/render_server/service/request_validation.cpp
  ${BATHYRAY_ROOT}/render_server/camera/jerlov_water.cpp
  ${BATHYRAY_ROOT}/render_server/camera/camera_params.cpp
  ${BATHYRAY_ROOT}/render_server/camera/camera_projection.cpp
  ${BATHYRAY_FUZZ_ACOUSTIC_SRCS})
target_link_libraries(fuzz_server PUBLIC fuzz_proto embree CGAL::CGAL opencv_core opencv_imgcodecs
  yaml-cpp PkgConfig::GDAL Threads::Threads)

set(BATHYRAY_FUZZ_TARGETS
  fuzz_render_request fuzz_scene_description fuzz_message_file
  fuzz_esri_ascii fuzz_png_heightmap fuzz_png_sidecar fuzz_xyz_soundings fuzz_obj fuzz_ply fuzz_off
  fuzz_scene_memory_estimate)
foreach(target ${BATHYRAY_FUZZ_TARGETS})
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE fuzz_server)
  target_link_options(${target} PRIVATE ${BATHYRAY_FUZZ_LINK_FLAGS})
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wshadow -Werror)
endforeach()
