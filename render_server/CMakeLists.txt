# The render server's layers, one static library per folder, each above the ones it
# names (tests/layering checks the includes against these):
#   scene    -> proto           bathymetry (GDAL, PROJ), meshes (CGAL) and the Embree scene, budgets
#   acoustic -> scene           sonar models over the Embree scene
#   camera   -> scene           OSMesa rasterisation, water optics
#   service  -> scene, acoustic, camera, http   the gRPC service, admission, metrics
bathyray_folder_library(scene FOLDER scene DEPENDS proto
  PUBLIC_LIBS embree
  LIBS CGAL::CGAL opencv_core opencv_imgcodecs yaml-cpp PkgConfig::GDAL PkgConfig::PROJ Threads::Threads)
bathyray_folder_library(acoustic FOLDER acoustic DEPENDS scene proto)
bathyray_folder_library(camera FOLDER camera DEPENDS scene proto
  PUBLIC_LIBS opencv_core
  LIBS PkgConfig::OSMESA opencv_imgcodecs opencv_imgproc opencv_calib3d Threads::Threads)
# Camera shaders are read at start-up; the default is the source tree's shaders/ folder
# (render_server --shaders DIR overrides it).
target_compile_definitions(bathyray_camera PRIVATE BATHYRAY_SHADERS_DIR="${PROJECT_SOURCE_DIR}/shaders")
bathyray_folder_library(service FOLDER service DEPENDS scene acoustic camera http proto
  EXCLUDE render_service_module.cpp
  PUBLIC_LIBS grpc++_reflection
  LIBS prometheus-cpp::core OpenSSL::SSL OpenSSL::Crypto Threads::Threads)

# All of the server, for the tests and benchmarks.
add_library(bathyray_render_server INTERFACE)
add_library(bathyray::render_server ALIAS bathyray_render_server)
target_link_libraries(bathyray_render_server INTERFACE bathyray_service bathyray_camera
  bathyray_acoustic bathyray_scene bathyray_http bathyray_proto)

add_executable(render_server cmd/render_server_main.cpp)
target_link_libraries(render_server PRIVATE bathyray::render_server CLI11::CLI11
  bathyray::warnings)

# libbathyray_render_service.so: the embedded render service dynamics_client loads when
# it is given no --server (proto/render_service_module.h). Next to dynamics_client in
# the build tree; only bathyray_render_service_api is exported.
add_library(bathyray_render_service MODULE service/render_service_module.cpp)
target_link_libraries(bathyray_render_service PRIVATE bathyray::render_server bathyray::warnings)
target_link_options(bathyray_render_service PRIVATE
  LINKER:--version-script=${CMAKE_CURRENT_SOURCE_DIR}/service/render_service_module.map
  LINKER:--exclude-libs,ALL LINKER:--no-undefined)
set_target_properties(bathyray_render_service PROPERTIES
  PREFIX lib OUTPUT_NAME bathyray_render_service
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/dynamics_client
  LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/service/render_service_module.map)
