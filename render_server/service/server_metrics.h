// Prometheus metrics of one render_server: requests by sensor and final status, their
// wall latency (receipt to reply, queueing included), rays traced, queue and in-flight
// depth, the scene cache, and whether the server is serving or draining. Exposed as the
// Prometheus text format (version 0.0.4) by an HTTP endpoint GET /metrics (civetweb with
// the gRPC service's token and TLS, http_endpoint.h; prometheus-cpp's own exposer only
// knows Basic auth), so a farm of servers is scraped by one Prometheus and rays/s per
// node is rate(bathyray_rays_total[1m]).
//
// Metric names (all prefixed bathyray_):
//   requests_total{sensor,code}          counter; code is the gRPC status name ("OK")
//   request_latency_seconds{sensor}      histogram, buckets kLatencyBucketsS (0.5 ms..10 s)
//   rays_total                           counter, rays traced (camera frames add 0)
//   queue_depth, requests_in_flight      gauges: waiting for a worker / on a worker
//   scenes_cached, scene_cache_bytes     gauges
//   scene_evictions_total                counter
//   serving                              gauge, 1 serving, 0 draining
//   worker_busy_seconds, workers         gauges: wall seconds the render workers spent
//                                        rendering, summed over workers (monotone;
//                                        updated as requests come and go), and their
//                                        number: busy fraction = rate(busy) / workers
//
// Thread safety: every member function may be called concurrently from any thread.
// RecordRequest is on every request's path: it does not allocate (the series of each
// (sensor, code) pair is created once, then found in a fixed array) and costs a few
// atomic adds plus the histogram's own short lock.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

#include <grpcpp/support/status.h>

#include "proto/http/http_endpoint.h"

namespace bathyray {

class ServerMetrics {
 public:
  // The sensor label values RecordRequest knows; any other name is counted as "other".
  static constexpr std::array<std::string_view, 10> kSensors = {
      "echo_sounder", "side_scan",    "multibeam",      "camera",      "fls",
      "scanning_sonar", "load_scene", "upload_scene", "describe_scene", "list_scenes"};
  // Upper bounds of the latency histogram buckets, seconds (1-2-5 steps; +Inf implied).
  static constexpr std::array<double, 14> kLatencyBucketsS = {
      0.0005, 0.001, 0.002, 0.005, 0.01, 0.02, 0.05, 0.1, 0.2, 0.5, 1.0, 2.0, 5.0, 10.0};

  // listen_address "host:port" (host an IP literal) or "port" (127.0.0.1) starts an
  // HTTP endpoint serving GET /metrics to anyone who reaches it; "" starts none (the
  // metrics still count and TextExposition() returns them). Port 0 picks a free port
  // (see port()). Throws std::invalid_argument for an address without a numeric port,
  // std::runtime_error naming the address when it cannot be bound.
  explicit ServerMetrics(const std::string& listen_address);
  // The same with the endpoint's token and TLS (http_endpoint.h); endpoint.address ""
  // starts none. Throws what HttpEndpoint throws.
  explicit ServerMetrics(const HttpEndpointOptions& endpoint);
  ~ServerMetrics();
  ServerMetrics(const ServerMetrics&) = delete;
  ServerMetrics& operator=(const ServerMetrics&) = delete;

  // One finished request: sensor one of kSensors, its final status code, the wall
  // latency from receipt to reply in seconds (negative or NaN counts as 0) and the rays
  // traced. A code outside gRPC's 0..16 is counted as "UNKNOWN".
  void RecordRequest(std::string_view sensor, grpc::StatusCode code, double latency_s,
                     uint64_t rays);
  void SetQueueDepth(size_t queued);
  void SetInFlight(size_t running);
  void SetScenesCached(size_t scenes, uint64_t bytes);
  void RecordSceneEviction();
  void SetServing(bool serving);
  void SetWorkerBusy(double busy_seconds, int workers);

  // The bound HTTP port, 0 when no endpoint runs.
  int port() const;
  // The endpoint's URL of GET /metrics ("http://127.0.0.1:9100/metrics", https with
  // TLS); "" when no endpoint runs.
  std::string url() const;
  // The Prometheus text exposition, exactly what GET /metrics returns.
  std::string TextExposition() const;

  // "OK", "INVALID_ARGUMENT", ...: the label value of a gRPC status code.
  static std::string_view StatusCodeName(grpc::StatusCode code);
  static bool IsKnownSensor(std::string_view sensor);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace bathyray
