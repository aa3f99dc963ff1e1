// Starting the render service: on a TCP address (render_server), or in-process only
// (the dynamics client's embedded default, tests). One code path either way: clients
// talk gRPC to the same RenderServiceImpl.
#pragma once

#include <atomic>
#include <filesystem>
#include <memory>
#include <string>

#include <grpcpp/grpcpp.h>

#include "render_server/service/render_service.h"

namespace bathyray {

struct RenderServerOptions {
  // host:port to listen on; empty means in-process only. Port 0 picks a free port.
  std::string listen_address;
  // Request threads; 0 means one per core.
  int threads = 0;
  std::filesystem::path terrains_dir;
  ServiceLimits limits;
  CameraServiceOptions camera;
};

class RenderServer {
 public:
  // Throws std::runtime_error when the address cannot be bound.
  explicit RenderServer(const RenderServerOptions& options);
  ~RenderServer();
  RenderServer(const RenderServer&) = delete;
  RenderServer& operator=(const RenderServer&) = delete;

  // A channel into this process's server with the message-size limits applied.
  std::shared_ptr<grpc::Channel> InProcessChannel();
  // The bound TCP port (0 when in-process only).
  int port() const { return port_; }
  void Wait();
  // Stops accepting calls and waits for in-flight ones (up to a deadline).
  void Shutdown();

 private:
  RenderServiceImpl service_;
  int port_ = 0;
  int max_message_bytes_ = 0;
  std::unique_ptr<grpc::Server> server_;
  std::atomic<bool> shut_down_{false};
};

// Channel arguments shared by every client of the service (message-size limits).
grpc::ChannelArguments RenderChannelArguments(int max_message_bytes);

}  // namespace bathyray
