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
