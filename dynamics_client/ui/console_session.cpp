#include "dynamics_client/ui/console_session.h"

#include <filesystem>

#include <stdexcept>

#include "dynamics_client/transport/scene_calls.h"
#include "proto/scene_upload.h"

namespace bathyray {

std::string DefaultConsoleWwwDir() { return BATHYRAY_CONSOLE_WWW_DIR; }

BathymetryMap FetchBathymetryMap(RenderConnection& connection, const v1::SceneDescription& scene,
                                 int max_cells_per_side) {
  if (max_cells_per_side < 2) {
    throw std::invalid_argument("bathymetry map: max_cells_per_side must be >= 2, got " +
                                std::to_string(max_cells_per_side));
  }
  const std::vector<v1::SceneUploadChunk> chunks = ChunkSceneBundle(scene, ComputeSceneId(scene));
  v1::SeabedMap map;
  const grpc::Status status =
      FetchSeabedMap(connection, chunks, static_cast<uint32_t>(max_cells_per_side), &map);
  if (!status.ok()) {
    const std::string message = "bathymetry map of the console (DescribeSeabedMap on " +
                                connection.description() + "): " + status.error_message();
    if (status.error_code() == grpc::StatusCode::UNAVAILABLE ||
        status.error_code() == grpc::StatusCode::DEADLINE_EXCEEDED) {
      throw std::runtime_error(message);
    }
    throw std::invalid_argument(message);
  }
  return BathymetryMapFromProto(map);
}

ConsoleSession::ConsoleSession(const RunSetup& setup, RenderConnection& connection,
                               const ConsoleSessionOptions& options) {
  BathymetryMap map = FetchBathymetryMap(connection, setup.scene, options.map_cells);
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
