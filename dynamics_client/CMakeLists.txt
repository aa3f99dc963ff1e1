# The browser console's page (ui/web, README "Browser console"): bundled with esbuild from
# the npm packages scripts/install-deps.sh installs (npm ci), into the build tree, so the
# page needs no internet. dynamics_client serves it from BATHYRAY_CONSOLE_WWW_DIR.
set(BATHYRAY_CONSOLE_WEB ${CMAKE_CURRENT_SOURCE_DIR}/ui/web)
set(BATHYRAY_CONSOLE_WWW_DIR ${CMAKE_BINARY_DIR}/console_www)
find_program(BATHYRAY_NODE node REQUIRED)
if(NOT EXISTS ${BATHYRAY_CONSOLE_WEB}/node_modules/esbuild/package.json)
  message(FATAL_ERROR "${BATHYRAY_CONSOLE_WEB}/node_modules is missing or incomplete: run "
                      "scripts/install-deps.sh (it runs npm ci there)")
endif()
file(GLOB_RECURSE BATHYRAY_CONSOLE_WEB_SRCS CONFIGURE_DEPENDS
  ${BATHYRAY_CONSOLE_WEB}/src/* ${BATHYRAY_CONSOLE_WEB}/public/*)
add_custom_command(
  OUTPUT ${BATHYRAY_CONSOLE_WWW_DIR}/index.html
  COMMAND ${BATHYRAY_NODE} ${BATHYRAY_CONSOLE_WEB}/build.mjs --out ${BATHYRAY_CONSOLE_WWW_DIR}
  WORKING_DIRECTORY ${BATHYRAY_CONSOLE_WEB}
  DEPENDS ${BATHYRAY_CONSOLE_WEB_SRCS} ${BATHYRAY_CONSOLE_WEB}/build.mjs
          ${BATHYRAY_CONSOLE_WEB}/index.html ${BATHYRAY_CONSOLE_WEB}/console.css
          ${BATHYRAY_CONSOLE_WEB}/package-lock.json
  COMMENT "console page (esbuild)"
  VERBATIM)
add_custom_target(console_www ALL DEPENDS ${BATHYRAY_CONSOLE_WWW_DIR}/index.html)

# bathyray::dynamics_client: Fossen 6-DOF vehicle, actuators, sensors scheduling,
# scenario files, transport to render servers (or the embedded service), writers.
file(GLOB_RECURSE BATHYRAY_CLIENT_SRCS CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/dynamics/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/actuators/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/environment/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/sensors/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/mission/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/guidance/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/transport/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/output/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/import/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/dataset/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/control/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/ui/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/cmd/*.cpp)
list(FILTER BATHYRAY_CLIENT_SRCS EXCLUDE REGEX ".*/cmd/dynamics_client_main\\.cpp$")
list(FILTER BATHYRAY_CLIENT_SRCS EXCLUDE REGEX ".*/control/example_controller_main\\.cpp$")

add_library(bathyray_dynamics_client STATIC ${BATHYRAY_CLIENT_SRCS})
add_library(bathyray::dynamics_client ALIAS bathyray_dynamics_client)
target_link_libraries(bathyray_dynamics_client
  PUBLIC bathyray::proto
  PRIVATE bathyray::render_server CLI11::CLI11 nlohmann_json::nlohmann_json Threads::Threads
          opencv_core opencv_imgcodecs opencv_imgproc Coin::Coin assimp::assimp pugixml::pugixml
          civetweb::civetweb PkgConfig::LIBPNG JPEG::JPEG bathyray::warnings)
target_compile_definitions(bathyray_dynamics_client PRIVATE
  BATHYRAY_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  BATHYRAY_CONSOLE_WWW_DIR="${BATHYRAY_CONSOLE_WWW_DIR}")

add_executable(dynamics_client cmd/dynamics_client_main.cpp)
target_link_libraries(dynamics_client PRIVATE bathyray::dynamics_client bathyray::warnings)
add_dependencies(dynamics_client console_www)

# A controller in another process for the control port (control/control_port.h):
# holds a depth and follows waypoints from the port's sensor readings alone.
add_executable(example_controller control/example_controller_main.cpp)
target_link_libraries(example_controller PRIVATE bathyray::proto CLI11::CLI11 bathyray::warnings)
