// The browser console's server (`dynamics_client run --ui-port`): civetweb serving the
// page (the bundled front end in www_dir), the JSON Schema of console.proto, the
// description, bathymetry image, black-box log, latest state, and one WebSocket per
// browser carrying ConsoleUpdates out and ConsoleCommands in (console_model.h).
//
//   GET /                    the page (www_dir/index.html and its assets)
//   GET /api/schema          JSON Schema of ConsoleUpdate and ConsoleCommand
//   GET /api/description     ConsoleUpdate {description}
//   GET /api/state           the latest ConsoleState
//   GET /api/bathymetry.png  the map's bathymetry
//   GET /api/log.csv         the black-box log
//   WS  /ws                  updates (text, JSON) out; commands in
//
// A broadcaster thread takes the model's updates 50 times a second and writes them to
// every browser; a browser that connects gets the description and the history first,
// under the same lock, so it misses and repeats nothing. Writes to one connection are
// serialised with mg_lock_connection.
//
// Security (proto/http/http_endpoint.h): loopback unless a HOST is given;
// with a token every request, the page's own files included, needs it as
// "Authorization: Bearer TOKEN", a `token` query parameter (open /?token=TOKEN) or the
// cookie the page gets when it is opened that way; the page passes the token of its
// URL on to /api and /ws itself. With a certificate and key: HTTPS and WSS only.
#pragma once

#include <memory>
#include <string>

#include "dynamics_client/ui/console_model.h"

namespace bathyray {

struct ConsoleServerOptions {
  // HOST:PORT or PORT (then 127.0.0.1); port 0 picks a free port.
  std::string address = "127.0.0.1:0";
  std::string www_dir;  // the bundled page
  // --ui-token-file: non-empty, every request must carry the token this file holds.
  std::string token_file;
  // --ui-tls-cert, --ui-tls-key: both or neither; HTTPS/WSS only.
  std::string tls_cert_file, tls_key_file;
};

// "8090" -> "127.0.0.1:8090". Throws std::invalid_argument naming --ui-port.
std::string ConsolePortAddress(const std::string& value);

class ConsoleServer {
 public:
  // Starts serving. Throws std::runtime_error naming the flag when the port cannot be
  // bound, www_dir has no index.html, the token or TLS files are unusable, or TLS is
  // asked for and civetweb cannot do it (HttpEndpoint).
  ConsoleServer(ConsoleModel& model, const ConsoleServerOptions& options);
  ~ConsoleServer();
  ConsoleServer(const ConsoleServer&) = delete;
  ConsoleServer& operator=(const ConsoleServer&) = delete;

  int port() const;
  bool tls() const;
  size_t browsers() const;
  // Sends what is queued now (the final state after a run) to every browser.
  void Flush();

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace bathyray
