#include "render_server/service/server_security.h"

#include <stdexcept>
#include <utility>

#include <grpcpp/security/server_credentials.h>

namespace bathyray {

std::shared_ptr<grpc::ServerCredentials> MakeServerCredentials(const ServerSecurityOptions& options) {
  PemKeyCertPair pair = ReadPemKeyCertPair("tls_cert_file", options.tls_cert_file,
                                           "tls_key_file", options.tls_key_file);
  if (options.tls_cert_file.empty()) {
    if (!options.tls_client_ca_file.empty()) {
      throw std::runtime_error("tls_client_ca_file '" + options.tls_client_ca_file +
                               "' needs TLS: give tls_cert_file and tls_key_file too");
    }
    return grpc::InsecureServerCredentials();
  }

  grpc::SslServerCredentialsOptions ssl(
      options.tls_client_ca_file.empty()
          ? GRPC_SSL_DONT_REQUEST_CLIENT_CERTIFICATE
          : GRPC_SSL_REQUEST_AND_REQUIRE_CLIENT_CERTIFICATE_AND_VERIFY);
  if (!options.tls_client_ca_file.empty()) {
    ssl.pem_root_certs = ReadPemCertificates("tls_client_ca_file", options.tls_client_ca_file);
  }
  ssl.pem_key_cert_pairs.push_back(
      {std::move(pair.private_key_pem), std::move(pair.cert_chain_pem)});
  return grpc::SslServerCredentials(ssl);
}

grpc::Status CheckToken(const grpc::ServerContextBase& context, const std::string& expected_token) {
  if (expected_token.empty()) return grpc::Status::OK;
  const auto& metadata = context.client_metadata();
  const auto [first, last] = metadata.equal_range("authorization");
  if (first == last) {
    return grpc::Status(grpc::StatusCode::UNAUTHENTICATED, "missing authorization metadata");
  }
  bool valid = false;
  for (auto it = first; it != last; ++it) {
    const std::optional<std::string_view> given =
        BearerToken(std::string_view(it->second.data(), it->second.size()));
    if (given) valid |= TokenMatches(*given, expected_token);
  }
  if (!valid) return grpc::Status(grpc::StatusCode::UNAUTHENTICATED, "invalid token");
  return grpc::Status::OK;
}

}  // namespace bathyray
