#include "render_server/service/server_metrics.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "render_server/service/render_server_runner.h"
#include "render_server/service/server_security.h"
#include "tests/render_server/service/http_test_support.h"
#include "tests/render_server/service/tls_test_support.h"

namespace bathyray {
namespace {

using ::testing::HasSubstr;
using Labels = std::map<std::string, std::string>;

struct Sample {
  std::string name;
  Labels labels;
  double value = 0.0;
};

// Parses Prometheus text exposition lines `name{k="v",...} value` (no escapes needed:
// our label values are plain identifiers and numbers).
std::vector<Sample> ParseExposition(const std::string& text) {
  std::vector<Sample> samples;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    Sample sample;
    const size_t brace = line.find('{');
    const size_t space = line.rfind(' ');
    if (brace != std::string::npos && brace < space) {
      sample.name = line.substr(0, brace);
      const size_t close = line.find('}', brace);
      std::string body = line.substr(brace + 1, close - brace - 1);
      size_t pos = 0;
      while (pos < body.size()) {
        const size_t eq = body.find('=', pos);
        const size_t end_quote = body.find('"', eq + 2);
        sample.labels[body.substr(pos, eq - pos)] = body.substr(eq + 2, end_quote - eq - 2);
        pos = end_quote + 2;  // skip `",`
      }
    } else {
      sample.name = line.substr(0, space);
    }
    sample.value = std::stod(line.substr(space + 1));
    samples.push_back(sample);
  }
  return samples;
}

std::optional<double> Find(const std::vector<Sample>& samples, const std::string& name,
                           const Labels& labels = {}) {
  for (const Sample& sample : samples) {
    if (sample.name == name && sample.labels == labels) return sample.value;
  }
  return std::nullopt;
}

// The cumulative count of the bucket whose upper bound is le_s (parsed as a number).
std::optional<double> Bucket(const std::vector<Sample>& samples, const std::string& sensor,
                             double le_s) {
  for (const Sample& sample : samples) {
    if (sample.name != "bathyray_request_latency_seconds_bucket") continue;
    const auto sensor_it = sample.labels.find("sensor");
    const auto le_it = sample.labels.find("le");
    if (sensor_it == sample.labels.end() || le_it == sample.labels.end()) continue;
    if (sensor_it->second != sensor) continue;
    const double le = le_it->second == "+Inf" ? INFINITY : std::stod(le_it->second);
    // Bounds are written with 16 significant digits, so they read back exactly.
    if (le == le_s) return sample.value;
  }
  return std::nullopt;
}

TEST(ServerMetricsTest, RequestCountsByStatusAndRaysAppearInTheExposition) {
  ServerMetrics metrics("");
  EXPECT_EQ(metrics.port(), 0);
  metrics.RecordRequest("side_scan", grpc::StatusCode::OK, 0.01, 4096);
  metrics.RecordRequest("side_scan", grpc::StatusCode::OK, 0.02, 4096);
  metrics.RecordRequest("side_scan", grpc::StatusCode::INVALID_ARGUMENT, 0.0001, 0);
  metrics.RecordRequest("multibeam", grpc::StatusCode::RESOURCE_EXHAUSTED, 0.0002, 0);
  metrics.RecordRequest("camera", grpc::StatusCode::OK, 0.1, 0);
  metrics.RecordRequest("echo_sounder", grpc::StatusCode::OK, 0.003, 1024);
  metrics.RecordRequest("load_scene", grpc::StatusCode::NOT_FOUND, 0.001, 0);
  metrics.RecordRequest("list_scenes", grpc::StatusCode::UNAUTHENTICATED, 0.001, 0);

  const std::vector<Sample> s = ParseExposition(metrics.TextExposition());
  EXPECT_EQ(Find(s, "bathyray_requests_total", {{"sensor", "side_scan"}, {"code", "OK"}}), 2.0);
  EXPECT_EQ(Find(s, "bathyray_requests_total",
                 {{"sensor", "side_scan"}, {"code", "INVALID_ARGUMENT"}}),
            1.0);
  EXPECT_EQ(Find(s, "bathyray_requests_total",
                 {{"sensor", "multibeam"}, {"code", "RESOURCE_EXHAUSTED"}}),
            1.0);
  EXPECT_EQ(Find(s, "bathyray_requests_total", {{"sensor", "camera"}, {"code", "OK"}}), 1.0);
  EXPECT_EQ(Find(s, "bathyray_requests_total", {{"sensor", "load_scene"}, {"code", "NOT_FOUND"}}),
            1.0);
  EXPECT_EQ(Find(s, "bathyray_requests_total",
                 {{"sensor", "list_scenes"}, {"code", "UNAUTHENTICATED"}}),
            1.0);
  // Known sensors' OK series exist (at 0) before their first request.
  EXPECT_EQ(Find(s, "bathyray_requests_total", {{"sensor", "upload_scene"}, {"code", "OK"}}), 0.0);
  EXPECT_EQ(Find(s, "bathyray_requests_total", {{"sensor", "multibeam"}, {"code", "OK"}}), 0.0);
  EXPECT_FALSE(Find(s, "bathyray_requests_total", {{"sensor", "camera"}, {"code", "INTERNAL"}}));
  EXPECT_EQ(Find(s, "bathyray_rays_total"), 4096.0 * 2 + 1024.0);
  EXPECT_EQ(Find(s, "bathyray_request_latency_seconds_count", {{"sensor", "side_scan"}}), 3.0);
  EXPECT_NEAR(*Find(s, "bathyray_request_latency_seconds_sum", {{"sensor", "side_scan"}}),
              0.0301, 1e-12);
  EXPECT_EQ(Find(s, "bathyray_request_latency_seconds_count", {{"sensor", "describe_scene"}}),
            0.0);
}

TEST(ServerMetricsTest, LatencyHistogramBucketsAreCumulativeAtTheDocumentedBounds) {
  ServerMetrics metrics("");
  // One observation inside each documented bucket plus one beyond 10 s.
  const auto& bounds = ServerMetrics::kLatencyBucketsS;
  for (size_t i = 0; i < bounds.size(); ++i) {
    const double lower = i == 0 ? 0.0 : bounds[i - 1];
    metrics.RecordRequest("multibeam", grpc::StatusCode::OK, 0.5 * (lower + bounds[i]), 0);
  }
  metrics.RecordRequest("multibeam", grpc::StatusCode::OK, 25.0, 0);
  // Exactly on a bound counts in that bucket (le = less or equal).
  metrics.RecordRequest("camera", grpc::StatusCode::OK, 0.002, 0);
  // Negative and NaN latencies count as 0 s.
  metrics.RecordRequest("camera", grpc::StatusCode::OK, -1.0, 0);
  metrics.RecordRequest("camera", grpc::StatusCode::OK, std::nan(""), 0);

  const std::vector<Sample> s = ParseExposition(metrics.TextExposition());
  EXPECT_DOUBLE_EQ(bounds.front(), 0.0005);
  EXPECT_DOUBLE_EQ(bounds.back(), 10.0);
  for (size_t i = 0; i < bounds.size(); ++i) {
    EXPECT_EQ(Bucket(s, "multibeam", bounds[i]), static_cast<double>(i + 1)) << bounds[i];
    if (i > 0) {
      EXPECT_LE(bounds[i] / bounds[i - 1], 2.5);
      EXPECT_GE(bounds[i] / bounds[i - 1], 2.0);
    }
  }
  EXPECT_EQ(Bucket(s, "multibeam", INFINITY), static_cast<double>(bounds.size() + 1));
  EXPECT_EQ(Bucket(s, "camera", 0.001), 2.0);
  EXPECT_EQ(Bucket(s, "camera", 0.002), 3.0);
  EXPECT_EQ(Find(s, "bathyray_request_latency_seconds_sum", {{"sensor", "camera"}}), 0.002);
}

TEST(ServerMetricsTest, GaugesAndEvictionsReportTheLastValues) {
  ServerMetrics metrics("");
  std::vector<Sample> s = ParseExposition(metrics.TextExposition());
  EXPECT_EQ(Find(s, "bathyray_serving"), 1.0);
  EXPECT_EQ(Find(s, "bathyray_queue_depth"), 0.0);
  EXPECT_EQ(Find(s, "bathyray_scene_evictions_total"), 0.0);

  metrics.SetQueueDepth(17);
  metrics.SetQueueDepth(5);
  metrics.SetInFlight(3);
  metrics.SetScenesCached(2, 123456789012ull);
  metrics.RecordSceneEviction();
  metrics.RecordSceneEviction();
  metrics.SetServing(false);
  s = ParseExposition(metrics.TextExposition());
  EXPECT_EQ(Find(s, "bathyray_queue_depth"), 5.0);
  EXPECT_EQ(Find(s, "bathyray_requests_in_flight"), 3.0);
  EXPECT_EQ(Find(s, "bathyray_scenes_cached"), 2.0);
  EXPECT_EQ(Find(s, "bathyray_scene_cache_bytes"), 123456789012.0);
  EXPECT_EQ(Find(s, "bathyray_scene_evictions_total"), 2.0);
  EXPECT_EQ(Find(s, "bathyray_serving"), 0.0);
  const std::string text = metrics.TextExposition();
  EXPECT_THAT(text, HasSubstr("# TYPE bathyray_requests_total counter"));
  EXPECT_THAT(text, HasSubstr("# TYPE bathyray_request_latency_seconds histogram"));
  EXPECT_THAT(text, HasSubstr("# TYPE bathyray_serving gauge"));
}

TEST(ServerMetricsTest, UnknownSensorsAndCodesAreCountedNotLost) {
  ServerMetrics metrics("");
  EXPECT_TRUE(ServerMetrics::IsKnownSensor("describe_scene"));
  EXPECT_FALSE(ServerMetrics::IsKnownSensor("sss"));
  metrics.RecordRequest("sss", grpc::StatusCode::OK, 0.001, 10);
  metrics.RecordRequest("camera", static_cast<grpc::StatusCode>(99), 0.001, 0);
  const std::vector<Sample> s = ParseExposition(metrics.TextExposition());
  EXPECT_EQ(Find(s, "bathyray_requests_total", {{"sensor", "other"}, {"code", "OK"}}), 1.0);
  EXPECT_EQ(Find(s, "bathyray_requests_total", {{"sensor", "camera"}, {"code", "UNKNOWN"}}), 1.0);
  EXPECT_EQ(Find(s, "bathyray_rays_total"), 10.0);
  EXPECT_EQ(ServerMetrics::StatusCodeName(grpc::StatusCode::DEADLINE_EXCEEDED),
            "DEADLINE_EXCEEDED");
  EXPECT_EQ(ServerMetrics::StatusCodeName(grpc::StatusCode::UNAUTHENTICATED), "UNAUTHENTICATED");
}

TEST(ServerMetricsTest, ConcurrentRecordsSumExactly) {
  ServerMetrics metrics("");
  constexpr int kThreads = 4;
  constexpr int kPerThread = 20000;
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&metrics, t] {
      const grpc::StatusCode code =
          t % 2 == 0 ? grpc::StatusCode::OK : grpc::StatusCode::DEADLINE_EXCEEDED;
      for (int i = 0; i < kPerThread; ++i) {
        metrics.RecordRequest("echo_sounder", code, 0.004, 1000 + static_cast<uint64_t>(t));
        metrics.RecordRequest(ServerMetrics::kSensors[static_cast<size_t>(i) % ServerMetrics::kSensors.size()],
                              grpc::StatusCode::INTERNAL, 0.0, 0);
      }
    });
  }
  for (std::thread& thread : threads) thread.join();

  const std::vector<Sample> s = ParseExposition(metrics.TextExposition());
  constexpr double kKinds = ServerMetrics::kSensors.size();
  constexpr double kHalf = kThreads / 2 * kPerThread;
  EXPECT_EQ(Find(s, "bathyray_requests_total", {{"sensor", "echo_sounder"}, {"code", "OK"}}), kHalf);
  EXPECT_EQ(Find(s, "bathyray_requests_total",
                 {{"sensor", "echo_sounder"}, {"code", "DEADLINE_EXCEEDED"}}),
            kHalf);
  for (std::string_view sensor : ServerMetrics::kSensors) {
    EXPECT_EQ(Find(s, "bathyray_requests_total",
                   {{"sensor", std::string(sensor)}, {"code", "INTERNAL"}}),
              kThreads * kPerThread / kKinds)
        << sensor;
  }
  EXPECT_EQ(Find(s, "bathyray_rays_total"), double{kPerThread} * (1000 + 1001 + 1002 + 1003));
  EXPECT_EQ(Find(s, "bathyray_request_latency_seconds_count", {{"sensor", "echo_sounder"}}),
            kThreads * kPerThread + kThreads * kPerThread / kKinds);
  EXPECT_EQ(Bucket(s, "echo_sounder", 0.002), kThreads * kPerThread / kKinds);
  EXPECT_EQ(Bucket(s, "echo_sounder", 0.005), kThreads * kPerThread * (kKinds + 1) / kKinds);
}

// A bare HTTP/1.0 GET over a socket: returns the whole response, headers included.
std::string HttpGet(int port, const std::string& path) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) throw std::runtime_error("socket failed");
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<uint16_t>(port));
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::connect(fd, reinterpret_cast<const sockaddr*>(&address), sizeof address) != 0) {
    ::close(fd);
    throw std::runtime_error("connect to port " + std::to_string(port) + " failed");
  }
  const std::string request = "GET " + path + " HTTP/1.0\r\nHost: 127.0.0.1\r\n\r\n";
  size_t sent = 0;
  while (sent < request.size()) {
    const ssize_t n = ::send(fd, request.data() + sent, request.size() - sent, 0);
    if (n <= 0) break;
    sent += static_cast<size_t>(n);
  }
  std::string response;
  char buffer[4096];
  ssize_t n = 0;
  while ((n = ::recv(fd, buffer, sizeof buffer, 0)) > 0) response.append(buffer, static_cast<size_t>(n));
  ::close(fd);
  return response;
}

std::string StatusLine(const std::string& response) {
  return response.substr(0, response.find("\r\n"));
}

TEST(ServerMetricsTest, HttpExposerServesTheTextFormatOnGetMetrics) {
  ServerMetrics metrics("127.0.0.1:0");
  ASSERT_GT(metrics.port(), 0);
  metrics.RecordRequest("multibeam", grpc::StatusCode::OK, 0.05, 65536);
  metrics.SetQueueDepth(7);

  const std::string response = HttpGet(metrics.port(), "/metrics");
  const size_t body_start = response.find("\r\n\r\n");
  ASSERT_NE(body_start, std::string::npos) << response;
  const std::string head = response.substr(0, body_start);
  EXPECT_THAT(StatusLine(head), ::testing::MatchesRegex("HTTP/1\\.[01] 200 OK"));
  EXPECT_THAT(head, HasSubstr("text/plain"));
  const std::vector<Sample> s = ParseExposition(response.substr(body_start + 4));
  EXPECT_EQ(Find(s, "bathyray_requests_total", {{"sensor", "multibeam"}, {"code", "OK"}}), 1.0);
  EXPECT_EQ(Find(s, "bathyray_rays_total"), 65536.0);
  EXPECT_EQ(Find(s, "bathyray_queue_depth"), 7.0);

  EXPECT_THAT(StatusLine(HttpGet(metrics.port(), "/nothing-here")),
              ::testing::MatchesRegex("HTTP/1\\.[01] 404 Not Found"));
}

TEST(ServerMetricsTest, BadOrBusyAddressesThrowNamingTheAddress) {
  const ServerMetrics first("127.0.0.1:0");
  const std::string busy = "127.0.0.1:" + std::to_string(first.port());
  try {
    const ServerMetrics second(busy);
    ADD_FAILURE() << "second exposer bound " << busy;
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr(busy));
  }
  for (const std::string bad : {"9100x", "localhost", "127.0.0.1:", "127.0.0.1:123456"}) {
    try {
      const ServerMetrics metrics(bad);
      ADD_FAILURE() << "accepted " << bad;
    } catch (const std::invalid_argument& e) {
      EXPECT_THAT(e.what(), HasSubstr("'" + bad + "'"));
    }
  }
}

// --- The endpoint's security (http_endpoint.h): token, loopback default, TLS. ---

constexpr char kToken[] = "metrics-Token_0123456789";

std::string WriteTokenFile(const testing::TestPki& pki, const std::string& token) {
  const std::string path = pki.File("token.txt");
  std::ofstream(path) << token << "\n";
  return path;
}

testing::HttpReply GetMetrics(int port, std::vector<std::string> headers = {},
                              const std::string& path = "/metrics") {
  testing::HttpCall call;
  call.port = port;
  call.path = path;
  call.headers = std::move(headers);
  return testing::Http(call);
}

class MetricsSecurityTest : public ::testing::Test {
 protected:
  HttpEndpointOptions Endpoint() const {
    HttpEndpointOptions endpoint;
    endpoint.address = "127.0.0.1:0";
    endpoint.token = kToken;
    return endpoint;
  }
  HttpEndpointOptions TlsEndpoint() const {
    HttpEndpointOptions endpoint = Endpoint();
    endpoint.tls_cert_file = pki_.File("server.pem");
    endpoint.tls_key_file = pki_.File("server.key");
    return endpoint;
  }
  testing::HttpCall Https(int port, const std::string& ca) const {
    testing::HttpCall call;
    call.port = port;
    call.path = "/metrics";
    call.headers = {std::string("Authorization: Bearer ") + kToken};
    call.tls_ca_file = pki_.File(ca);
    return call;
  }

  testing::TestPki pki_;
};

TEST_F(MetricsSecurityTest, TokenIsRequiredAsBearerAndOnlyTheRightOnePasses) {
  ServerMetrics metrics(Endpoint());
  ASSERT_GT(metrics.port(), 0);
  metrics.RecordRequest("camera", grpc::StatusCode::OK, 0.05, 0);

  const testing::HttpReply none = GetMetrics(metrics.port());
  EXPECT_EQ(none.status(), 401) << none.head << none.error;
  EXPECT_THAT(none.Header("WWW-Authenticate"), ::testing::StartsWith("Bearer"));
  EXPECT_THAT(none.body, ::testing::Not(HasSubstr("bathyray_")));

  const std::string bearer = std::string("Authorization: Bearer ");
  const std::vector<std::string> wrongs = {
      bearer + "wrong", bearer + kToken + "x", bearer + std::string(kToken).substr(1), bearer,
      std::string("Authorization: Basic ") + kToken, std::string("Authorization: ") + kToken};
  for (const std::string& wrong : wrongs) {
    const testing::HttpReply reply = GetMetrics(metrics.port(), {wrong});
    EXPECT_EQ(reply.status(), 401) << wrong;
    EXPECT_THAT(reply.Header("WWW-Authenticate"), HasSubstr("invalid_token")) << wrong;
    EXPECT_THAT(reply.body, ::testing::Not(HasSubstr("bathyray_"))) << wrong;
  }
  // Browsers' ways are the console's, not Prometheus': no token in the query here.
  EXPECT_EQ(GetMetrics(metrics.port(), {}, std::string("/metrics?token=") + kToken).status(), 401);

  for (const std::string scheme : {"Bearer", "bearer", "BEARER"}) {
    const testing::HttpReply ok =
        GetMetrics(metrics.port(), {"Authorization: " + scheme + " " + kToken});
    ASSERT_EQ(ok.status(), 200) << scheme << ": " << ok.head << ok.error;
    EXPECT_THAT(ok.Header("Content-Type"), HasSubstr("text/plain; version=0.0.4"));
    const std::vector<Sample> s = ParseExposition(ok.body);
    EXPECT_EQ(Find(s, "bathyray_requests_total", {{"sensor", "camera"}, {"code", "OK"}}), 1.0);
  }
  // The token is checked before the path: unknown paths are 401 without it, 404 with it.
  EXPECT_EQ(GetMetrics(metrics.port(), {}, "/other").status(), 401);
  EXPECT_EQ(GetMetrics(metrics.port(), {std::string("Authorization: Bearer ") + kToken}, "/other")
                .status(),
            404);
}

TEST_F(MetricsSecurityTest, PortAloneBindsLoopbackOnly) {
  EXPECT_EQ(HttpListenAddress("9100", "--metrics-port"), "127.0.0.1:9100");
  EXPECT_EQ(HttpListenAddress("0.0.0.0:9100", "--metrics-listen"), "0.0.0.0:9100");
  const ServerMetrics loopback("0");
  ASSERT_GT(loopback.port(), 0);
  EXPECT_EQ(loopback.url(), "http://127.0.0.1:" + std::to_string(loopback.port()) + "/metrics");
  EXPECT_TRUE(testing::CanConnect("127.0.0.1", loopback.port()));
  // 127.0.0.2 is this machine too (all of 127/8 is loopback), but not the bound address.
  EXPECT_FALSE(testing::CanConnect("127.0.0.2", loopback.port()));
  // The probe tells the two apart: an endpoint on all addresses answers there.
  const ServerMetrics everywhere("0.0.0.0:0");
  EXPECT_TRUE(testing::CanConnect("127.0.0.2", everywhere.port()));
}

TEST_F(MetricsSecurityTest, RenderServerGuardsMetricsWithItsTokenFileOnLoopback) {
  RenderServerOptions options;
  options.metrics_address = "0";
  options.security.token_file = WriteTokenFile(pki_, kToken);
  RenderServer server(options);
  ASSERT_GT(server.metrics_port(), 0);
  EXPECT_EQ(server.metrics_url(),
            "http://127.0.0.1:" + std::to_string(server.metrics_port()) + "/metrics");
  EXPECT_FALSE(testing::CanConnect("127.0.0.2", server.metrics_port()));
  EXPECT_EQ(GetMetrics(server.metrics_port()).status(), 401);
  EXPECT_EQ(GetMetrics(server.metrics_port(), {"Authorization: Bearer nope"}).status(), 401);
  const testing::HttpReply ok =
      GetMetrics(server.metrics_port(), {std::string("Authorization: Bearer ") + kToken});
  EXPECT_EQ(ok.status(), 200) << ok.head << ok.error;
  EXPECT_EQ(Find(ParseExposition(ok.body), "bathyray_serving"), 1.0);
  server.Shutdown();
}

TEST_F(MetricsSecurityTest, TlsFilesAreCheckedAndNamedByFlag) {
  HttpEndpointOptions no_key = Endpoint();
  no_key.tls_cert_file = pki_.File("server.pem");
  testing::ExpectRuntimeError([&] { ServerMetrics metrics(no_key); },
                              {"--tls-cert", pki_.File("server.pem"), "--tls-key"});
  HttpEndpointOptions ca_only = Endpoint();
  ca_only.tls_client_ca_file = pki_.File("ca.pem");
  testing::ExpectRuntimeError([&] { ServerMetrics metrics(ca_only); },
                              {"--tls-client-ca", pki_.File("ca.pem"), "needs TLS"});
  HttpEndpointOptions expired = TlsEndpoint();
  expired.tls_cert_file = pki_.File("expired.pem");
  expired.tls_key_file = pki_.File("expired.key");
  testing::ExpectRuntimeError([&] { ServerMetrics metrics(expired); },
                              {"--tls-cert", pki_.File("expired.pem"), "expired"});
}

// Without bathyray's compat shim (render_server/service/civetweb_tls_shim.c), Debian
// 12's civetweb 1.15 cannot load OpenSSL 3 (http_endpoint.h): TLS asked for /metrics
// must then stop the server with an error naming the flag and the shim file it looked
// for, not serve plain HTTP. civetweb initialises once per process, so this runs in a
// fresh one (a "threadsafe" death test re-executes this test binary for the statement)
// with BATHYRAY_CIVETWEB_TLS_SHIM naming a file that does not exist.
TEST_F(MetricsSecurityTest, TlsRefusedWithAClearErrorWithoutTheShim) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  const std::string missing = pki_.File("no_such_dir/libssl.so");
  EXPECT_EXIT(
      {
        setenv("BATHYRAY_CIVETWEB_TLS_SHIM", missing.c_str(), 1);
        const auto error_of = [](const std::function<void()>& body) -> std::string {
          try {
            body();
          } catch (const std::runtime_error& e) {
            return e.what();
          }
          return "(no error)";
        };
        const std::string metrics_error = error_of([&] { ServerMetrics metrics(TlsEndpoint()); });
        RenderServerOptions options;
        options.metrics_address = "0";
        options.security.tls_cert_file = pki_.File("server.pem");
        options.security.tls_key_file = pki_.File("server.key");
        const std::string server_error = error_of([&] { RenderServer server(options); });
        std::string missing_parts;
        for (const std::string& part :
             {std::string("--tls-cert '") + pki_.File("server.pem") + "'", std::string("/metrics"),
              std::string("cannot do TLS"), "'" + missing + "'",
              std::string("BATHYRAY_CIVETWEB_TLS_SHIM"), std::string("not served over plain HTTP")}) {
          if (metrics_error.find(part) == std::string::npos) missing_parts += " [" + part + "]";
          if (server_error.find(part) == std::string::npos) missing_parts += " [server: " + part + "]";
        }
        if (CivetwebCanServeTls()) missing_parts += " [CivetwebCanServeTls() is true]";
        std::fprintf(stderr, "%s%s\nServerMetrics: %s\nRenderServer: %s\n",
                     missing_parts.empty() ? "refused as expected" : "wrong refusal, lacks:",
                     missing_parts.c_str(), metrics_error.c_str(), server_error.c_str());
        // _Exit skips destructors: the child's own certificates go here.
        std::filesystem::remove_all(pki_.dir());
        std::_Exit(missing_parts.empty() ? 0 : 1);
      },
      ::testing::ExitedWithCode(0), "refused as expected");
}

// With the shim (the build tree's), TLS works: a failure here says why it does not.
TEST_F(MetricsSecurityTest, TlsServesHttpsOnly) {
  ASSERT_TRUE(CivetwebCanServeTls()) << CivetwebTlsProblem();
  ServerMetrics metrics(TlsEndpoint());
  ASSERT_GT(metrics.port(), 0);
  EXPECT_EQ(metrics.url(), "https://127.0.0.1:" + std::to_string(metrics.port()) + "/metrics");
  const testing::HttpReply plain =
      GetMetrics(metrics.port(), {std::string("Authorization: Bearer ") + kToken});
  EXPECT_EQ(plain.status(), 0) << plain.head;
  EXPECT_THAT(plain.body, ::testing::Not(HasSubstr("bathyray_")));

  const testing::HttpReply ok = testing::Http(Https(metrics.port(), "ca.pem"));
  ASSERT_EQ(ok.status(), 200) << ok.head << ok.error;
  EXPECT_EQ(Find(ParseExposition(ok.body), "bathyray_serving"), 1.0);
  testing::HttpCall no_token = Https(metrics.port(), "ca.pem");
  no_token.headers.clear();
  EXPECT_EQ(testing::Http(no_token).status(), 401);
  const testing::HttpReply untrusted = testing::Http(Https(metrics.port(), "other_ca.pem"));
  EXPECT_EQ(untrusted.status(), 0);
  EXPECT_THAT(untrusted.error, HasSubstr("TLS handshake failed"));
}

TEST_F(MetricsSecurityTest, TlsClientCaRequiresClientCertificatesSignedByIt) {
  ASSERT_TRUE(CivetwebCanServeTls()) << CivetwebTlsProblem();
  HttpEndpointOptions endpoint = TlsEndpoint();
  endpoint.tls_client_ca_file = pki_.File("ca.pem");
  ServerMetrics metrics(endpoint);
  EXPECT_EQ(testing::Http(Https(metrics.port(), "ca.pem")).status(), 0);
  testing::HttpCall stranger = Https(metrics.port(), "ca.pem");
  stranger.tls_cert_file = pki_.File("other_client.pem");
  stranger.tls_key_file = pki_.File("other_client.key");
  EXPECT_EQ(testing::Http(stranger).status(), 0);
  testing::HttpCall client = Https(metrics.port(), "ca.pem");
  client.tls_cert_file = pki_.File("client.pem");
  client.tls_key_file = pki_.File("client.key");
  const testing::HttpReply ok = testing::Http(client);
  EXPECT_EQ(ok.status(), 200) << ok.head << ok.error;
}

}  // namespace
}  // namespace bathyray
