// The client's link to a render service: remote servers over TCP, or, with no server
// given, the render service embedded in this process behind gRPC's in-process
// channel. Either way the client speaks the same RenderService stub.
//
// Several servers share one channel balanced by gRPC's round_robin policy, with a
// retry policy for UNAVAILABLE and HTTP/2 keepalive, so a dead server is noticed and
// skipped and one that returns is used again; a DNS name resolving to several
// addresses is balanced the same way.
#pragma once

#include <chrono>
#include <memory>
#include <string>
#include <utility>

#include <grpcpp/grpcpp.h>

#include "bathyray/v1/render_service.grpc.pb.h"
#include "dynamics_client/transport/channel_credentials.h"

namespace bathyray {

class EmbeddedRenderService;

class RenderConnection {
 public:
  // servers: "" for the embedded service, else "host:port[,host:port...]" or one DNS
  // name. Several addresses must be IP literals. Throws std::invalid_argument for a
  // malformed list, std::runtime_error for unusable TLS/token files (naming them).
  static std::unique_ptr<RenderConnection> Open(const std::string& servers,
                                                const ChannelSecurityOptions& security = {});
  ~RenderConnection();

  v1::RenderService::Stub& stub() { return *stub_; }
  bool embedded() const { return embedded_ != nullptr; }
  const std::string& description() const { return description_; }
  // Throws std::runtime_error naming the servers when none of them accepts a
  // connection within `timeout` (a run fails clearly instead of failing every frame).
  void WaitUntilReachable(std::chrono::milliseconds timeout) const;
  // Adds what every call carries (the shared token).
  void PrepareContext(grpc::ClientContext* context) const;
  // Streams worth keeping open: two per server address (one for the embedded service).
  size_t suggested_lanes() const;
  size_t server_count() const { return server_count_; }
  // The embedded service's render workers: wall seconds spent rendering (summed over
  // workers) and their number; {0, 0} for remote servers (scrape their /metrics).
  std::pair<double, int> EmbeddedWorkerBusy() const;

 private:
  RenderConnection() = default;
  std::unique_ptr<EmbeddedRenderService> embedded_;
  std::shared_ptr<grpc::Channel> channel_;
  std::unique_ptr<v1::RenderService::Stub> stub_;
  std::string description_;
  std::string token_;
  size_t server_count_ = 1;
};

// The gRPC target for a server list, e.g. "ipv4:10.0.0.1:5000,10.0.0.2:5000".
std::string ChannelTargetForServers(const std::string& servers);

// The channel's service config: round_robin, and retries of UNAVAILABLE for every
// RenderService method.
std::string RenderServiceConfigJson();

}  // namespace bathyray
