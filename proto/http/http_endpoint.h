// A civetweb HTTP endpoint with the gRPC service's protections, shared by render_server's
// GET /metrics (server_metrics.h) and dynamics_client's browser console
// (console_server.h), so neither accepts anyone who can reach its port:
//
//   - it binds to loopback unless told otherwise ("PORT" means 127.0.0.1:PORT);
//   - with a token, every request (pages, API, WebSocket upgrades, unknown paths) must
//     carry it before civetweb looks at the path: "Authorization: Bearer TOKEN", else
//     401 with "WWW-Authenticate: Bearer". Browsers cannot set headers on a WebSocket,
//     an <img> or a link, so with browser_credentials the token may instead come as a
//     `token` query parameter or in the cookie TokenCookieHeader() sets. A request
//     whose only credential is that cookie must not come from another origin (its
//     Origin header, when present, must be this endpoint's), so another page the
//     browser has open cannot drive the console with the user's cookie;
//   - with a certificate and key it serves HTTPS (and WSS) only, optionally requiring
//     client certificates signed by a CA.
//
// TLS needs a civetweb that can load OpenSSL. Debian 12's civetweb 1.15 cannot on its
// own: it dlopens "libssl.so" and looks up OpenSSL 1.1's SSL_get_peer_certificate,
// which OpenSSL 3 no longer exports, so its TLS never initialises (and a TLS port it
// was given anyway crashes on the first connection). So before civetweb initialises,
// this process dlopens bathyray's compat shim (civetweb_tls_shim.c, built as
// lib/civetweb_tls/libssl.so in the build tree; $BATHYRAY_CIVETWEB_TLS_SHIM overrides
// the path), whose SONAME "libssl.so" civetweb's dlopen then finds. Where even that
// fails (the shim missing), asking for TLS throws instead of serving plain HTTP.
//
// Thread safety: the request callbacks run on civetweb's threads; the rest are start-up
// and shutdown calls.
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

struct mg_connection;
struct mg_context;

namespace bathyray {

struct HttpEndpointOptions {
  // HOST:PORT (an IP literal) or PORT alone for 127.0.0.1:PORT; port 0 picks a free one.
  std::string address;
  // Non-empty: the token every request must carry (LoadToken's result).
  std::string token;
  // Also accept the token as a `token` query parameter or in this endpoint's cookie.
  bool browser_credentials = false;
  // Both or neither: PEM certificate chain (leaf first) and its unencrypted key; then
  // HTTPS only.
  std::string tls_cert_file, tls_key_file;
  // Non-empty (with TLS): require client certificates signed by these PEM CAs.
  std::string tls_client_ca_file;
  // Names in error messages: what is served and the flags of the address and files.
  std::string served = "/metrics";
  std::string address_flag = "--metrics-listen";
  std::string tls_cert_flag = "--tls-cert", tls_key_flag = "--tls-key",
              tls_client_ca_flag = "--tls-client-ca";
  // More civetweb options (num_threads, document_root, websocket_timeout_ms, ...).
  std::vector<std::pair<std::string, std::string>> civetweb_options;
};

// "9100" -> "127.0.0.1:9100"; "0.0.0.0:9100" unchanged. Throws std::invalid_argument
// "FLAG 'VALUE': ..." when the port is missing, not a number or above 65535, or the
// host is empty.
std::string HttpListenAddress(const std::string& value, const std::string& flag);

// Whether this process's civetweb can serve TLS. On the first call, loads the compat
// shim and then initialises civetweb (with TLS if it can, and WebSockets); every
// civetweb user of this process should start through here, because civetweb 1.15
// wrongly reports TLS as available to a second mg_init_library call after the first
// one failed to load it.
bool CivetwebCanServeTls();
// "" when CivetwebCanServeTls(); else why not, naming the shim file looked for and
// BATHYRAY_CIVETWEB_TLS_SHIM.
std::string CivetwebTlsProblem();

class HttpEndpoint {
 public:
  // Starts civetweb; register handlers on context() next. Throws std::invalid_argument
  // for a bad address and std::runtime_error naming the flag and value when the address
  // cannot be bound, a TLS file is unusable (security_files.h checks), a client CA
  // comes without TLS, or TLS is asked for and civetweb cannot do it.
  explicit HttpEndpoint(const HttpEndpointOptions& options);
  ~HttpEndpoint();
  HttpEndpoint(const HttpEndpoint&) = delete;
  HttpEndpoint& operator=(const HttpEndpoint&) = delete;

  mg_context* context() const;
  int port() const;
  bool tls() const;
  // The bound host as given (127.0.0.1 for "PORT").
  const std::string& host() const;
  // "https://HOST:PORT" + path, HOST as bound.
  std::string Url(const std::string& path) const;
  // "Set-Cookie: ...\r\n" carrying the token for this port (HttpOnly, SameSite=Strict,
  // Secure over TLS), for a page the browser loaded with ?token=; "" without a token
  // or browser_credentials.
  std::string TokenCookieHeader() const;
  // Stops serving (waits for civetweb's threads); the destructor does it too.
  void Stop();

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace bathyray
