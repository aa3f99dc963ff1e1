#include "dynamics_client/transport/channel_credentials.h"

#include <stdexcept>
#include <utility>

#include "proto/security_files.h"

namespace bathyray {

std::shared_ptr<grpc::ChannelCredentials> MakeChannelCredentials(
    const ChannelSecurityOptions& options) {
  PemKeyCertPair pair = ReadPemKeyCertPair("tls_cert_file", options.tls_cert_file,
                                           "tls_key_file", options.tls_key_file);
  if (options.tls_ca_file.empty()) {
    if (!options.tls_cert_file.empty()) {
      throw std::runtime_error("tls_cert_file '" + options.tls_cert_file +
                               "' needs TLS: give tls_ca_file (the CA that signed the server)");
    }
    if (!options.tls_server_name.empty()) {
      throw std::runtime_error("tls_server_name '" + options.tls_server_name +
                               "' needs TLS: give tls_ca_file (the CA that signed the server)");
    }
    return grpc::InsecureChannelCredentials();
  }
  grpc::SslCredentialsOptions ssl;
  ssl.pem_root_certs = ReadPemCertificates("tls_ca_file", options.tls_ca_file);
  ssl.pem_cert_chain = std::move(pair.cert_chain_pem);
  ssl.pem_private_key = std::move(pair.private_key_pem);
  return grpc::SslCredentials(ssl);
}

void ApplyChannelSecurityArgs(const ChannelSecurityOptions& options, grpc::ChannelArguments* args) {
  if (!options.tls_server_name.empty()) args->SetSslTargetNameOverride(options.tls_server_name);
}

std::string LoadCallToken(const ChannelSecurityOptions& options) {
  return LoadToken(options.token_file);
}

void AddCallToken(const std::string& token, grpc::ClientContext* context) {
  if (!token.empty()) context->AddMetadata("authorization", "Bearer " + token);
}

}  // namespace bathyray
