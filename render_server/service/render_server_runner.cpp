#include "render_server/service/render_server_runner.h"

#include <algorithm>
#include <chrono>
#include <limits>
#include <stdexcept>
#include <thread>

#include <grpcpp/ext/proto_server_reflection_plugin.h>
#include <grpcpp/health_check_service_interface.h>
#include <grpcpp/resource_quota.h>

#include "render_server/service/server_metrics.h"

namespace bathyray {

grpc::ChannelArguments RenderChannelArguments(int max_message_bytes) {
  grpc::ChannelArguments args;
  args.SetMaxReceiveMessageSize(max_message_bytes);
  args.SetMaxSendMessageSize(max_message_bytes);
  return args;
}

namespace {

RenderServiceOptions ServiceOptions(const RenderServerOptions& options, ServerMetrics* metrics) {
  RenderServiceOptions service;
  service.terrains_dir = options.terrains_dir;
  service.limits = options.limits;
  service.camera = options.camera;
  service.worker_threads = options.threads;
  service.max_queued = options.max_queued;
  service.stream_window = options.stream_window;
  service.memory_limit_bytes = options.memory_limit_bytes;
  service.scene_cache_bytes = options.scene_cache_bytes;
  service.scene_budget_name = options.scene_budget_name;
  service.token = LoadToken(options.security.token_file);
  service.metrics = metrics;
  // One GL context per worker unless told otherwise.
  if (service.camera.gl_contexts == 0) {
    service.camera.gl_contexts =
        options.threads > 0 ? options.threads
                            : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  }
  return service;
}

// /metrics takes the gRPC service's token and TLS files.
HttpEndpointOptions MetricsEndpoint(const RenderServerOptions& options) {
  HttpEndpointOptions endpoint;
  endpoint.address = options.metrics_address;
  if (endpoint.address.empty()) return endpoint;
  endpoint.token = LoadToken(options.security.token_file);
  endpoint.tls_cert_file = options.security.tls_cert_file;
  endpoint.tls_key_file = options.security.tls_key_file;
  endpoint.tls_client_ca_file = options.security.tls_client_ca_file;
  endpoint.served = "/metrics";
  endpoint.address_flag = "--metrics-port/--metrics-listen";
  return endpoint;
}

}  // namespace

RenderServer::RenderServer(const RenderServerOptions& options)
    : metrics_(std::make_unique<ServerMetrics>(MetricsEndpoint(options))),
      service_(std::make_unique<RenderServiceImpl>(ServiceOptions(options, metrics_.get()))),
      // Large enough for the largest camera frame the limits allow, and no more than an
      // eighth of the memory ceiling: gRPC holds a message whole before a handler sees it.
      max_message_bytes_(static_cast<int>(std::min<uint64_t>(
          {std::max<uint64_t>(static_cast<uint64_t>(options.limits.max_message_bytes),
                              CameraMessageBytes(options.limits.max_camera_pixels)),
           service_->memory_ceiling().limit_bytes() / 8,
           static_cast<uint64_t>(std::numeric_limits<int>::max())}))),
      // What one request may be: gRPC parses it before any handler can admit it, on as
      // many threads as calls arrive at once, and a parsed message can take several
      // times its wire size. Frames are small and scenes come in 1 MiB upload chunks, so
      // 1/64 of the ceiling (at least 4 MiB) keeps a burst of large calls bounded.
      max_receive_bytes_(static_cast<int>(std::clamp<uint64_t>(service_->memory_ceiling().limit_bytes() / 64,
                                                               std::min<uint64_t>(4u << 20, max_message_bytes_),
                                                               static_cast<uint64_t>(max_message_bytes_)))),
      drain_timeout_(options.drain_timeout) {
  grpc::EnableDefaultHealthCheckService(true);
  // Server reflection (grpc.reflection.v1alpha), so grpc_cli and grpcurl can list and
  // call the service without the .proto files.
  grpc::reflection::InitProtoReflectionServerBuilderPlugin();
  grpc::ServerBuilder builder;
  // gRPC's threads only read, hand over and write; the workers render. An open stream
  // holds one thread, so allow many.
  builder.SetSyncServerOption(grpc::ServerBuilder::SyncServerOption::MIN_POLLERS, 1);
  builder.SetSyncServerOption(grpc::ServerBuilder::SyncServerOption::MAX_POLLERS, 4);
  grpc::ResourceQuota quota("render_server");
  quota.SetMaxThreads(512);
  // gRPC's own buffers (reads in flight) within a quarter of the ceiling: beyond it gRPC
  // reclaims memory (ends calls) instead of growing.
  quota.Resize(static_cast<size_t>(service_->memory_ceiling().limit_bytes() / 4));
  builder.SetResourceQuota(quota);
  builder.SetMaxReceiveMessageSize(max_receive_bytes_);
  builder.SetMaxSendMessageSize(max_message_bytes_);
  if (!options.listen_address.empty()) {
    builder.AddListeningPort(options.listen_address, MakeServerCredentials(options.security),
                             &port_);
  }
  builder.RegisterService(service_.get());
  server_ = builder.BuildAndStart();
  if (!server_ || (!options.listen_address.empty() && port_ == 0)) {
    throw std::runtime_error("render_server: cannot listen on '" + options.listen_address + "'");
  }
  auto* health = server_->GetHealthCheckService();
  if (health != nullptr) {
    health->SetServingStatus(true);
    health->SetServingStatus("bathyray.v1.RenderService", true);
  }
  metrics_->SetServing(true);
}

int RenderServer::metrics_port() const { return metrics_->port(); }

std::string RenderServer::metrics_url() const { return metrics_->url(); }

RenderServer::~RenderServer() { Shutdown(); }

std::shared_ptr<grpc::Channel> RenderServer::InProcessChannel() {
  return server_->experimental().InProcessChannelWithInterceptors(
      RenderChannelArguments(max_message_bytes_), {});
}

void RenderServer::Wait() { server_->Wait(); }

void RenderServer::Shutdown() {
  if (!server_ || shut_down_.exchange(true)) return;
  if (auto* health = server_->GetHealthCheckService()) health->SetServingStatus(false);
  metrics_->SetServing(false);
  service_->StartDraining();
  server_->Shutdown(std::chrono::system_clock::now() + drain_timeout_);
}

}  // namespace bathyray
