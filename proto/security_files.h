// Files of a secured link, read and checked where a program starts (render_server, the
// client's channel, the browser console, /metrics): the shared bearer token and PEM
// certificates and keys, plus the constant-time token comparison. Every reader throws
// std::runtime_error "OPTION 'FILE': problem" naming the option and the file, so a typo
// fails at once instead of as a handshake error on every call.
//
// Thread safety: TokenMatches and BearerToken may be called concurrently; the readers are
// start-up calls.
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace bathyray {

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
