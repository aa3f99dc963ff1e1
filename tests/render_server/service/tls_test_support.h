// Test certificates made with OpenSSL's C API at test time (nothing committed, nothing
// expires in the repository), and a tiny gRPC server whose ListScenes only checks the
// bearer token, and an exception-message matcher. Shared by the server's and the
// client's security tests.
//
// TestPki writes into a fresh temporary folder (removed on destruction):
//   ca.pem                         the farm CA (self-signed, P-256)
//   server.pem / server.key        signed by ca, SAN IP:127.0.0.1, DNS:localhost,
//                                  DNS:render-farm.test, serverAuth
//   client.pem / client.key        signed by ca, clientAuth
//   other_ca.pem                   an unrelated CA
//   other_client.pem / .key        signed by other_ca
//   expired.pem / expired.key      signed by ca, valid from 2 days ago to 1 day ago
//   encrypted.key                  server.key's twin, AES-encrypted with a pass phrase
#pragma once

#include <atomic>
#include <chrono>
#include <filesystem>
#include <functional>
#include <initializer_list>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>

#include <gmock/gmock.h>
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/x509.h>
#include <openssl/x509v3.h>
#include <unistd.h>

#include "bathyray/v1/render_service.grpc.pb.h"
#include "render_server/service/server_security.h"

namespace bathyray::testing {

struct OpenSslFree {
  void operator()(EVP_PKEY* key) const { EVP_PKEY_free(key); }
  void operator()(X509* cert) const { X509_free(cert); }
  void operator()(BIO* bio) const { BIO_free(bio); }
};
using TestKey = std::unique_ptr<EVP_PKEY, OpenSslFree>;
using TestCert = std::unique_ptr<X509, OpenSslFree>;

inline void OpenSslCheck(bool ok, const char* what) {
  if (!ok) throw std::runtime_error(std::string("test PKI: ") + what + " failed");
}

inline TestKey NewTestKey() {
  TestKey key(EVP_EC_gen("P-256"));
  OpenSslCheck(key != nullptr, "EVP_EC_gen");
  return key;
}

inline void AddTestExtension(X509* cert, X509V3_CTX* ctx, int nid, const char* value) {
  X509_EXTENSION* ext = X509V3_EXT_conf_nid(nullptr, ctx, nid, value);
  OpenSslCheck(ext != nullptr, value);
  OpenSslCheck(X509_add_ext(cert, ext, -1) == 1, "X509_add_ext");
  X509_EXTENSION_free(ext);
}

// issuer null: self-signed CA. Validity from now + not_before_s to now + not_after_s.
inline TestCert MakeTestCert(const std::string& common_name, EVP_PKEY* key, X509* issuer,
                             EVP_PKEY* issuer_key, const char* extended_usage, const char* san,
                             long not_before_s = -3600, long not_after_s = 3650L * 86400) {
  static std::atomic<long> serial{1};
  TestCert cert(X509_new());
  OpenSslCheck(cert != nullptr, "X509_new");
  X509_set_version(cert.get(), 2);
  ASN1_INTEGER_set(X509_get_serialNumber(cert.get()), serial++);
  X509_gmtime_adj(X509_getm_notBefore(cert.get()), not_before_s);
  X509_gmtime_adj(X509_getm_notAfter(cert.get()), not_after_s);
  X509_set_pubkey(cert.get(), key);
  X509_NAME* name = X509_get_subject_name(cert.get());
  X509_NAME_add_entry_by_txt(name, "O", MBSTRING_ASC,
                             reinterpret_cast<const unsigned char*>("Bathyray test"), -1, -1, 0);
  X509_NAME_add_entry_by_txt(name, "CN", MBSTRING_ASC,
                             reinterpret_cast<const unsigned char*>(common_name.c_str()), -1, -1,
                             0);
  X509* signer = issuer != nullptr ? issuer : cert.get();
  X509_set_issuer_name(cert.get(), X509_get_subject_name(signer));
  X509V3_CTX ctx;
  X509V3_set_ctx(&ctx, signer, cert.get(), nullptr, nullptr, 0);
  AddTestExtension(cert.get(), &ctx, NID_subject_key_identifier, "hash");
  if (issuer == nullptr) {
    AddTestExtension(cert.get(), &ctx, NID_basic_constraints, "critical,CA:TRUE");
    AddTestExtension(cert.get(), &ctx, NID_key_usage, "critical,keyCertSign,cRLSign");
  } else {
    AddTestExtension(cert.get(), &ctx, NID_authority_key_identifier, "keyid:always");
    AddTestExtension(cert.get(), &ctx, NID_basic_constraints, "critical,CA:FALSE");
    AddTestExtension(cert.get(), &ctx, NID_key_usage, "critical,digitalSignature");
    AddTestExtension(cert.get(), &ctx, NID_ext_key_usage, extended_usage);
    if (san != nullptr) AddTestExtension(cert.get(), &ctx, NID_subject_alt_name, san);
  }
  OpenSslCheck(X509_sign(cert.get(), issuer_key != nullptr ? issuer_key : key, EVP_sha256()) > 0,
               "X509_sign");
  return cert;
}

class TestPki {
 public:
  TestPki() {
    static std::atomic<int> counter{0};
    dir_ = std::filesystem::temp_directory_path() /
           ("bathyray_tls_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
    std::filesystem::create_directories(dir_);
    constexpr const char* kServerSan = "IP:127.0.0.1,DNS:localhost,DNS:render-farm.test";
    const TestKey ca_key = NewTestKey();
    const TestCert ca = MakeTestCert("Bathyray test CA", ca_key.get(), nullptr, nullptr, "", nullptr);
    WriteCert(ca.get(), "ca.pem");
    const TestKey server_key = NewTestKey();
    WriteKey(server_key.get(), "server.key");
    WriteCert(MakeTestCert("render-farm.test", server_key.get(), ca.get(), ca_key.get(),
                           "serverAuth", kServerSan).get(),
              "server.pem");
    WriteKey(server_key.get(), "encrypted.key", true);
    const TestKey client_key = NewTestKey();
    WriteKey(client_key.get(), "client.key");
    WriteCert(MakeTestCert("auv-client", client_key.get(), ca.get(), ca_key.get(), "clientAuth",
                           nullptr).get(),
              "client.pem");
    const TestKey expired_key = NewTestKey();
    WriteKey(expired_key.get(), "expired.key");
    WriteCert(MakeTestCert("render-farm.test", expired_key.get(), ca.get(), ca_key.get(),
                           "serverAuth", kServerSan, -2 * 86400, -86400).get(),
              "expired.pem");
    const TestKey other_ca_key = NewTestKey();
    const TestCert other_ca =
        MakeTestCert("Other CA", other_ca_key.get(), nullptr, nullptr, "", nullptr);
    WriteCert(other_ca.get(), "other_ca.pem");
    const TestKey other_client_key = NewTestKey();
    WriteKey(other_client_key.get(), "other_client.key");
    WriteCert(MakeTestCert("stranger", other_client_key.get(), other_ca.get(), other_ca_key.get(),
                           "clientAuth", nullptr).get(),
              "other_client.pem");
  }
  ~TestPki() {
    std::error_code ignored;
    std::filesystem::remove_all(dir_, ignored);
  }
  TestPki(const TestPki&) = delete;
  TestPki& operator=(const TestPki&) = delete;

  // The path of one of the files listed at the top.
  std::string File(const std::string& name) const { return (dir_ / name).string(); }
  const std::filesystem::path& dir() const { return dir_; }

 private:
  void WriteCert(X509* cert, const std::string& name) const {
    std::unique_ptr<BIO, OpenSslFree> bio(BIO_new_file(File(name).c_str(), "w"));
    OpenSslCheck(bio && PEM_write_bio_X509(bio.get(), cert) == 1, "PEM_write_bio_X509");
  }
  void WriteKey(EVP_PKEY* key, const std::string& name, bool encrypted = false) const {
    std::unique_ptr<BIO, OpenSslFree> bio(BIO_new_file(File(name).c_str(), "w"));
    char passphrase[] = "bathyray";
    OpenSslCheck(bio && PEM_write_bio_PrivateKey(
                            bio.get(), key, encrypted ? EVP_aes_128_cbc() : nullptr,
                            encrypted ? reinterpret_cast<unsigned char*>(passphrase) : nullptr,
                            encrypted ? 8 : 0, nullptr, nullptr) == 1,
                 "PEM_write_bio_PrivateKey");
  }

  std::filesystem::path dir_;
};

// A RenderService whose ListScenes answers CheckToken's verdict; every other rpc is
// left UNIMPLEMENTED.
class TokenCheckingService final : public v1::RenderService::Service {
 public:
  explicit TokenCheckingService(std::string token) : token_(std::move(token)) {}
  grpc::Status ListScenes(grpc::ServerContext* context, const v1::ListScenesRequest* /*request*/,
                          v1::ListScenesResponse* /*response*/) override {
    return CheckToken(*context, token_);
  }

 private:
  std::string token_;
};

// The service above on 127.0.0.1 with the given credentials, on a free port.
class TokenTestServer {
 public:
  TokenTestServer(const std::shared_ptr<grpc::ServerCredentials>& credentials, std::string token)
      : service_(std::move(token)) {
    grpc::ServerBuilder builder;
    builder.AddListeningPort("127.0.0.1:0", credentials, &port_);
    builder.RegisterService(&service_);
    server_ = builder.BuildAndStart();
    if (!server_ || port_ == 0) throw std::runtime_error("test server did not start");
  }
  ~TokenTestServer() { server_->Shutdown(std::chrono::system_clock::now()); }
  std::string target() const { return "127.0.0.1:" + std::to_string(port_); }

 private:
  TokenCheckingService service_;
  std::unique_ptr<grpc::Server> server_;
  int port_ = 0;
};

// One ListScenes call; `prepare` may add metadata to its context first.
inline grpc::Status CallListScenes(
    const std::shared_ptr<grpc::Channel>& channel,
    const std::function<void(grpc::ClientContext*)>& prepare = {}) {
  auto stub = v1::RenderService::NewStub(channel);
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(20));
  if (prepare) prepare(&context);
  v1::ListScenesRequest request;
  v1::ListScenesResponse response;
  return stub->ListScenes(&context, request, &response);
}

// Runs body, which must throw std::runtime_error whose message holds every fragment.
inline void ExpectRuntimeError(const std::function<void()>& body,
                               std::initializer_list<std::string> fragments) {
  try {
    body();
    ADD_FAILURE() << "no exception; expected one mentioning " << *fragments.begin();
  } catch (const std::runtime_error& e) {
    for (const std::string& fragment : fragments) {
      EXPECT_THAT(e.what(), ::testing::HasSubstr(fragment));
    }
  }
}

}  // namespace bathyray::testing
