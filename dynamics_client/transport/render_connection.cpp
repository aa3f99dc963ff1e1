#include "dynamics_client/transport/render_connection.h"

#include <arpa/inet.h>

#include <algorithm>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "dynamics_client/transport/embedded_render_service.h"
#include "proto/security_files.h"
#include "proto/service_limits.h"

namespace bathyray {
namespace {

std::vector<std::string> Split(const std::string& list) {
  std::vector<std::string> parts;
  std::stringstream ss(list);
  std::string item;
  while (std::getline(ss, item, ',')) parts.push_back(item);
  return parts;
}

// "host:port" or "[v6]:port" -> host, port; false when malformed.
bool SplitHostPort(const std::string& address, std::string* host, int* port) {
  const auto colon = address.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == address.size()) return false;
  *host = address.substr(0, colon);
  const std::string port_text = address.substr(colon + 1);
  for (char c : port_text) {
    if (c < '0' || c > '9') return false;
  }
  *port = std::stoi(port_text);
  return *port > 0 && *port < 65536;
}

bool IsIpv4(const std::string& host) {
  in_addr a{};
  return inet_pton(AF_INET, host.c_str(), &a) == 1;
}

}  // namespace

std::pair<double, int> RenderConnection::EmbeddedWorkerBusy() const {
  if (!embedded_) return {0.0, 0};
  return embedded_->WorkerBusy();
}

std::string ChannelTargetForServers(const std::string& servers) {
  const std::vector<std::string> parts = Split(servers);
  if (parts.empty()) throw std::invalid_argument("--server: empty server list");
  for (const std::string& part : parts) {
    std::string host;
    int port = 0;
    if (!SplitHostPort(part, &host, &port)) {
      throw std::invalid_argument("--server: '" + part + "' is not host:port");
    }
  }
  if (parts.size() == 1) return parts[0];
  std::string target = "ipv4:";
  for (size_t i = 0; i < parts.size(); ++i) {
    std::string host;
    int port = 0;
    SplitHostPort(parts[i], &host, &port);
    if (host == "localhost") host = "127.0.0.1";
    if (!IsIpv4(host)) {
      throw std::invalid_argument("--server: with several servers each must be an IPv4 address, got '" +
                                  parts[i] + "' (or give one DNS name with several addresses)");
    }
    if (i > 0) target += ',';
    target += host + ":" + std::to_string(port);
  }
  return target;
}

std::string RenderServiceConfigJson() {
  // Retries cover a call that failed before any response (a server that just died or
  // is draining); frames in flight on a stream that breaks later are re-sent by
  // FrameStream. The text is proto/render_service_config.json's.
  return
#include "bathyray/render_service_config.inc"
      ;
}

std::unique_ptr<RenderConnection> RenderConnection::Open(const std::string& servers,
                                                         const ChannelSecurityOptions& security) {
  std::unique_ptr<RenderConnection> connection(new RenderConnection());
  const ServiceLimits limits;
  connection->token_ = security.token_file.empty() ? std::string() : LoadToken(security.token_file);
  if (servers.empty()) {
    connection->embedded_ = std::make_unique<EmbeddedRenderService>(
        "the embedded service's: half its memory, at most 4 GiB; for more, --server a render_server "
        "with a larger --scene-cache-mb");
    connection->channel_ = connection->embedded_->Channel();
    connection->description_ = "embedded render service";
    connection->token_.clear();
  } else {
    // The largest reply is a camera frame (service_limits.h).
    grpc::ChannelArguments args;
    const int max_message_bytes = static_cast<int>(CameraMessageBytes(limits.max_camera_pixels));
    args.SetMaxReceiveMessageSize(max_message_bytes);
    args.SetMaxSendMessageSize(max_message_bytes);
    args.SetServiceConfigJSON(RenderServiceConfigJson());
    // A server that vanishes without closing its connections is noticed within ~15 s.
    args.SetInt(GRPC_ARG_KEEPALIVE_TIME_MS, 10000);
    args.SetInt(GRPC_ARG_KEEPALIVE_TIMEOUT_MS, 5000);
    args.SetInt(GRPC_ARG_KEEPALIVE_PERMIT_WITHOUT_CALLS, 1);
    // Reconnect quickly to a server that comes back.
    args.SetInt(GRPC_ARG_INITIAL_RECONNECT_BACKOFF_MS, 200);
    args.SetInt(GRPC_ARG_MAX_RECONNECT_BACKOFF_MS, 2000);
    ApplyChannelSecurityArgs(security, &args);
    const std::string target = ChannelTargetForServers(servers);
    connection->server_count_ = Split(servers).size();
    connection->channel_ =
        grpc::CreateCustomChannel(target, MakeChannelCredentials(security), args);
    connection->description_ = "render server(s) " + servers;
  }
  connection->stub_ = v1::RenderService::NewStub(connection->channel_);
  return connection;
}

void RenderConnection::WaitUntilReachable(std::chrono::milliseconds timeout) const {
  if (embedded()) return;
  if (!channel_->WaitForConnected(std::chrono::system_clock::now() + timeout)) {
    throw std::runtime_error("no render server of " + description_ + " is reachable (waited " +
                             std::to_string(timeout.count()) + " ms)");
  }
}

void RenderConnection::PrepareContext(grpc::ClientContext* context) const {
  AddCallToken(token_, context);
}

size_t RenderConnection::suggested_lanes() const {
  return embedded() ? 1 : std::max<size_t>(2, 2 * server_count_);
}

RenderConnection::~RenderConnection() {
  stub_.reset();
  channel_.reset();
}

}  // namespace bathyray
