#include "render_server/service/server_metrics.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cmath>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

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
        metrics.RecordRequest(ServerMetrics::kSensors[static_cast<size_t>(i) % 8],
                              grpc::StatusCode::INTERNAL, 0.0, 0);
      }
    });
  }
  for (std::thread& thread : threads) thread.join();

  const std::vector<Sample> s = ParseExposition(metrics.TextExposition());
  constexpr double kHalf = kThreads / 2 * kPerThread;
  EXPECT_EQ(Find(s, "bathyray_requests_total", {{"sensor", "echo_sounder"}, {"code", "OK"}}), kHalf);
  EXPECT_EQ(Find(s, "bathyray_requests_total",
                 {{"sensor", "echo_sounder"}, {"code", "DEADLINE_EXCEEDED"}}),
            kHalf);
  for (std::string_view sensor : ServerMetrics::kSensors) {
    EXPECT_EQ(Find(s, "bathyray_requests_total",
                   {{"sensor", std::string(sensor)}, {"code", "INTERNAL"}}),
              kThreads * kPerThread / 8.0)
        << sensor;
  }
  EXPECT_EQ(Find(s, "bathyray_rays_total"), double{kPerThread} * (1000 + 1001 + 1002 + 1003));
  EXPECT_EQ(Find(s, "bathyray_request_latency_seconds_count", {{"sensor", "echo_sounder"}}),
            kThreads * kPerThread + kThreads * kPerThread / 8.0);
  EXPECT_EQ(Bucket(s, "echo_sounder", 0.002), kThreads * kPerThread / 8.0);
  EXPECT_EQ(Bucket(s, "echo_sounder", 0.005), kThreads * kPerThread * 9 / 8.0);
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

}  // namespace
}  // namespace bathyray
