// Security of a render_server on a LAN: TLS server credentials (optionally requiring
// client certificates signed by a given CA, i.e. mutual TLS) and a shared bearer token
// checked per call ("authorization: Bearer <token>", RFC 6750 §2.1). Files are checked
// when the server starts, so a typo fails at once with the file named, instead of as a
// handshake error on every client.
//
// The token works over plain TCP too, but there it travels in clear: use it with TLS
// outside a trusted network. The in-process channel of the embedded service needs none.
//
// Thread safety: CheckToken, TokenMatches and BearerToken may be called concurrently;
// the rest are start-up calls.
#pragma once

#include <memory>
#include <string>

#include <grpcpp/security/server_credentials.h>
#include <grpcpp/server_context.h>
#include <grpcpp/support/status.h>

#include "proto/security_files.h"

namespace bathyray {

struct ServerSecurityOptions {
  // Both or neither: PEM server certificate (chain, leaf first) and its unencrypted key.
  std::string tls_cert_file, tls_key_file;
  // Non-empty: require client certificates and verify them against these PEM CAs.
  std::string tls_client_ca_file;
  // Non-empty: requests must carry "authorization: Bearer <token>" (see LoadToken).
  std::string token_file;
};

// Insecure credentials when no TLS file is given, else TLS credentials. Throws
// std::runtime_error naming the option and file: missing or unreadable, not PEM, an
// encrypted key, a certificate past its validity, a key that does not match the
// certificate, a key without a certificate (or the reverse), a client CA without TLS.
// token_file is not read here (LoadToken).
std::shared_ptr<grpc::ServerCredentials> MakeServerCredentials(const ServerSecurityOptions& options);

// OK when expected_token is "" or the call carries "authorization: Bearer
// <expected_token>" (scheme case-insensitive); else UNAUTHENTICATED with "missing
// authorization metadata" or "invalid token". The comparison takes the same time
// whatever the token's length or content (SHA-256 of both, then CRYPTO_memcmp).
// ServerContext and CallbackServerContext both convert to ServerContextBase.
grpc::Status CheckToken(const grpc::ServerContextBase& context, const std::string& expected_token);

}  // namespace bathyray
