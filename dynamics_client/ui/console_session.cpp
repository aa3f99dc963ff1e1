#include "dynamics_client/ui/console_session.h"

#include <filesystem>

#include "render_server/scene/scene_builder.h"

namespace bathyray {

std::string DefaultConsoleWwwDir() { return BATHYRAY_CONSOLE_WWW_DIR; }

ConsoleSession::ConsoleSession(const RunSetup& setup, const ConsoleSessionOptions& options) {
  BathymetryMap map;
  {
    const std::shared_ptr<const Scene> scene = BuildScene(setup.scene);
    map = RasteriseSeabed(scene->meshes(), options.map_cells);
  }
  ConsoleModelOptions model_options;
  std::filesystem::create_directories(options.out_dir);
  model_options.log_csv_path = (std::filesystem::path(options.out_dir) / "console_log.csv").string();
  model_options.control_port = options.control_port;
  model_ = std::make_unique<ConsoleModel>(setup, std::move(map), model_options);
  ConsoleServerOptions server_options;
  server_options.address = options.address;
  server_options.www_dir = options.www_dir;
  server_options.token_file = options.token_file;
  server_options.tls_cert_file = options.tls_cert_file;
  server_options.tls_key_file = options.tls_key_file;
  server_ = std::make_unique<ConsoleServer>(*model_, server_options);
}

}  // namespace bathyray
