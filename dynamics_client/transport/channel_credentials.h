// The client's side of render_server security: TLS channel credentials (verify the
// server against a CA, optionally present a client certificate for mutual TLS, check a
// different name than the target's host) and the bearer token sent with each call
// ("authorization: Bearer <token>"). Files are checked when the channel is made, so a
// bad file fails before any frame with the option and file named.
//
// The token goes as call metadata (AddCallToken), not as gRPC call credentials, so it is
// sent on plain TCP too (gRPC drops call credentials on insecure channels); there it
// travels in clear. The embedded in-process service needs none of this.
#pragma once

#include <memory>
#include <string>

#include <grpcpp/client_context.h>
#include <grpcpp/security/credentials.h>
#include <grpcpp/support/channel_arguments.h>

namespace bathyray {

struct ChannelSecurityOptions {
  // Non-empty: TLS, verify the server's certificate against these PEM CAs.
  std::string tls_ca_file;
  // Client certificate (chain, leaf first) and its unencrypted key, both or neither;
  // for servers that require one. Need tls_ca_file.
  std::string tls_cert_file, tls_key_file;
  // Name checked against the server certificate instead of the target's host (e.g. the
  // certificate says "render-farm" and the target is an IP address). Needs tls_ca_file.
  std::string tls_server_name;
  // Sends "authorization: Bearer <token>" (LoadCallToken reads it).
  std::string token_file;
};

// Insecure credentials when no TLS option is set, else TLS credentials. Throws
// std::runtime_error naming the option and file (missing, unreadable, not PEM, expired
// client certificate, key not matching the certificate) or the inconsistent options
// (a certificate without key, TLS options without tls_ca_file).
std::shared_ptr<grpc::ChannelCredentials> MakeChannelCredentials(
    const ChannelSecurityOptions& options);

// Adds the channel arguments security needs: the TLS target name override when
// tls_server_name is set. Leaves the other arguments alone.
void ApplyChannelSecurityArgs(const ChannelSecurityOptions& options, grpc::ChannelArguments* args);

// The token of options.token_file, as render_server's LoadToken reads it ("" when no
// file). Throws std::runtime_error naming the file.
std::string LoadCallToken(const ChannelSecurityOptions& options);

// Adds "authorization: Bearer <token>" to a call; no-op when the token is empty. Call
// before the RPC starts.
void AddCallToken(const std::string& token, grpc::ClientContext* context);

}  // namespace bathyray
