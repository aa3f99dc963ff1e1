#include "proto/http/http_endpoint.h"

#include <civetweb.h>
#include <dlfcn.h>
#include <openssl/bio.h>
#include <openssl/err.h>
#include <openssl/pem.h>
#include <openssl/ssl.h>
#include <openssl/x509.h>

#include <cstdlib>
#include <cstring>
#include <optional>
#include <stdexcept>
#include <string_view>

#include "proto/security_files.h"

namespace bathyray {
namespace {

struct OpenSslFree {
  void operator()(BIO* bio) const { BIO_free(bio); }
  void operator()(X509* cert) const { X509_free(cert); }
  void operator()(EVP_PKEY* key) const { EVP_PKEY_free(key); }
};
using BioPtr = std::unique_ptr<BIO, OpenSslFree>;
using X509Ptr = std::unique_ptr<X509, OpenSslFree>;
using PkeyPtr = std::unique_ptr<EVP_PKEY, OpenSslFree>;

BioPtr MemoryBio(const std::string& text) {
  return BioPtr(BIO_new_mem_buf(text.data(), static_cast<int>(text.size())));
}

// Cookie values may not hold ; , " \ or spaces: everything but RFC 3986's unreserved
// characters is %XX.
std::string PercentEncode(std::string_view text) {
  static constexpr char kHex[] = "0123456789ABCDEF";
  std::string out;
  for (const char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if ((u >= 'A' && u <= 'Z') || (u >= 'a' && u <= 'z') || (u >= '0' && u <= '9') || u == '-' ||
        u == '.' || u == '_' || u == '~') {
      out += c;
    } else {
      out += '%';
      out += kHex[u >> 4];
      out += kHex[u & 0x0f];
    }
  }
  return out;
}

std::string PercentDecode(std::string_view text) {
  std::string out(text.size() + 1, '\0');
  const int n = mg_url_decode(text.data(), static_cast<int>(text.size()), out.data(),
                              static_cast<int>(out.size()), /*is_form_url_encoded=*/0);
  out.resize(n > 0 ? static_cast<size_t>(n) : 0);
  return out;
}

std::string CookieName(int port) { return "bathyray_token_" + std::to_string(port); }

// Built by render_server/CMakeLists.txt (bathyray_civetweb_tls_shim).
#ifndef BATHYRAY_CIVETWEB_TLS_SHIM_PATH
#define BATHYRAY_CIVETWEB_TLS_SHIM_PATH ""
#endif
constexpr char kTlsShimVariable[] = "BATHYRAY_CIVETWEB_TLS_SHIM";

// The OpenSSL 3 compat shim (render_server/service/civetweb_tls_shim.c), loaded for the
// rest of the process so that civetweb's dlopen("libssl.so") finds it by its SONAME.
struct TlsShim {
  std::string path;   // the file looked for
  std::string where;  // how that path was chosen, for messages
  std::string error;  // why it was not loaded; "" when it was
};

TlsShim LoadTlsShim() {
  TlsShim shim;
  const char* override_path = std::getenv(kTlsShimVariable);
  if (override_path != nullptr && override_path[0] != '\0') {
    shim.path = override_path;
    shim.where = std::string("from $") + kTlsShimVariable;
  } else {
    shim.path = BATHYRAY_CIVETWEB_TLS_SHIM_PATH;
    shim.where = std::string("the build tree's: build the target bathyray_civetweb_tls_shim, or "
                             "point $") + kTlsShimVariable + " at the shim";
  }
  if (shim.path.empty()) {
    shim.error = "this build has no shim path";
    return shim;
  }
  // Never closed: civetweb keeps using it.
  void* handle = dlopen(shim.path.c_str(), RTLD_NOW | RTLD_GLOBAL);
  if (handle == nullptr) {
    const char* why = dlerror();
    shim.error = why != nullptr ? why : "dlopen failed";
  } else if (dlsym(handle, "SSL_get_peer_certificate") == nullptr) {
    shim.error = "it does not define SSL_get_peer_certificate (not bathyray's shim?)";
  }
  return shim;
}

struct CivetwebInit {
  TlsShim shim;
  unsigned features = 0;
};

// Once per process: the shim first, then civetweb's (only) mg_init_library.
const CivetwebInit& Civetweb() {
  static const CivetwebInit init = [] {
    CivetwebInit result;
    result.shim = LoadTlsShim();
    result.features = mg_init_library(MG_FEATURES_TLS | MG_FEATURES_WEBSOCKET);
    return result;
  }();
  return init;
}

unsigned CivetwebFeatures() { return Civetweb().features; }

void SendPlain(mg_connection* conn, int status, const char* reason, const std::string& extra_headers,
               const std::string& body) {
  mg_printf(conn,
            "HTTP/1.1 %d %s\r\n%sContent-Type: text/plain; charset=utf-8\r\n"
            "Content-Length: %zu\r\nCache-Control: no-store\r\nConnection: close\r\n\r\n",
            status, reason, extra_headers.c_str(), body.size());
  mg_write(conn, body.data(), body.size());
}

}  // namespace

std::string HttpListenAddress(const std::string& value, const std::string& flag) {
  const size_t colon = value.rfind(':');
  const std::string host = colon == std::string::npos ? "127.0.0.1" : value.substr(0, colon);
  const std::string port = colon == std::string::npos ? value : value.substr(colon + 1);
  const bool digits = !port.empty() && port.size() <= 5 &&
                      port.find_first_not_of("0123456789") == std::string::npos;
  if (!digits || std::stol(port) > 65535 || host.empty()) {
    throw std::invalid_argument(flag + " '" + value +
                                "': expected PORT or HOST:PORT with a numeric PORT in 0..65535");
  }
  return host + ":" + port;
}

bool CivetwebCanServeTls() { return (CivetwebFeatures() & MG_FEATURES_TLS) != 0; }

std::string CivetwebTlsProblem() {
  if (CivetwebCanServeTls()) return "";
  const TlsShim& shim = Civetweb().shim;
  const std::string version = mg_version();
  if (!shim.error.empty()) {
    return "civetweb " + version + " cannot do TLS: it looks for OpenSSL 1.1's " +
           "SSL_get_peer_certificate in libssl.so, which OpenSSL 3 has only from bathyray's " +
           "compat shim, and the shim '" + shim.path + "' (" + shim.where +
           ") could not be loaded: " + shim.error;
  }
  return "civetweb " + version + " cannot do TLS even with bathyray's OpenSSL 3 compat shim '" +
         shim.path + "' loaded (civetweb also loads libcrypto.so, which Debian's libssl-dev "
         "provides)";
}

struct HttpEndpoint::Impl {
  HttpEndpointOptions options;
  std::string host;
  PemKeyCertPair tls_pair;
  std::string client_ca_pem;
  std::string tls_error;  // set by InitSsl when it fails
  mg_context* ctx = nullptr;
  int port = 0;
  bool tls = false;

  enum class Verdict { kAllowed, kMissing, kInvalid, kCrossOrigin };

  // Every credential the request offers is compared (in constant time each); any one
  // that matches lets it through.
  Verdict Check(const mg_connection* conn, const mg_request_info& request) const {
    bool offered = false;
    bool by_header_or_query = false;
    bool by_cookie = false;
    if (const char* authorization = mg_get_header(conn, "Authorization")) {
      offered = true;
      const std::optional<std::string_view> bearer = BearerToken(authorization);
      by_header_or_query |= bearer && TokenMatches(*bearer, options.token);
    }
    if (options.browser_credentials) {
      if (request.query_string != nullptr) {
        const size_t length = std::strlen(request.query_string);
        std::string value(length + 1, '\0');
        const int n = mg_get_var2(request.query_string, length, "token", value.data(),
                                  value.size(), 0);
        if (n >= 0) {
          offered = true;
          value.resize(static_cast<size_t>(n));
          by_header_or_query |= TokenMatches(value, options.token);
        }
      }
      if (const char* cookies = mg_get_header(conn, "Cookie")) {
        const size_t length = std::strlen(cookies);
        std::string value(length + 1, '\0');
        const int n = mg_get_cookie(cookies, CookieName(request.server_port).c_str(),
                                    value.data(), value.size());
        if (n >= 0) {
          offered = true;
          value.resize(static_cast<size_t>(n));
          by_cookie = TokenMatches(PercentDecode(value), options.token);
        }
      }
    }
    if (by_header_or_query) return Verdict::kAllowed;
    if (by_cookie) {
      // The browser adds the cookie to requests from any page (WebSockets have no
      // same-origin policy); only this endpoint's own pages may use it.
      const char* origin = mg_get_header(conn, "Origin");
      const char* host_header = mg_get_header(conn, "Host");
      if (origin == nullptr) return Verdict::kAllowed;
      const std::string own = std::string(request.is_ssl ? "https://" : "http://") +
                              (host_header != nullptr ? host_header : "");
      return host_header != nullptr && own == origin ? Verdict::kAllowed : Verdict::kCrossOrigin;
    }
    return offered ? Verdict::kInvalid : Verdict::kMissing;
  }

  // civetweb's begin_request: runs before any handler, WebSocket or static file.
  static int BeginRequest(mg_connection* conn) {
    const mg_request_info* request = mg_get_request_info(conn);
    const Impl* self = static_cast<const Impl*>(request->user_data);
    if (self->options.token.empty()) return 0;
    const Verdict verdict = self->Check(conn, *request);
    if (verdict == Verdict::kAllowed) return 0;
    if (verdict == Verdict::kCrossOrigin) {
      SendPlain(conn, 403, "Forbidden", "",
                "403 Forbidden: the token cookie of " + self->options.served +
                    " is not accepted from another origin\n");
      return 403;
    }
    std::string how = "send \"Authorization: Bearer TOKEN\"";
    if (self->options.browser_credentials) how += ", or open " + self->Url("/?token=TOKEN");
    SendPlain(conn, 401, "Unauthorized",
              std::string("WWW-Authenticate: Bearer realm=\"bathyray\"") +
                  (verdict == Verdict::kInvalid ? ", error=\"invalid_token\"" : "") + "\r\n",
              "401 Unauthorized: " + self->options.served +
                  (verdict == Verdict::kInvalid ? " rejected the token given; "
                                                : " needs a token; ") +
                  how + "\n");
    return 401;
  }

  // civetweb's init_ssl: the context from the PEMs already read and checked, so the key
  // never has to be written to a file civetweb could read.
  static int InitSsl(void* ssl_ctx, void* user_data) {
    Impl* self = static_cast<Impl*>(user_data);
    self->tls_error = self->ConfigureTls(static_cast<SSL_CTX*>(ssl_ctx));
    ERR_clear_error();
    return self->tls_error.empty() ? 1 : -1;
  }

  std::string ConfigureTls(SSL_CTX* ssl_ctx) const {
    SSL_CTX_set_min_proto_version(ssl_ctx, TLS1_2_VERSION);
    BioPtr chain = MemoryBio(tls_pair.cert_chain_pem);
    const X509Ptr leaf(PEM_read_bio_X509(chain.get(), nullptr, nullptr, nullptr));
    if (!leaf || SSL_CTX_use_certificate(ssl_ctx, leaf.get()) != 1) {
      return "OpenSSL does not take the certificate";
    }
    while (X509* extra = PEM_read_bio_X509(chain.get(), nullptr, nullptr, nullptr)) {
      if (SSL_CTX_add0_chain_cert(ssl_ctx, extra) != 1) {
        X509_free(extra);
        return "OpenSSL does not take the certificate chain";
      }
    }
    BioPtr key_bio = MemoryBio(tls_pair.private_key_pem);
    const PkeyPtr key(PEM_read_bio_PrivateKey(key_bio.get(), nullptr, nullptr, nullptr));
    if (!key || SSL_CTX_use_PrivateKey(ssl_ctx, key.get()) != 1 || SSL_CTX_check_private_key(ssl_ctx) != 1) {
      return "OpenSSL does not take the private key";
    }
    if (!client_ca_pem.empty()) {
      X509_STORE* store = SSL_CTX_get_cert_store(ssl_ctx);
      BioPtr cas = MemoryBio(client_ca_pem);
      while (X509* ca = PEM_read_bio_X509(cas.get(), nullptr, nullptr, nullptr)) {
        const X509Ptr owned(ca);
        if (X509_STORE_add_cert(store, ca) != 1 || SSL_CTX_add_client_CA(ssl_ctx, ca) != 1) {
          return "OpenSSL does not take the client CA";
        }
      }
      SSL_CTX_set_verify(ssl_ctx, SSL_VERIFY_PEER | SSL_VERIFY_FAIL_IF_NO_PEER_CERT, nullptr);
    }
    // Needed for session resumption once peers are verified.
    static constexpr unsigned char kSessionContext[] = "bathyray";
    SSL_CTX_set_session_id_context(ssl_ctx, kSessionContext, sizeof kSessionContext - 1);
    return "";
  }

  std::string Url(const std::string& path) const {
    return std::string(tls ? "https://" : "http://") + host + ":" + std::to_string(port) + path;
  }
};

HttpEndpoint::HttpEndpoint(const HttpEndpointOptions& options) : impl_(std::make_unique<Impl>()) {
  Impl& d = *impl_;
  d.options = options;
  const std::string address = HttpListenAddress(options.address, options.address_flag);
  d.host = address.substr(0, address.rfind(':'));
  d.tls_pair = ReadPemKeyCertPair(options.tls_cert_flag, options.tls_cert_file,
                                  options.tls_key_flag, options.tls_key_file);
  d.tls = !options.tls_cert_file.empty();
  if (!options.tls_client_ca_file.empty()) {
    if (!d.tls) {
      throw std::runtime_error(options.tls_client_ca_flag + " '" + options.tls_client_ca_file +
                               "' needs TLS: give " + options.tls_cert_flag + " and " +
                               options.tls_key_flag + " too");
    }
    d.client_ca_pem = ReadPemCertificates(options.tls_client_ca_flag, options.tls_client_ca_file);
  }
  const bool can_tls = CivetwebCanServeTls();  // initialises civetweb either way
  if (d.tls && !can_tls) {
    throw std::runtime_error(options.tls_cert_flag + " '" + options.tls_cert_file + "': " +
                             options.served + " would be served over HTTPS with it, but " +
                             CivetwebTlsProblem() + "; " + options.served +
                             " is not served over plain HTTP instead");
  }

  const std::string ports = address + (d.tls ? "s" : "");
  std::vector<const char*> config = {"listening_ports", ports.c_str()};
  for (const auto& [name, value] : options.civetweb_options) {
    config.push_back(name.c_str());
    config.push_back(value.c_str());
  }
  config.push_back(nullptr);
  mg_callbacks callbacks;
  std::memset(&callbacks, 0, sizeof(callbacks));
  callbacks.begin_request = &Impl::BeginRequest;
  if (d.tls) callbacks.init_ssl = &Impl::InitSsl;
  mg_init_data init{&callbacks, &d, config.data()};
  unsigned code = 0;
  char text[256] = "";
  mg_error_data error{&code, text, sizeof text};
  d.ctx = mg_start2(&init, &error);
  if (d.ctx == nullptr) {
    // civetweb's own text is terse ("Failed to setup server ports").
    const std::string why =
        !d.tls_error.empty()
            ? d.tls_error
            : std::string(text[0] != '\0' ? text : "civetweb did not start") +
                  " (port in use, or not an address of this machine?)";
    throw std::runtime_error(options.address_flag + " '" + address + "': cannot serve " +
                             options.served + ": " + why);
  }
  mg_server_port bound[4];
  const int n = mg_get_server_ports(d.ctx, 4, bound);
  if (n < 1) {
    mg_stop(d.ctx);
    d.ctx = nullptr;
    throw std::runtime_error(options.address_flag + " '" + address + "': no listening port");
  }
  d.port = bound[0].port;
}

HttpEndpoint::~HttpEndpoint() { Stop(); }

void HttpEndpoint::Stop() {
  if (impl_->ctx != nullptr) mg_stop(impl_->ctx);
  impl_->ctx = nullptr;
}

mg_context* HttpEndpoint::context() const { return impl_->ctx; }
int HttpEndpoint::port() const { return impl_->port; }
bool HttpEndpoint::tls() const { return impl_->tls; }
const std::string& HttpEndpoint::host() const { return impl_->host; }
std::string HttpEndpoint::Url(const std::string& path) const { return impl_->Url(path); }

std::string HttpEndpoint::TokenCookieHeader() const {
  const HttpEndpointOptions& options = impl_->options;
  if (options.token.empty() || !options.browser_credentials) return "";
  return "Set-Cookie: " + CookieName(impl_->port) + "=" + PercentEncode(options.token) +
         "; Path=/; HttpOnly; SameSite=Strict" + (impl_->tls ? "; Secure" : "") + "\r\n";
}

}  // namespace bathyray
