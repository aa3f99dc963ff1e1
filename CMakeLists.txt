cmake_minimum_required(VERSION 3.25)
project(bathyray VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(BATHYRAY_WERROR "Treat compiler warnings as errors (CI turns this on)" OFF)
option(BATHYRAY_BUILD_TESTS "Build the GoogleTest suite" ON)
option(BATHYRAY_BUILD_BENCH "Build the benchmarks in bench/" ON)
# The console page ships built (dynamics_client/ui/www); ON rebuilds it from its sources
# (dynamics_client/ui/web) with Node.js and the npm packages scripts/install-deps.sh
# installs. Nothing else needs Node.js or npm.
option(BATHYRAY_CONSOLE "Rebuild the browser console page from its sources (needs Node.js)" OFF)

# libbathyray_render_service.so (the embedded service dynamics_client loads) links the
# server's static libraries, so everything is position-independent.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

find_program(BATHYRAY_CCACHE ccache)
if(BATHYRAY_CCACHE)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${BATHYRAY_CCACHE})
  set(CMAKE_C_COMPILER_LAUNCHER ${BATHYRAY_CCACHE})
endif()

find_package(PkgConfig REQUIRED)
pkg_check_modules(GRPCPP REQUIRED IMPORTED_TARGET grpc++ protobuf)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(GDAL REQUIRED IMPORTED_TARGET gdal)
pkg_check_modules(PROJ REQUIRED IMPORTED_TARGET proj)
find_package(embree 3 REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(CGAL REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
# The client's PNG and JPEG files (dynamics_client/output/image_codec.h), without OpenCV.
pkg_check_modules(LIBPNG REQUIRED IMPORTED_TARGET libpng)
find_package(JPEG REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(OpenSSL REQUIRED)
find_package(prometheus-cpp CONFIG REQUIRED)
find_package(Threads REQUIRED)
# Importers of NEPTUNE and SubSim files (dynamics_client/import): VRML97, meshes, XML.
find_package(Coin CONFIG REQUIRED)
find_package(assimp REQUIRED)
find_package(pugixml REQUIRED)
find_package(civetweb CONFIG REQUIRED)  # the browser console (run --ui-port) and /metrics
find_program(BATHYRAY_PROTOC protoc REQUIRED)
find_program(BATHYRAY_GRPC_CPP_PLUGIN grpc_cpp_plugin REQUIRED)

# Warnings for our own targets only (generated and third-party code are left alone).
add_library(bathyray_warnings INTERFACE)
target_compile_options(bathyray_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
  -Wnon-virtual-dtor -Wno-missing-field-initializers $<$<BOOL:${BATHYRAY_WERROR}>:-Werror>)
add_library(bathyray::warnings ALIAS bathyray_warnings)

# One static library per source folder, named bathyray_<folder> (alias bathyray::<folder>),
# from that folder's .cpp files (RECURSE: its subfolders too). DEPENDS lists the other
# folders' targets it may use (PUBLIC: its headers include theirs), LIBS the external
# libraries (PRIVATE). The layering test (tests/layering) checks every #include against
# these declarations and the rules of the layers; it reads them from
# ${CMAKE_BINARY_DIR}/layering/targets.txt, written here.
set(BATHYRAY_LAYERING_FILE ${CMAKE_BINARY_DIR}/layering/targets.txt)
file(WRITE ${BATHYRAY_LAYERING_FILE} "")
function(bathyray_folder_library name)
  cmake_parse_arguments(ARG "RECURSE" "FOLDER" "EXCLUDE;DEPENDS;LIBS;PUBLIC_LIBS" ${ARGN})
  set(folder ${CMAKE_CURRENT_SOURCE_DIR})
  if(ARG_FOLDER)
    set(folder ${CMAKE_CURRENT_SOURCE_DIR}/${ARG_FOLDER})
  endif()
  if(ARG_RECURSE)
    file(GLOB_RECURSE srcs CONFIGURE_DEPENDS ${folder}/*.cpp)
  else()
    file(GLOB srcs CONFIGURE_DEPENDS ${folder}/*.cpp)
  endif()
  foreach(excluded ${ARG_EXCLUDE})
    list(FILTER srcs EXCLUDE REGEX "/${excluded}$")
  endforeach()
  set(target bathyray_${name})
  add_library(${target} STATIC ${srcs})
  add_library(bathyray::${name} ALIAS ${target})
  set(deps)
  foreach(dep ${ARG_DEPENDS})
    list(APPEND deps bathyray_${dep})
  endforeach()
  target_link_libraries(${target} PUBLIC ${deps} ${ARG_PUBLIC_LIBS}
                        PRIVATE ${ARG_LIBS} bathyray::warnings)
  file(RELATIVE_PATH rel ${PROJECT_SOURCE_DIR} ${folder})
  set(recurse 0)
  if(ARG_RECURSE)
    set(recurse 1)
  endif()
  string(REPLACE ";" " " deps_text "${ARG_DEPENDS}")
  file(APPEND ${BATHYRAY_LAYERING_FILE} "${name} ${rel} ${recurse} ${deps_text}\n")
endfunction()

# Installed programs find libbathyray_schema.so in ../lib/bathyray, the module beside it.
set(CMAKE_INSTALL_RPATH "$ORIGIN/../lib/bathyray;$ORIGIN")
add_subdirectory(proto)
add_subdirectory(render_server)
add_subdirectory(dynamics_client)
add_subdirectory(python)

# cmake --install: the programs in bin/, the render service module and the schema
# library in lib/bathyray/ (where dynamics_client looks for the module), the Python
# package (python/CMakeLists.txt). The camera's shaders are read from the source tree.
install(TARGETS render_server dynamics_client dynamics_client-dataset dynamics_client-import
        dynamics_client-products
        RUNTIME DESTINATION bin)
install(TARGETS bathyray_render_service bathyray_schema LIBRARY DESTINATION lib/bathyray)

# The instrument presets (dynamics_client/sensors/sensor_presets.h finds them at
# PREFIX/share/bathyray/presets beside PREFIX/bin).
install(DIRECTORY presets/ DESTINATION share/bathyray/presets FILES_MATCHING PATTERN "*.yaml")

if(BATHYRAY_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(BATHYRAY_BUILD_BENCH)
  add_subdirectory(bench)
endif()
