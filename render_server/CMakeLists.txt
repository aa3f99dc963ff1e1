# bathyray::render_server: scene store (CGAL -> Embree), acoustic sensors, the gRPC
# service. The render_server executable is a thin main over it.
file(GLOB_RECURSE BATHYRAY_RENDER_SRCS CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/scene/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/acoustic/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/camera/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/service/*.cpp)

add_library(bathyray_render_server STATIC ${BATHYRAY_RENDER_SRCS})
add_library(bathyray::render_server ALIAS bathyray_render_server)
target_link_libraries(bathyray_render_server
  PUBLIC bathyray::proto embree grpc++_reflection
  PRIVATE CGAL::CGAL opencv_core opencv_imgcodecs yaml-cpp Threads::Threads bathyray::warnings
          PkgConfig::OSMESA opencv_imgproc opencv_calib3d
          prometheus-cpp::core civetweb::civetweb OpenSSL::SSL OpenSSL::Crypto)
# Camera shaders are read at start-up; the default is the source tree's shaders/ folder
# (render_server --shaders DIR overrides it).
target_compile_definitions(bathyray_render_server
  PRIVATE BATHYRAY_SHADERS_DIR="${PROJECT_SOURCE_DIR}/shaders")

add_executable(render_server cmd/render_server_main.cpp)
target_link_libraries(render_server PRIVATE bathyray::render_server CLI11::CLI11
  bathyray::warnings)

# OpenSSL 3 compat shim for civetweb's TLS (service/civetweb_tls_shim.c says why): a
# libssl.so with SONAME "libssl.so" over libssl.so.3, in a folder of its own so that it
# never stands in for OpenSSL at link time. http_endpoint.cpp dlopens it by this path
# (or $BATHYRAY_CIVETWEB_TLS_SHIM) before civetweb initialises TLS.
set(BATHYRAY_CIVETWEB_TLS_SHIM_DIR ${CMAKE_BINARY_DIR}/lib/civetweb_tls)
add_library(bathyray_civetweb_tls_shim SHARED service/civetweb_tls_shim.c)
target_link_libraries(bathyray_civetweb_tls_shim PRIVATE OpenSSL::SSL OpenSSL::Crypto)
# Both in DT_NEEDED even where the toolchain links --as-needed (the shim calls libssl only).
target_link_options(bathyray_civetweb_tls_shim PRIVATE LINKER:--no-as-needed)
set_target_properties(bathyray_civetweb_tls_shim PROPERTIES
  OUTPUT_NAME ssl PREFIX lib SUFFIX .so
  LIBRARY_OUTPUT_DIRECTORY ${BATHYRAY_CIVETWEB_TLS_SHIM_DIR})
set_source_files_properties(service/http_endpoint.cpp PROPERTIES COMPILE_DEFINITIONS
  BATHYRAY_CIVETWEB_TLS_SHIM_PATH="$<TARGET_FILE:bathyray_civetweb_tls_shim>")
# Everything that links the static library (render_server, dynamics_client, the tests)
# needs the shim built too.
add_dependencies(bathyray_render_server bathyray_civetweb_tls_shim)
add_dependencies(render_server bathyray_civetweb_tls_shim)
