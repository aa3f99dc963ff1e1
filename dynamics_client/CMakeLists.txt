# The dynamics client's layers, one static library per folder; each may use only the
# folders it names (tests/layering checks every #include against these, and that no
# core client target reaches render_server/):
#   output                       CSV, sensor logs and images (libpng, libjpeg)
#   environment, actuators       currents and water; thrusters, motors, fins
#   dynamics                     Fossen 6-DOF vehicle model and plant
#   sensors                      internal sensors and the rendered sensors' requests
#   guidance                     autopilots, line-of-sight guidance, survey patterns
#   control                      the control port (gRPC VehicleService) and setpoints
#   transport                    render servers, or the embedded service module
#   mission                      scenario files and the run
#   ui                           the browser console (civetweb)
#   cmd                          the command line of the thin dynamics_client
# and three products on top, each its own executable reached git-style through the same
# command line (proto/sibling_tool.h):
#   dataset  -> dynamics_client-dataset   (uses render_server's scene and camera)
#   import   -> dynamics_client-import    (Coin, Assimp, OpenCV, pugixml)
#   products -> dynamics_client-products  (GDAL: a run's GeoTIFF mosaic and bathymetry)
bathyray_folder_library(output FOLDER output DEPENDS proto LIBS PkgConfig::LIBPNG JPEG::JPEG)
bathyray_folder_library(environment FOLDER environment DEPENDS proto)
bathyray_folder_library(actuators FOLDER actuators DEPENDS proto)
bathyray_folder_library(dynamics FOLDER dynamics DEPENDS actuators environment proto)
bathyray_folder_library(sensors FOLDER sensors RECURSE DEPENDS dynamics output proto)
# The instrument presets' last-resort folder: the source tree's (sensor_presets.h).
set_source_files_properties(sensors/sensor_presets.cpp PROPERTIES COMPILE_DEFINITIONS
  BATHYRAY_PRESETS_SOURCE_DIR="${PROJECT_SOURCE_DIR}/presets")
bathyray_folder_library(guidance FOLDER guidance DEPENDS dynamics actuators environment proto)
bathyray_folder_library(control FOLDER control DEPENDS guidance dynamics actuators proto
  EXCLUDE example_controller_main.cpp
  LIBS Threads::Threads)
bathyray_folder_library(transport FOLDER transport DEPENDS proto LIBS ${CMAKE_DL_LIBS})
target_compile_definitions(bathyray_transport PRIVATE
  BATHYRAY_RENDER_SERVICE_MODULE_DIR="${CMAKE_BINARY_DIR}/dynamics_client")
bathyray_folder_library(mission FOLDER mission
  DEPENDS control guidance sensors dynamics actuators environment output transport proto
  LIBS nlohmann_json::nlohmann_json Threads::Threads)
target_compile_definitions(bathyray_mission PRIVATE BATHYRAY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The console page: shipped built in ui/www (served from there by default); with
# -DBATHYRAY_CONSOLE=ON it is rebuilt from ui/web with esbuild into the build tree.
set(BATHYRAY_CONSOLE_WWW_DIR ${CMAKE_CURRENT_SOURCE_DIR}/ui/www)
if(BATHYRAY_CONSOLE)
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
endif()
bathyray_folder_library(ui FOLDER ui DEPENDS mission control guidance actuators output transport http proto
  LIBS civetweb::civetweb nlohmann_json::nlohmann_json Threads::Threads)
target_compile_definitions(bathyray_ui PRIVATE BATHYRAY_CONSOLE_WWW_DIR="${BATHYRAY_CONSOLE_WWW_DIR}")
if(BATHYRAY_CONSOLE)
  add_dependencies(bathyray_ui console_www)
endif()

bathyray_folder_library(cmd FOLDER cmd DEPENDS ui mission control sensors output transport proto
  EXCLUDE dynamics_client_main.cpp
  LIBS CLI11::CLI11)

# The products above the flight simulator.
bathyray_folder_library(dataset FOLDER dataset DEPENDS mission output transport scene acoustic camera proto
  EXCLUDE dataset_main.cpp
  LIBS PkgConfig::GDAL CLI11::CLI11 nlohmann_json::nlohmann_json Threads::Threads)
target_compile_definitions(bathyray_dataset PRIVATE BATHYRAY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
bathyray_folder_library(import FOLDER import DEPENDS mission dynamics output scene proto
  EXCLUDE import_main.cpp
  LIBS CLI11::CLI11 Coin::Coin assimp::assimp pugixml::pugixml opencv_core opencv_imgcodecs
       opencv_imgproc)
bathyray_folder_library(products FOLDER products DEPENDS proto
  EXCLUDE products_main.cpp
  LIBS PkgConfig::GDAL nlohmann_json::nlohmann_json)

# The thin client a vehicle runs: flying, the console, the control port and talking to
# a farm. No renderer: with no --server it loads libbathyray_render_service.so.
add_executable(dynamics_client cmd/dynamics_client_main.cpp)
target_link_libraries(dynamics_client PRIVATE bathyray::cmd bathyray::warnings)
# The module and the tools it runs are built with it.
add_dependencies(dynamics_client bathyray_render_service dynamics_client-dataset
  dynamics_client-import dynamics_client-products)

add_executable(dynamics_client-dataset dataset/dataset_main.cpp)
target_link_libraries(dynamics_client-dataset PRIVATE bathyray::dataset CLI11::CLI11 bathyray::warnings)
add_executable(dynamics_client-import import/import_main.cpp)
target_link_libraries(dynamics_client-import PRIVATE bathyray::import CLI11::CLI11 bathyray::warnings)
add_executable(dynamics_client-products products/products_main.cpp)
target_link_libraries(dynamics_client-products PRIVATE bathyray::products CLI11::CLI11 bathyray::warnings)

# All of the client, for the tests and benchmarks.
add_library(bathyray_dynamics_client INTERFACE)
add_library(bathyray::dynamics_client ALIAS bathyray_dynamics_client)
target_link_libraries(bathyray_dynamics_client INTERFACE bathyray_cmd bathyray_ui bathyray_dataset
  bathyray_import bathyray_products bathyray_mission bathyray_transport bathyray_control bathyray_guidance
  bathyray_sensors bathyray_dynamics bathyray_actuators bathyray_environment bathyray_output
  bathyray_proto)

# A controller in another process for the control port (control/control_port.h):
# holds a depth and follows waypoints from the port's sensor readings alone.
add_executable(example_controller control/example_controller_main.cpp)
target_link_libraries(example_controller PRIVATE bathyray::proto CLI11::CLI11 bathyray::warnings)
