// The browser console's server (dynamics_client/ui/console_server.h) on loopback port 0
// with a page folder of its own: PORT alone binds 127.0.0.1 only; with --ui-token-file
// every request (page, assets, API, WebSocket upgrade) needs the token as a Bearer
// header, a `token` query parameter or the cookie the page sets; the cookie is refused
// from another origin; TLS is HTTPS and WSS only, and refused plainly where civetweb
// cannot do it (without bathyray's OpenSSL 3 compat shim).
#include "dynamics_client/ui/console_server.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <cctype>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <thread>

#include "dynamics_client/dynamics/vehicle_model.h"
#include "proto/http/http_endpoint.h"
#include "tests/render_server/service/http_test_support.h"
#include "tests/render_server/service/tls_test_support.h"

namespace bathyray {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using testing::HttpCall;
using testing::HttpReply;

// Printable ASCII with the characters a cookie value cannot hold as they are.
constexpr char kToken[] = "console;Token,%41\"=x";
constexpr char kIndex[] = "<!doctype html><title>console page</title>";

std::string QueryToken() {
  std::string encoded;
  for (const char c : std::string(kToken)) {
    if (std::isalnum(static_cast<unsigned char>(c))) {
      encoded += c;
    } else {
      char hex[4];
      std::snprintf(hex, sizeof hex, "%%%02X", static_cast<unsigned char>(c));
      encoded += hex;
    }
  }
  return encoded;
}

BathymetryMap FlatMap() {
  BathymetryMap map;
  map.rows = map.cols = 20;
  map.cell_m = 10.0;
  map.north_min_m = map.east_min_m = -50.0;
  map.north_max_m = map.east_max_m = 150.0;
  map.depth_min_m = map.depth_max_m = 20.0;
  map.depth_m.assign(400, 20.0f);
  return map;
}

class ConsoleServerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    www_ = pki_.dir() / "www";
    std::filesystem::create_directories(www_);
    std::ofstream(www_ / "index.html") << kIndex;
    std::ofstream(www_ / "console.js") << "console.log('page');\n";
    token_file_ = pki_.File("ui_token.txt");
    std::ofstream(token_file_) << kToken << "\n";
    setup_ = LoadScenarioRun(std::string(BATHYRAY_SOURCE_DIR) + "/tests/e2e/ui_console.yaml");
    vehicle_ = MakeVehicleModel(setup_.vehicles.front().vehicle);
    model_ = std::make_unique<ConsoleModel>(setup_, FlatMap(), ConsoleModelOptions{});
    ControlVehicleInfo info;
    info.scenario = "test";
    info.vehicle = vehicle_.name;
    info.model = &vehicle_;
    info.step_s = 0.01;
    info.duration_s = 10.0;
    info.stop = &stop_;
    model_->Start(info);
  }

  ConsoleServerOptions Options(bool token) const {
    ConsoleServerOptions options;
    options.address = "0";  // --ui-port 0
    options.www_dir = www_.string();
    if (token) options.token_file = token_file_;
    return options;
  }

  static HttpCall Call(int port, const std::string& path, std::vector<std::string> headers = {}) {
    HttpCall call;
    call.port = port;
    call.path = path;
    call.headers = std::move(headers);
    return call;
  }
  static HttpReply Get(int port, const std::string& path, std::vector<std::string> headers = {}) {
    return testing::Http(Call(port, path, std::move(headers)));
  }
  static HttpReply Upgrade(int port, const std::string& path, std::vector<std::string> headers = {}) {
    std::vector<std::string> all = testing::WebSocketUpgradeHeaders();
    all.insert(all.end(), headers.begin(), headers.end());
    return Get(port, path, all);
  }
  static std::string Bearer(const std::string& token) { return "Authorization: Bearer " + token; }

  testing::TestPki pki_;
  std::filesystem::path www_;
  std::string token_file_;
  RunSetup setup_;
  VehicleModel vehicle_;
  std::atomic<bool> stop_{false};
  std::unique_ptr<ConsoleModel> model_;
};

TEST_F(ConsoleServerTest, PortAloneBindsLoopbackOnlyAndWithoutATokenServesAnyone) {
  EXPECT_EQ(ConsolePortAddress("8090"), "127.0.0.1:8090");
  ConsoleServer server(*model_, Options(false));
  ASSERT_GT(server.port(), 0);
  EXPECT_FALSE(server.tls());
  EXPECT_TRUE(testing::CanConnect("127.0.0.1", server.port()));
  EXPECT_FALSE(testing::CanConnect("127.0.0.2", server.port()));
  const HttpReply page = Get(server.port(), "/");
  EXPECT_EQ(page.status(), 200) << page.head << page.error;
  EXPECT_EQ(page.body, kIndex);
  EXPECT_EQ(page.Header("Set-Cookie"), "");
  EXPECT_EQ(Get(server.port(), "/api/state").status(), 200);
  EXPECT_EQ(Upgrade(server.port(), "/ws").status(), 101);
}

TEST_F(ConsoleServerTest, WithoutTheTokenEveryPathIsUnauthorized) {
  ConsoleServer server(*model_, Options(true));
  for (const std::string path : {"/", "/index.html", "/console.js", "/api/state",
                                 "/api/description", "/api/log.csv", "/nothing"}) {
    const HttpReply reply = Get(server.port(), path);
    EXPECT_EQ(reply.status(), 401) << path;
    EXPECT_THAT(reply.Header("WWW-Authenticate"), ::testing::StartsWith("Bearer")) << path;
    EXPECT_THAT(reply.body, Not(HasSubstr("console page"))) << path;
  }
  const HttpReply ws = Upgrade(server.port(), "/ws");
  EXPECT_EQ(ws.status(), 401) << ws.head << ws.error;
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_EQ(server.browsers(), 0u);
}

TEST_F(ConsoleServerTest, WrongTokensAreUnauthorizedWhereverTheyCome) {
  ConsoleServer server(*model_, Options(true));
  const std::string cookie = "bathyray_token_" + std::to_string(server.port());
  for (const std::vector<std::string>& headers :
       std::vector<std::vector<std::string>>{{Bearer("nope")},
                                             {Bearer(std::string(kToken) + "x")},
                                             {"Cookie: " + cookie + "=nope"},
                                             {"Cookie: other_cookie=" + QueryToken()}}) {
    EXPECT_EQ(Get(server.port(), "/api/state", headers).status(), 401) << headers.front();
    EXPECT_EQ(Upgrade(server.port(), "/ws", headers).status(), 401) << headers.front();
  }
  EXPECT_EQ(Get(server.port(), "/api/state?token=nope").status(), 401);
  EXPECT_EQ(Upgrade(server.port(), "/ws?token=nope").status(), 401);
  EXPECT_THAT(Get(server.port(), "/?token=nope").Header("WWW-Authenticate"),
              HasSubstr("invalid_token"));
}

TEST_F(ConsoleServerTest, TheRightTokenPassesAsBearerHeaderOrQueryParameter) {
  ConsoleServer server(*model_, Options(true));
  const HttpReply state = Get(server.port(), "/api/state", {Bearer(kToken)});
  EXPECT_EQ(state.status(), 200) << state.head << state.error;
  EXPECT_THAT(state.Header("Content-Type"), HasSubstr("application/json"));
  EXPECT_EQ(Get(server.port(), "/console.js", {Bearer(kToken)}).status(), 200);
  EXPECT_EQ(Get(server.port(), "/api/description?token=" + QueryToken()).status(), 200);
  EXPECT_EQ(Upgrade(server.port(), "/ws", {Bearer(kToken)}).status(), 101);
  // Browsers' WebSockets carry no headers: the page passes the token of its URL.
  const HttpReply ws = Upgrade(server.port(), "/ws?token=" + QueryToken());
  EXPECT_EQ(ws.status(), 101) << ws.head << ws.error;
  EXPECT_EQ(ws.Header("Upgrade"), "websocket");
}

TEST_F(ConsoleServerTest, ThePageOpenedWithTheTokenSetsACookieForItsOwnFiles) {
  ConsoleServer server(*model_, Options(true));
  const HttpReply page = Get(server.port(), "/?token=" + QueryToken());
  ASSERT_EQ(page.status(), 200) << page.head << page.error;
  EXPECT_EQ(page.body, kIndex);
  const std::string set_cookie = page.Header("Set-Cookie");
  const std::string name = "bathyray_token_" + std::to_string(server.port()) + "=";
  ASSERT_THAT(set_cookie, ::testing::StartsWith(name));
  EXPECT_THAT(set_cookie, HasSubstr("HttpOnly"));
  EXPECT_THAT(set_cookie, HasSubstr("SameSite=Strict"));
  EXPECT_THAT(set_cookie, Not(HasSubstr("Secure")));  // plain HTTP here
  const std::string cookie = "Cookie: " + set_cookie.substr(0, set_cookie.find(';'));
  // The value is percent-encoded: ; , " and % of the token do not break the header.
  EXPECT_THAT(cookie, Not(HasSubstr(kToken)));

  EXPECT_EQ(Get(server.port(), "/console.js", {cookie}).status(), 200);
  EXPECT_EQ(Get(server.port(), "/api/bathymetry.png", {"Cookie: a=b; " + cookie.substr(8)}).status(),
            200);
  const std::string own_origin = "Origin: http://127.0.0.1:" + std::to_string(server.port());
  EXPECT_EQ(Upgrade(server.port(), "/ws", {cookie, own_origin}).status(), 101);
  // Another page the browser has open (another site, or another port of this host)
  // gets the cookie added to its WebSocket too: refused.
  for (const std::string origin : {"Origin: http://evil.example", "Origin: http://127.0.0.1:1",
                                   "Origin: null"}) {
    const HttpReply foreign = Upgrade(server.port(), "/ws", {cookie, origin});
    EXPECT_EQ(foreign.status(), 403) << origin;
    EXPECT_EQ(Get(server.port(), "/api/state", {cookie, origin}).status(), 403) << origin;
  }
}

TEST_F(ConsoleServerTest, TokenAndTlsFilesAreCheckedAndNamedByFlag) {
  ConsoleServerOptions empty_token = Options(false);
  empty_token.token_file = pki_.File("empty_token.txt");
  std::ofstream(empty_token.token_file) << "  \n";
  testing::ExpectRuntimeError([&] { ConsoleServer server(*model_, empty_token); },
                              {"--ui-token-file", empty_token.token_file, "empty token"});
  ConsoleServerOptions no_key = Options(true);
  no_key.tls_cert_file = pki_.File("server.pem");
  testing::ExpectRuntimeError([&] { ConsoleServer server(*model_, no_key); },
                              {"--ui-tls-cert", pki_.File("server.pem"), "--ui-tls-key"});
}

// Without bathyray's compat shim (render_server/service/civetweb_tls_shim.c) Debian 12's
// civetweb cannot do TLS: the console must then refuse, naming the flag and the shim
// file. civetweb initialises once per process, so this runs in a fresh one (a
// "threadsafe" death test re-executes this test binary) with BATHYRAY_CIVETWEB_TLS_SHIM
// naming a file that does not exist.
TEST_F(ConsoleServerTest, TlsRefusedWithAClearErrorWithoutTheShim) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  const std::string missing = pki_.File("no_such_dir/libssl.so");
  EXPECT_EXIT(
      {
        setenv("BATHYRAY_CIVETWEB_TLS_SHIM", missing.c_str(), 1);
        ConsoleServerOptions options = Options(true);
        options.tls_cert_file = pki_.File("server.pem");
        options.tls_key_file = pki_.File("server.key");
        std::string error = "(no error)";
        try {
          ConsoleServer server(*model_, options);
        } catch (const std::runtime_error& e) {
          error = e.what();
        }
        std::string missing_parts;
        for (const std::string& part :
             {std::string("--ui-tls-cert '") + pki_.File("server.pem") + "'",
              std::string("the console"), std::string("cannot do TLS"), "'" + missing + "'",
              std::string("BATHYRAY_CIVETWEB_TLS_SHIM"), std::string("not served over plain HTTP")}) {
          if (error.find(part) == std::string::npos) missing_parts += " [" + part + "]";
        }
        if (CivetwebCanServeTls()) missing_parts += " [CivetwebCanServeTls() is true]";
        std::fprintf(stderr, "%s%s\nConsoleServer: %s\n",
                     missing_parts.empty() ? "refused as expected" : "wrong refusal, lacks:",
                     missing_parts.c_str(), error.c_str());
        // _Exit skips destructors: the child's own certificates go here.
        std::filesystem::remove_all(pki_.dir());
        std::_Exit(missing_parts.empty() ? 0 : 1);
      },
      ::testing::ExitedWithCode(0), "refused as expected");
}

// With the shim (the build tree's), TLS works: a failure here says why it does not.
TEST_F(ConsoleServerTest, TlsServesHttpsAndWssOnly) {
  ASSERT_TRUE(CivetwebCanServeTls()) << CivetwebTlsProblem();
  ConsoleServerOptions options = Options(true);
  options.tls_cert_file = pki_.File("server.pem");
  options.tls_key_file = pki_.File("server.key");
  ConsoleServer server(*model_, options);
  EXPECT_TRUE(server.tls());
  EXPECT_EQ(Get(server.port(), "/?token=" + QueryToken()).status(), 0);
  HttpCall page = Call(server.port(), "/?token=" + QueryToken());
  page.tls_ca_file = pki_.File("ca.pem");
  const HttpReply reply = testing::Http(page);
  ASSERT_EQ(reply.status(), 200) << reply.head << reply.error;
  EXPECT_THAT(reply.Header("Set-Cookie"), HasSubstr("; Secure"));
  HttpCall ws = Call(server.port(), "/ws?token=" + QueryToken(), testing::WebSocketUpgradeHeaders());
  ws.tls_ca_file = pki_.File("ca.pem");
  EXPECT_EQ(testing::Http(ws).status(), 101);
  HttpCall untrusted = page;
  untrusted.tls_ca_file = pki_.File("other_ca.pem");
  EXPECT_EQ(testing::Http(untrusted).status(), 0);
}

}  // namespace
}  // namespace bathyray
