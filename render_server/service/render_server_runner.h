// Starting the render service: on a TCP address (render_server), or in-process only
// (the dynamics client's embedded default, tests). One code path either way: clients
// talk gRPC to the same RenderServiceImpl.
#pragma once

#include <atomic>
#include <chrono>
#include <filesystem>
#include <memory>
#include <string>

#include <grpcpp/grpcpp.h>

#include "render_server/service/render_service.h"
#include "render_server/service/server_security.h"

namespace bathyray {

class ServerMetrics;

struct RenderServerOptions {
  // host:port to listen on; empty means in-process only. Port 0 picks a free port.
  std::string listen_address;
  // Render worker threads; 0 means one per core. gRPC's own threads only hand over.
  int threads = 0;
  std::filesystem::path terrains_dir;
  ServiceLimits limits;
  CameraServiceOptions camera;
  // Requests waiting for a worker, over all calls (beyond: RESOURCE_EXHAUSTED, or a
  // stream waits).
  size_t max_queued = 256;
  // Requests read from one stream and not yet answered.
  size_t stream_window = 32;
  // The process's memory ceiling (--memory-limit-mb); 0: DefaultMemoryLimitBytes().
  uint64_t memory_limit_bytes = 0;
  // The scene budget, part of the ceiling (--scene-cache-mb); 0: half of it, <= 4 GiB.
  uint64_t scene_cache_bytes = 0;
  // How the scene budget is set, named in its errors (render_service.h).
  std::string scene_budget_name = "--scene-cache-mb";
  // "HOST:PORT", or "PORT" for 127.0.0.1:PORT, of the Prometheus GET /metrics endpoint;
  // empty: none. It takes the service's security below: the token as "Authorization:
  // Bearer", and HTTPS with the same certificate, key and client CA (http_endpoint.h).
  std::string metrics_address;
  // TLS and the shared token (server_security.h).
  ServerSecurityOptions security;
  // How long Shutdown() lets in-flight calls finish before cancelling them.
  std::chrono::milliseconds drain_timeout{30000};
};

class RenderServer {
 public:
  // Throws std::runtime_error when an address cannot be bound, a TLS/token file is
  // unusable (naming it), or /metrics would need TLS that civetweb cannot do;
  // std::invalid_argument when the memory limit cannot hold the scene budget and the
  // requests (render_service.h).
  explicit RenderServer(const RenderServerOptions& options);
  ~RenderServer();
  RenderServer(const RenderServer&) = delete;
  RenderServer& operator=(const RenderServer&) = delete;

  // A channel into this process's server with the message-size limits applied.
  std::shared_ptr<grpc::Channel> InProcessChannel();
  // The bound TCP port (0 when in-process only).
  int port() const { return port_; }
  // The bound metrics port (0 when none).
  int metrics_port() const;
  // "http(s)://HOST:PORT/metrics" ("" when none).
  std::string metrics_url() const;
  void Wait();
  // Drains: health turns NOT_SERVING, streams stop taking requests and end with
  // UNAVAILABLE once their in-flight frames are answered, no new calls are accepted;
  // after drain_timeout what is left is cancelled.
  void Shutdown();
  RenderServiceImpl& service() { return *service_; }

 private:
  std::unique_ptr<ServerMetrics> metrics_;
  std::unique_ptr<RenderServiceImpl> service_;
  int port_ = 0;
  int max_message_bytes_ = 0;  // sent (a camera frame), and the in-process channel's
  int max_receive_bytes_ = 0;  // received from a client
  std::chrono::milliseconds drain_timeout_;
  std::unique_ptr<grpc::Server> server_;
  std::atomic<bool> shut_down_{false};
};

// Channel arguments shared by every client of the service (message-size limits).
grpc::ChannelArguments RenderChannelArguments(int max_message_bytes);

}  // namespace bathyray
