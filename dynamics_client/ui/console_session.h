// A run's browser console (`dynamics_client run --ui-port`): the bathymetry map of the
// run's scene (from the render service), the ConsoleModel hooked onto the run and the ConsoleServer serving it.
#pragma once

#include <memory>
#include <string>

#include "dynamics_client/mission/run_setup.h"
#include "dynamics_client/transport/render_connection.h"
#include "dynamics_client/ui/console_model.h"
#include "dynamics_client/ui/console_server.h"

namespace bathyray {

// The scene's map from the render service (DescribeSeabedMap, uploading the scene
// first). Throws std::invalid_argument for max_cells_per_side < 2 or a scene the service
// refuses, std::runtime_error when it cannot be reached.
BathymetryMap FetchBathymetryMap(RenderConnection& connection, const v1::SceneDescription& scene,
                                 int max_cells_per_side);

// The bundled page of this build (CMake: BATHYRAY_CONSOLE_WWW_DIR).
std::string DefaultConsoleWwwDir();

struct ConsoleSessionOptions {
  std::string address;   // --ui-port
  std::string www_dir;   // --ui-root
  std::string token_file;                   // --ui-token-file
  std::string tls_cert_file, tls_key_file;  // --ui-tls-cert, --ui-tls-key
  std::string out_dir;   // the black box goes to OUT/console_log.csv
  bool control_port = false;
  int map_cells = 512;   // bathymetry image, longer side
};

class ConsoleSession {
 public:
  // Asks the render service for the scene's seabed map (FetchBathymetryMap) and starts
  // serving. Throws what FetchBathymetryMap, ConsoleModel and ConsoleServer throw.
  ConsoleSession(const RunSetup& setup, RenderConnection& connection,
                 const ConsoleSessionOptions& options);

  ConsoleModel& model() { return *model_; }
  ConsoleServer& server() { return *server_; }

 private:
  std::unique_ptr<ConsoleModel> model_;
  std::unique_ptr<ConsoleServer> server_;
};

}  // namespace bathyray
