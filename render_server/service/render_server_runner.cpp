#include "render_server/service/render_server_runner.h"

#include <algorithm>
#include <chrono>
#include <limits>
#include <stdexcept>
#include <thread>

#include <grpcpp/ext/proto_server_reflection_plugin.h>
#include <grpcpp/health_check_service_interface.h>
#include <grpcpp/resource_quota.h>

namespace bathyray {

grpc::ChannelArguments RenderChannelArguments(int max_message_bytes) {
  grpc::ChannelArguments args;
  args.SetMaxReceiveMessageSize(max_message_bytes);
  args.SetMaxSendMessageSize(max_message_bytes);
  return args;
}

RenderServer::RenderServer(const RenderServerOptions& options)
    : service_(options.terrains_dir, options.limits, options.camera),
      // Large enough for the largest camera frame the limits allow.
      max_message_bytes_(static_cast<int>(std::min<uint64_t>(
          std::max<uint64_t>(static_cast<uint64_t>(options.limits.max_message_bytes),
                             CameraMessageBytes(options.limits.max_camera_pixels)),
          static_cast<uint64_t>(std::numeric_limits<int>::max())))) {
  grpc::EnableDefaultHealthCheckService(true);
  // Server reflection (grpc.reflection.v1alpha), so grpc_cli and grpcurl can list and
  // call the service without the .proto files.
  grpc::reflection::InitProtoReflectionServerBuilderPlugin();
  grpc::ServerBuilder builder;
  const int threads = options.threads > 0
                          ? options.threads
                          : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  builder.SetSyncServerOption(grpc::ServerBuilder::SyncServerOption::MIN_POLLERS, 1);
  builder.SetSyncServerOption(grpc::ServerBuilder::SyncServerOption::MAX_POLLERS, threads);
  builder.SetMaxReceiveMessageSize(max_message_bytes_);
  builder.SetMaxSendMessageSize(max_message_bytes_);
  if (!options.listen_address.empty()) {
    builder.AddListeningPort(options.listen_address, grpc::InsecureServerCredentials(), &port_);
  }
  builder.RegisterService(&service_);
  server_ = builder.BuildAndStart();
  if (!server_ || (!options.listen_address.empty() && port_ == 0)) {
    throw std::runtime_error("render_server: cannot listen on '" + options.listen_address + "'");
  }
  auto* health = server_->GetHealthCheckService();
  if (health != nullptr) {
    health->SetServingStatus(true);
    health->SetServingStatus("bathyray.v1.RenderService", true);
  }
}

RenderServer::~RenderServer() { Shutdown(); }

std::shared_ptr<grpc::Channel> RenderServer::InProcessChannel() {
  return server_->experimental().InProcessChannelWithInterceptors(
      RenderChannelArguments(max_message_bytes_), {});
}

void RenderServer::Wait() { server_->Wait(); }

void RenderServer::Shutdown() {
  if (!server_ || shut_down_.exchange(true)) return;
  if (auto* health = server_->GetHealthCheckService()) health->SetServingStatus(false);
  server_->Shutdown(std::chrono::system_clock::now() + std::chrono::seconds(10));
}

}  // namespace bathyray
