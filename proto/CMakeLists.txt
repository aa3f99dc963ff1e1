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

# The render service's client config (round_robin, retries), one file for every client:
# the C++ transport includes it as a string literal, the Python package ships the JSON.
set(BATHYRAY_RENDER_SERVICE_CONFIG ${CMAKE_CURRENT_SOURCE_DIR}/render_service_config.json
    CACHE INTERNAL "")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${BATHYRAY_RENDER_SERVICE_CONFIG})
file(READ ${BATHYRAY_RENDER_SERVICE_CONFIG} BATHYRAY_RENDER_SERVICE_CONFIG_JSON)
configure_file(render_service_config.inc.in
               ${BATHYRAY_PROTO_OUT}/bathyray/render_service_config.inc @ONLY)

# libbathyray_schema.so: the generated code, compiled without our warning flags. Shared,
# so that dynamics_client and the render service module it loads at run time
# (render_service_module.h) register the schema with protobuf once.
add_library(bathyray_schema SHARED ${BATHYRAY_PROTO_SRCS})
target_include_directories(bathyray_schema PUBLIC $<BUILD_INTERFACE:${BATHYRAY_PROTO_OUT}>)
target_link_libraries(bathyray_schema PUBLIC PkgConfig::GRPCPP)
set_target_properties(bathyray_schema PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

# bathyray::proto, the common layer every other target shares: frames and units
# (frames.h, vehicle_state.h, proto_conversions.h), checks (checks.h), text scanning,
# message files, content hashes and scene upload bundles, the security files, the
# sibling tools and the tools' main. It includes nothing of render_server/ or
# dynamics_client/.
bathyray_folder_library(proto
  PUBLIC_LIBS bathyray_schema Eigen3::Eigen
  LIBS OpenSSL::Crypto yaml-cpp CLI11::CLI11)
target_include_directories(bathyray_proto PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
set_source_files_properties(sibling_tool.cpp PROPERTIES COMPILE_DEFINITIONS
  BATHYRAY_TOOLS_DIR="${CMAKE_BINARY_DIR}/dynamics_client")
add_library(bathyray::common ALIAS bathyray_proto)

# bathyray::http: the civetweb endpoint of /metrics and the browser console.
add_subdirectory(http)
