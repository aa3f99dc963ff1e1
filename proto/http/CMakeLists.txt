# bathyray::http: a civetweb HTTP endpoint with the gRPC service's protections (token,
# TLS), shared by render_server's /metrics and dynamics_client's browser console.
bathyray_folder_library(http DEPENDS proto LIBS civetweb::civetweb OpenSSL::SSL OpenSSL::Crypto)
target_link_libraries(bathyray_http PRIVATE ${CMAKE_DL_LIBS})

# OpenSSL 3 compat shim for civetweb's TLS (civetweb_tls_shim.c says why): a libssl.so
# with SONAME "libssl.so" over libssl.so.3, in a folder of its own so that it never
# stands in for OpenSSL at link time. http_endpoint.cpp dlopens it by this path (or
# $BATHYRAY_CIVETWEB_TLS_SHIM) before civetweb initialises TLS.
set(BATHYRAY_CIVETWEB_TLS_SHIM_DIR ${CMAKE_BINARY_DIR}/lib/civetweb_tls)
add_library(bathyray_civetweb_tls_shim SHARED civetweb_tls_shim.c)
target_link_libraries(bathyray_civetweb_tls_shim PRIVATE OpenSSL::SSL OpenSSL::Crypto)
# Both in DT_NEEDED even where the toolchain links --as-needed (the shim calls libssl only).
target_link_options(bathyray_civetweb_tls_shim PRIVATE LINKER:--no-as-needed)
set_target_properties(bathyray_civetweb_tls_shim PROPERTIES
  OUTPUT_NAME ssl PREFIX lib SUFFIX .so
  LIBRARY_OUTPUT_DIRECTORY ${BATHYRAY_CIVETWEB_TLS_SHIM_DIR})
set_source_files_properties(http_endpoint.cpp PROPERTIES COMPILE_DEFINITIONS
  BATHYRAY_CIVETWEB_TLS_SHIM_PATH="$<TARGET_FILE:bathyray_civetweb_tls_shim>")
# Whatever links the endpoint needs the shim built too.
add_dependencies(bathyray_http bathyray_civetweb_tls_shim)
