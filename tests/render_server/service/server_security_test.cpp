#include "render_server/service/server_security.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "tests/render_server/service/tls_test_support.h"

namespace bathyray {
namespace {

void WriteText(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

using testing::ExpectRuntimeError;

class ServerSecurityTest : public ::testing::Test {
 protected:
  ServerSecurityOptions Tls() const {
    ServerSecurityOptions options;
    options.tls_cert_file = pki_.File("server.pem");
    options.tls_key_file = pki_.File("server.key");
    return options;
  }
  std::shared_ptr<grpc::Channel> TlsChannel(const std::string& target, const std::string& ca,
                                            const std::string& cert = "",
                                            const std::string& key = "") const {
    grpc::SslCredentialsOptions ssl;
    ssl.pem_root_certs = ReadPemCertificates("ca", pki_.File(ca));
    if (!cert.empty()) {
      ssl.pem_cert_chain = ReadPemCertificates("cert", pki_.File(cert));
      ssl.pem_private_key = ReadPemPrivateKey("key", pki_.File(key));
    }
    return grpc::CreateChannel(target, grpc::SslCredentials(ssl));
  }

  testing::TestPki pki_;
};

TEST_F(ServerSecurityTest, NoFilesGiveInsecureCredentialsThatServePlainClients) {
  const testing::TokenTestServer server(MakeServerCredentials({}), "");
  const grpc::Status status = testing::CallListScenes(
      grpc::CreateChannel(server.target(), grpc::InsecureChannelCredentials()));
  EXPECT_TRUE(status.ok()) << status.error_message();
}

TEST_F(ServerSecurityTest, TlsServesClientsTrustingItsCaAndRefusesPlainOnes) {
  const testing::TokenTestServer server(MakeServerCredentials(Tls()), "");
  const grpc::Status ok = testing::CallListScenes(TlsChannel(server.target(), "ca.pem"));
  EXPECT_TRUE(ok.ok()) << ok.error_message();
  const grpc::Status plain = testing::CallListScenes(
      grpc::CreateChannel(server.target(), grpc::InsecureChannelCredentials()));
  EXPECT_EQ(plain.error_code(), grpc::StatusCode::UNAVAILABLE) << plain.error_message();
}

TEST_F(ServerSecurityTest, ClientCaRequiresAClientCertificateSignedByIt) {
  ServerSecurityOptions options = Tls();
  options.tls_client_ca_file = pki_.File("ca.pem");
  const testing::TokenTestServer server(MakeServerCredentials(options), "");
  const grpc::Status no_cert = testing::CallListScenes(TlsChannel(server.target(), "ca.pem"));
  EXPECT_EQ(no_cert.error_code(), grpc::StatusCode::UNAVAILABLE) << no_cert.error_message();
  const grpc::Status stranger = testing::CallListScenes(
      TlsChannel(server.target(), "ca.pem", "other_client.pem", "other_client.key"));
  EXPECT_EQ(stranger.error_code(), grpc::StatusCode::UNAVAILABLE) << stranger.error_message();
  const grpc::Status ok = testing::CallListScenes(
      TlsChannel(server.target(), "ca.pem", "client.pem", "client.key"));
  EXPECT_TRUE(ok.ok()) << ok.error_message();
}

TEST_F(ServerSecurityTest, BadFilesThrowNamingTheOptionFileAndProblem) {
  const std::string garbage = pki_.File("garbage.pem");
  WriteText(garbage, "this is not PEM\n");
  const std::string missing = pki_.File("missing.pem");

  ServerSecurityOptions options = Tls();
  options.tls_cert_file = missing;
  ExpectRuntimeError([&] { MakeServerCredentials(options); },
                     {"tls_cert_file", missing, "no such file"});
  options.tls_cert_file = pki_.dir().string();
  ExpectRuntimeError([&] { MakeServerCredentials(options); }, {"tls_cert_file", "directory"});
  options.tls_cert_file = garbage;
  ExpectRuntimeError([&] { MakeServerCredentials(options); },
                     {"tls_cert_file", garbage, "not a PEM certificate"});

  options = Tls();
  options.tls_key_file = garbage;
  ExpectRuntimeError([&] { MakeServerCredentials(options); },
                     {"tls_key_file", garbage, "not a PEM private key"});
  options.tls_key_file = pki_.File("client.key");
  ExpectRuntimeError([&] { MakeServerCredentials(options); },
                     {"tls_key_file", pki_.File("client.key"), "does not match",
                      pki_.File("server.pem")});
  options.tls_key_file = pki_.File("encrypted.key");
  ExpectRuntimeError([&] { MakeServerCredentials(options); },
                     {"tls_key_file", pki_.File("encrypted.key"), "encrypted"});

  options = Tls();
  options.tls_cert_file = pki_.File("expired.pem");
  options.tls_key_file = pki_.File("expired.key");
  ExpectRuntimeError([&] { MakeServerCredentials(options); },
                     {"tls_cert_file", pki_.File("expired.pem"), "expired on"});

  options = Tls();
  options.tls_client_ca_file = garbage;
  ExpectRuntimeError([&] { MakeServerCredentials(options); },
                     {"tls_client_ca_file", garbage, "not a PEM certificate"});
}

TEST_F(ServerSecurityTest, InconsistentOptionsThrowNamingThem) {
  ServerSecurityOptions options;
  options.tls_cert_file = pki_.File("server.pem");
  ExpectRuntimeError([&] { MakeServerCredentials(options); },
                     {"tls_cert_file", "without tls_key_file"});
  options = {};
  options.tls_key_file = pki_.File("server.key");
  ExpectRuntimeError([&] { MakeServerCredentials(options); },
                     {"tls_key_file", "without tls_cert_file"});
  options = {};
  options.tls_client_ca_file = pki_.File("ca.pem");
  ExpectRuntimeError([&] { MakeServerCredentials(options); },
                     {"tls_client_ca_file", "needs TLS"});
}

TEST_F(ServerSecurityTest, LoadTokenTrimsAndRejectsEmptyOrUnsendableTokens) {
  EXPECT_EQ(LoadToken(""), "");
  const std::string file = pki_.File("token");
  WriteText(file, "  \tFarm-Token_42.xyz~\r\n\n");
  EXPECT_EQ(LoadToken(file), "Farm-Token_42.xyz~");
  WriteText(file, "");
  ExpectRuntimeError([&] { LoadToken(file); }, {"token_file", file, "empty token"});
  WriteText(file, " \n\t\n");
  ExpectRuntimeError([&] { LoadToken(file); }, {"token_file", file, "empty token"});
  WriteText(file, "two words\n");
  ExpectRuntimeError([&] { LoadToken(file); }, {"token_file", file, "character 3 is 0x20"});
  WriteText(file, "line1\nline2");
  ExpectRuntimeError([&] { LoadToken(file); }, {"character 5 is 0x0A"});
  ExpectRuntimeError([&] { LoadToken(pki_.File("absent")); },
                     {"token_file", pki_.File("absent"), "no such file"});
}

TEST_F(ServerSecurityTest, CheckTokenAcceptsOnlyTheExactBearerToken) {
  const std::string token = "s3cret-Token";
  const testing::TokenTestServer server(MakeServerCredentials({}), token);
  const auto channel = grpc::CreateChannel(server.target(), grpc::InsecureChannelCredentials());
  const auto call = [&](const std::string& authorization) {
    return testing::CallListScenes(channel, [&](grpc::ClientContext* context) {
      context->AddMetadata("authorization", authorization);
    });
  };

  const grpc::Status missing = testing::CallListScenes(channel);
  EXPECT_EQ(missing.error_code(), grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_EQ(missing.error_message(), "missing authorization metadata");
  for (const std::string wrong :
       {"Bearer wrong", "Bearer s3cret-token", "Bearer s3cret-Token2", "Bearer s3cret-Toke",
        "Bearer ", "Basic s3cret-Token", "s3cret-Token", "Bearer  s3cret-Token"}) {
    const grpc::Status status = call(wrong);
    EXPECT_EQ(status.error_code(), grpc::StatusCode::UNAUTHENTICATED) << wrong;
    EXPECT_EQ(status.error_message(), "invalid token") << wrong;
  }
  for (const std::string right : {"Bearer s3cret-Token", "bearer s3cret-Token",
                                  "BEARER s3cret-Token"}) {
    const grpc::Status status = call(right);
    EXPECT_TRUE(status.ok()) << right << ": " << status.error_message();
  }
}

TEST_F(ServerSecurityTest, NoExpectedTokenLetsEveryCallThrough) {
  const testing::TokenTestServer server(MakeServerCredentials({}), "");
  const auto channel = grpc::CreateChannel(server.target(), grpc::InsecureChannelCredentials());
  EXPECT_TRUE(testing::CallListScenes(channel).ok());
  EXPECT_TRUE(testing::CallListScenes(channel, [](grpc::ClientContext* context) {
                context->AddMetadata("authorization", "Bearer anything");
              }).ok());
}

}  // namespace
}  // namespace bathyray
