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
#include <optional>
#include <string>
#include <string_view>

#include <grpcpp/security/server_credentials.h>
#include <grpcpp/server_context.h>
#include <grpcpp/support/status.h>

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

// The token in token_file, surrounding whitespace trimmed; "" when token_file is "".
// Throws std::runtime_error "OPTION 'FILE': problem" when it is missing, unreadable,
// empty after trimming, or holds a character that cannot go in a gRPC header (outside
// printable ASCII 0x21..0x7E, so also inner spaces and line breaks). `option` names the
// file's flag in that message.
std::string LoadToken(const std::string& token_file, std::string_view option = "token_file");

// Whether `given` is `expected`, in the same time whatever their lengths or contents
// (SHA-256 of both, then CRYPTO_memcmp), so a caller cannot guess the token a byte at a
// time. Shared by CheckToken and the HTTP endpoints (http_endpoint.h).
bool TokenMatches(std::string_view given, std::string_view expected);

// The credentials of an authorization value "Bearer <token>" (scheme case-insensitive,
// RFC 6750 §2.1); nullopt for any other scheme.
std::optional<std::string_view> BearerToken(std::string_view authorization);

// OK when expected_token is "" or the call carries "authorization: Bearer
// <expected_token>" (scheme case-insensitive); else UNAUTHENTICATED with "missing
// authorization metadata" or "invalid token". The comparison takes the same time
// whatever the token's length or content (SHA-256 of both, then CRYPTO_memcmp).
// ServerContext and CallbackServerContext both convert to ServerContextBase.
grpc::Status CheckToken(const grpc::ServerContextBase& context, const std::string& expected_token);

// PEM helpers shared with the client's channel credentials. `option` names the option
// in messages (e.g. "tls_cert_file"). Each returns the file's contents and throws
// std::runtime_error "OPTION 'FILE': problem" when it does not hold what it should.
// A CA bundle: one or more certificates.
std::string ReadPemCertificates(std::string_view option, const std::string& file);
// A certificate chain, leaf first; the leaf must be valid now (notBefore..notAfter).
std::string ReadPemCertificateChain(std::string_view option, const std::string& file);
std::string ReadPemPrivateKey(std::string_view option, const std::string& file);
// Throws when the key is not the certificate's (first certificate of cert_pem).
void CheckKeyMatchesCertificate(std::string_view key_option, const std::string& key_file,
                                const std::string& key_pem, std::string_view cert_option,
                                const std::string& cert_file, const std::string& cert_pem);

// A certificate chain and its key, read and checked as above; both empty when both
// file names are empty; throws when only one of them is given.
struct PemKeyCertPair {
  std::string cert_chain_pem, private_key_pem;
};
PemKeyCertPair ReadPemKeyCertPair(std::string_view cert_option, const std::string& cert_file,
                                  std::string_view key_option, const std::string& key_file);

}  // namespace bathyray
