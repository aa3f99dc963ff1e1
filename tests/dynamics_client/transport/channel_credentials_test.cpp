#include "dynamics_client/transport/channel_credentials.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "render_server/service/server_security.h"
#include "tests/render_server/service/tls_test_support.h"

namespace bathyray {
namespace {

using testing::ExpectRuntimeError;

// A render_server-like endpoint (server_security.h) and clients built the way
// dynamics_client builds them: credentials, channel arguments, call token.
class ChannelCredentialsTest : public ::testing::Test {
 protected:
  ServerSecurityOptions ServerTls(bool require_client_cert = false) const {
    ServerSecurityOptions options;
    options.tls_cert_file = pki_.File("server.pem");
    options.tls_key_file = pki_.File("server.key");
    if (require_client_cert) options.tls_client_ca_file = pki_.File("ca.pem");
    return options;
  }
  ChannelSecurityOptions ClientTls(const std::string& ca = "ca.pem") const {
    ChannelSecurityOptions options;
    options.tls_ca_file = pki_.File(ca);
    return options;
  }
  static grpc::Status Call(const std::string& target, const ChannelSecurityOptions& options,
                           const std::string& token = "") {
    grpc::ChannelArguments args;
    ApplyChannelSecurityArgs(options, &args);
    const auto channel =
        grpc::CreateCustomChannel(target, MakeChannelCredentials(options), args);
    return testing::CallListScenes(
        channel, [&](grpc::ClientContext* context) { AddCallToken(token, context); });
  }

  testing::TestPki pki_;
};

TEST_F(ChannelCredentialsTest, NoOptionsGiveAPlainChannel) {
  const testing::TokenTestServer server(MakeServerCredentials({}), "");
  const grpc::Status status = Call(server.target(), {});
  EXPECT_TRUE(status.ok()) << status.error_message();
}

TEST_F(ChannelCredentialsTest, TlsWorksWithTheRightCaAndFailsWithAnother) {
  const testing::TokenTestServer server(MakeServerCredentials(ServerTls()), "");
  const grpc::Status ok = Call(server.target(), ClientTls());
  EXPECT_TRUE(ok.ok()) << ok.error_message();
  const grpc::Status wrong_ca = Call(server.target(), ClientTls("other_ca.pem"));
  EXPECT_EQ(wrong_ca.error_code(), grpc::StatusCode::UNAVAILABLE) << wrong_ca.error_message();
  const grpc::Status plain = Call(server.target(), {});
  EXPECT_EQ(plain.error_code(), grpc::StatusCode::UNAVAILABLE) << plain.error_message();
}

TEST_F(ChannelCredentialsTest, ServerNameOverrideIsCheckedAgainstTheCertificate) {
  const testing::TokenTestServer server(MakeServerCredentials(ServerTls()), "");
  // The server certificate names 127.0.0.1, localhost and render-farm.test.
  ChannelSecurityOptions options = ClientTls();
  options.tls_server_name = "render-farm.test";
  const grpc::Status ok = Call(server.target(), options);
  EXPECT_TRUE(ok.ok()) << ok.error_message();
  const grpc::Status by_name = Call("localhost:" + server.target().substr(10), ClientTls());
  EXPECT_TRUE(by_name.ok()) << by_name.error_message();
  options.tls_server_name = "other-farm.test";
  const grpc::Status wrong = Call(server.target(), options);
  EXPECT_EQ(wrong.error_code(), grpc::StatusCode::UNAVAILABLE) << wrong.error_message();
}

TEST_F(ChannelCredentialsTest, RequiredClientCertificateMustBeSignedByTheClientCa) {
  const testing::TokenTestServer server(MakeServerCredentials(ServerTls(true)), "");
  const grpc::Status no_cert = Call(server.target(), ClientTls());
  EXPECT_EQ(no_cert.error_code(), grpc::StatusCode::UNAVAILABLE) << no_cert.error_message();
  ChannelSecurityOptions options = ClientTls();
  options.tls_cert_file = pki_.File("other_client.pem");
  options.tls_key_file = pki_.File("other_client.key");
  const grpc::Status stranger = Call(server.target(), options);
  EXPECT_EQ(stranger.error_code(), grpc::StatusCode::UNAVAILABLE) << stranger.error_message();
  options.tls_cert_file = pki_.File("client.pem");
  options.tls_key_file = pki_.File("client.key");
  const grpc::Status ok = Call(server.target(), options);
  EXPECT_TRUE(ok.ok()) << ok.error_message();
}

TEST_F(ChannelCredentialsTest, TokenMissingOrWrongIsUnauthenticatedRightIsOk) {
  const std::string token_file = pki_.File("farm.token");
  std::ofstream(token_file) << "farm-7f3a9c\n";
  ChannelSecurityOptions options = ClientTls();
  options.token_file = token_file;
  const std::string token = LoadCallToken(options);
  EXPECT_EQ(token, "farm-7f3a9c");
  EXPECT_EQ(LoadCallToken({}), "");

  const testing::TokenTestServer server(MakeServerCredentials(ServerTls()), LoadToken(token_file));
  const grpc::Status missing = Call(server.target(), options, "");
  EXPECT_EQ(missing.error_code(), grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_EQ(missing.error_message(), "missing authorization metadata");
  const grpc::Status wrong = Call(server.target(), options, "farm-7f3a9d");
  EXPECT_EQ(wrong.error_code(), grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_EQ(wrong.error_message(), "invalid token");
  const grpc::Status right = Call(server.target(), options, token);
  EXPECT_TRUE(right.ok()) << right.error_message();
}

TEST_F(ChannelCredentialsTest, TokenAlsoWorksOnAPlainChannel) {
  const testing::TokenTestServer server(MakeServerCredentials({}), "lan-token");
  EXPECT_EQ(Call(server.target(), {}, "").error_code(), grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_TRUE(Call(server.target(), {}, "lan-token").ok());
}

TEST_F(ChannelCredentialsTest, BadFilesAndOptionsThrowNamingThem) {
  const std::string garbage = pki_.File("garbage.pem");
  std::ofstream(garbage) << "-----BEGIN CERTIFICATE-----\nnot base64 at all\n";
  const std::string missing = pki_.File("missing.pem");

  ExpectRuntimeError([&] { MakeChannelCredentials(ClientTls("missing.pem")); },
                     {"tls_ca_file", missing, "no such file"});
  ExpectRuntimeError([&] { MakeChannelCredentials(ClientTls("garbage.pem")); },
                     {"tls_ca_file", garbage, "not a PEM certificate"});

  ChannelSecurityOptions options = ClientTls();
  options.tls_cert_file = pki_.File("client.pem");
  ExpectRuntimeError([&] { MakeChannelCredentials(options); },
                     {"tls_cert_file", pki_.File("client.pem"), "without tls_key_file"});
  options.tls_key_file = pki_.File("server.key");
  ExpectRuntimeError([&] { MakeChannelCredentials(options); },
                     {"tls_key_file", pki_.File("server.key"), "does not match",
                      pki_.File("client.pem")});
  options.tls_key_file = garbage;
  ExpectRuntimeError([&] { MakeChannelCredentials(options); },
                     {"tls_key_file", garbage, "not a PEM private key"});
  options.tls_cert_file = pki_.File("expired.pem");
  options.tls_key_file = pki_.File("expired.key");
  ExpectRuntimeError([&] { MakeChannelCredentials(options); },
                     {"tls_cert_file", pki_.File("expired.pem"), "expired on"});

  options = {};
  options.tls_cert_file = pki_.File("client.pem");
  options.tls_key_file = pki_.File("client.key");
  ExpectRuntimeError([&] { MakeChannelCredentials(options); }, {"tls_cert_file", "tls_ca_file"});
  options = {};
  options.tls_server_name = "render-farm.test";
  ExpectRuntimeError([&] { MakeChannelCredentials(options); },
                     {"tls_server_name", "render-farm.test", "tls_ca_file"});

  options = {};
  options.token_file = missing;
  ExpectRuntimeError([&] { LoadCallToken(options); }, {"token_file", missing, "no such file"});
}

// The string value of a channel argument, or nullptr when it is not set.
const char* StringArg(const grpc::ChannelArguments& args, const char* key) {
  const grpc_channel_args c_args = args.c_channel_args();
  for (size_t i = 0; i < c_args.num_args; ++i) {
    if (std::string(c_args.args[i].key) == key && c_args.args[i].type == GRPC_ARG_STRING) {
      return c_args.args[i].value.string;
    }
  }
  return nullptr;
}

TEST_F(ChannelCredentialsTest, SecurityArgsSetTheTargetNameOverrideOnlyWhenNamed) {
  grpc::ChannelArguments args;
  ApplyChannelSecurityArgs(ClientTls(), &args);
  EXPECT_EQ(StringArg(args, GRPC_SSL_TARGET_NAME_OVERRIDE_ARG), nullptr);
  ChannelSecurityOptions options = ClientTls();
  options.tls_server_name = "render-farm.test";
  ApplyChannelSecurityArgs(options, &args);
  EXPECT_STREQ(StringArg(args, GRPC_SSL_TARGET_NAME_OVERRIDE_ARG), "render-farm.test");
}

}  // namespace
}  // namespace bathyray
