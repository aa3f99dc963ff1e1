# bathyray::proto: the one schema (generated protobuf/gRPC code) plus the frame
# conventions every other target shares (frames.h, proto_conversions.h).
file(GLOB BATHYRAY_PROTO_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bathyray/v1/*.proto)
set(BATHYRAY_PROTO_OUT ${CMAKE_CURRENT_BINARY_DIR}/gen)
file(MAKE_DIRECTORY ${BATHYRAY_PROTO_OUT})

set(BATHYRAY_PROTO_SRCS)
foreach(proto_file ${BATHYRAY_PROTO_FILES})
  get_filename_component(stem ${proto_file} NAME_WE)
  set(base ${BATHYRAY_PROTO_OUT}/bathyray/v1/${stem})
  set(outputs ${base}.pb.cc ${base}.pb.h)
  set(grpc_flags)
  if(stem STREQUAL "render_service" OR stem STREQUAL "vehicle_service")
    list(APPEND outputs ${base}.grpc.pb.cc ${base}.grpc.pb.h)
    set(grpc_flags --grpc_out=${BATHYRAY_PROTO_OUT} --plugin=protoc-gen-grpc=${BATHYRAY_GRPC_CPP_PLUGIN})
  endif()
  add_custom_command(
    OUTPUT ${outputs}
    COMMAND ${BATHYRAY_PROTOC} -I${CMAKE_CURRENT_SOURCE_DIR} --cpp_out=${BATHYRAY_PROTO_OUT}
            ${grpc_flags} ${proto_file}
    DEPENDS ${proto_file} ${BATHYRAY_PROTO_FILES}
    COMMENT "protoc ${stem}.proto"
    VERBATIM)
  list(APPEND BATHYRAY_PROTO_SRCS ${outputs})
endforeach()

# Generated code, compiled without our warning flags.
add_library(bathyray_proto_gen STATIC ${BATHYRAY_PROTO_SRCS})
target_include_directories(bathyray_proto_gen PUBLIC $<BUILD_INTERFACE:${BATHYRAY_PROTO_OUT}>)
target_link_libraries(bathyray_proto_gen PUBLIC PkgConfig::GRPCPP)

add_library(bathyray_proto STATIC frames.cpp proto_conversions.cpp content_hash.cpp message_file.cpp)
add_library(bathyray::proto ALIAS bathyray_proto)
target_include_directories(bathyray_proto PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(bathyray_proto
  PUBLIC bathyray_proto_gen Eigen3::Eigen
  PRIVATE OpenSSL::Crypto yaml-cpp bathyray::warnings)
