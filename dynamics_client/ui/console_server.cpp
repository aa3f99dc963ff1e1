#include "dynamics_client/ui/console_server.h"

#include <civetweb.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

#include "bathyray/v1/console.pb.h"
#include "dynamics_client/control/listen_address.h"
#include "dynamics_client/ui/json_schema.h"
#include "proto/http/http_endpoint.h"
#include "proto/security_files.h"

namespace bathyray {
namespace {

constexpr auto kBroadcastPeriod = std::chrono::milliseconds(20);

void SendBody(mg_connection* conn, int status, const char* mime, const std::string& body) {
  mg_printf(conn,
            "HTTP/1.1 %d %s\r\nContent-Type: %s\r\nContent-Length: %zu\r\n"
            "Cache-Control: no-store\r\nConnection: close\r\n\r\n",
            status, status == 200 ? "OK" : "Not Found", mime, body.size());
  mg_write(conn, body.data(), body.size());
}

}  // namespace

std::string ConsolePortAddress(const std::string& value) {
  return ListenAddress(value, "--ui-port");
}

struct ConsoleServer::Impl {
  ConsoleModel* model = nullptr;
  std::unique_ptr<HttpEndpoint> http;
  std::string index_html;  // www_dir/index.html
  std::string schema_json;

  mutable std::mutex conns_mu;
  std::set<mg_connection*> conns;
  std::vector<std::string> outgoing;
  std::atomic<bool> stopping{false};
  std::thread broadcaster;

  static void Write(mg_connection* conn, const std::string& text) {
    mg_lock_connection(conn);
    mg_websocket_write(conn, MG_WEBSOCKET_OPCODE_TEXT, text.data(), text.size());
    mg_unlock_connection(conn);
  }

  // conns_mu held.
  void Broadcast() {
    outgoing.clear();
    model->TakeUpdates(&outgoing);
    for (mg_connection* conn : conns) {
      for (const std::string& text : outgoing) Write(conn, text);
    }
  }

  void Loop() {
    while (!stopping.load()) {
      {
        std::lock_guard lock(conns_mu);
        Broadcast();
      }
      std::this_thread::sleep_for(kBroadcastPeriod);
    }
  }

  static Impl* Self(void* cbdata) { return static_cast<Impl*>(cbdata); }

  // GET / and /index.html: the page, with the token's cookie so that the browser can
  // fetch the page's own files (a page opened as /?token=TOKEN; the token was checked).
  static int Page(mg_connection* conn, void* cbdata) {
    Impl* self = Self(cbdata);
    const std::string headers = "Referrer-Policy: no-referrer\r\n" + self->http->TokenCookieHeader();
    mg_send_mime_file2(conn, self->index_html.c_str(), "text/html; charset=utf-8",
                       headers.c_str());
    return 200;
  }

  static int Api(mg_connection* conn, void* cbdata) {
    Impl* self = Self(cbdata);
    const mg_request_info* request = mg_get_request_info(conn);
    const std::string uri = request->local_uri != nullptr ? request->local_uri : "";
    if (uri == "/api/schema") {
      SendBody(conn, 200, "application/schema+json", self->schema_json);
    } else if (uri == "/api/description") {
      SendBody(conn, 200, "application/json", self->model->DescriptionJson());
    } else if (uri == "/api/state") {
      SendBody(conn, 200, "application/json", self->model->StateJson());
    } else if (uri == "/api/bathymetry.png") {
      const std::vector<uint8_t>& png = self->model->bathymetry_png();
      SendBody(conn, 200, "image/png", std::string(png.begin(), png.end()));
    } else if (uri == "/api/log.csv") {
      SendBody(conn, 200, "text/csv", self->model->LogCsv());
    } else {
      SendBody(conn, 404, "text/plain", "no such API: " + uri + "\n");
    }
    return 200;
  }

  static int WsConnect(const mg_connection*, void*) { return 0; }  // accept

  static void WsReady(mg_connection* conn, void* cbdata) {
    Impl* self = Self(cbdata);
    std::lock_guard lock(self->conns_mu);
    // Whatever is queued goes to the others first, so the history is complete.
    self->Broadcast();
    Write(conn, self->model->DescriptionJson());
    Write(conn, self->model->HistoryJson());
    self->conns.insert(conn);
  }

  static int WsData(mg_connection* conn, int bits, char* data, size_t length, void* cbdata) {
    Impl* self = Self(cbdata);
    const int opcode = bits & 0x0f;
    if (opcode == MG_WEBSOCKET_OPCODE_CONNECTION_CLOSE) return 0;
    if (opcode != MG_WEBSOCKET_OPCODE_TEXT) return 1;
    const mg_request_info* request = mg_get_request_info(conn);
    const std::string source =
        std::string("browser ") + (request->remote_addr[0] != '\0' ? request->remote_addr : "?") +
        ":" + std::to_string(request->remote_port);
    const std::string error = self->model->HandleCommand(std::string_view(data, length), source);
    if (!error.empty()) Write(conn, error);
    return 1;
  }

  static void WsClose(const mg_connection* conn, void* cbdata) {
    Impl* self = Self(cbdata);
    std::lock_guard lock(self->conns_mu);
    self->conns.erase(const_cast<mg_connection*>(conn));
  }
};

ConsoleServer::ConsoleServer(ConsoleModel& model, const ConsoleServerOptions& options)
    : impl_(std::make_unique<Impl>()) {
  Impl& d = *impl_;
  d.model = &model;
  if (!std::filesystem::exists(std::filesystem::path(options.www_dir) / "index.html")) {
    throw std::runtime_error("--ui-root: no index.html in '" + options.www_dir +
                             "' (the console page is built with the project: see README)");
  }
  d.schema_json = MessagesJsonSchema({v1::ConsoleUpdate::descriptor(), v1::ConsoleCommand::descriptor()},
                                     {{"update", v1::ConsoleUpdate::descriptor()->full_name()},
                                      {"command", v1::ConsoleCommand::descriptor()->full_name()}})
                      .dump();
  d.index_html = (std::filesystem::path(options.www_dir) / "index.html").string();
  HttpEndpointOptions endpoint;
  endpoint.address = ConsolePortAddress(options.address);
  endpoint.token = LoadToken(options.token_file, "--ui-token-file");
  endpoint.browser_credentials = true;
  endpoint.tls_cert_file = options.tls_cert_file;
  endpoint.tls_key_file = options.tls_key_file;
  endpoint.served = "the console";
  endpoint.address_flag = "--ui-port";
  endpoint.tls_cert_flag = "--ui-tls-cert";
  endpoint.tls_key_flag = "--ui-tls-key";
  endpoint.civetweb_options = {{"document_root", options.www_dir},
                               {"num_threads", "8"},
                               {"enable_directory_listing", "no"},
                               {"websocket_timeout_ms", "3600000"},
                               {"enable_keep_alive", "no"}};
  d.http = std::make_unique<HttpEndpoint>(endpoint);
  mg_context* ctx = d.http->context();
  mg_set_request_handler(ctx, "/$", &Impl::Page, &d);
  mg_set_request_handler(ctx, "/index.html$", &Impl::Page, &d);
  mg_set_request_handler(ctx, "/api/", &Impl::Api, &d);
  mg_set_websocket_handler(ctx, "/ws", &Impl::WsConnect, &Impl::WsReady, &Impl::WsData,
                           &Impl::WsClose, &d);
  d.broadcaster = std::thread([&d] { d.Loop(); });
}

ConsoleServer::~ConsoleServer() {
  impl_->stopping.store(true);
  impl_->broadcaster.join();
  impl_->http->Stop();
}

int ConsoleServer::port() const { return impl_->http->port(); }

bool ConsoleServer::tls() const { return impl_->http->tls(); }

size_t ConsoleServer::browsers() const {
  std::lock_guard lock(impl_->conns_mu);
  return impl_->conns.size();
}

void ConsoleServer::Flush() {
  std::lock_guard lock(impl_->conns_mu);
  impl_->Broadcast();
}

}  // namespace bathyray
