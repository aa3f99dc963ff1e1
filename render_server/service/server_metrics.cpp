#include "render_server/service/server_metrics.h"

#include <civetweb.h>

#include <atomic>
#include <cstring>
#include <mutex>
#include <stdexcept>

#include <prometheus/counter.h>
#include <prometheus/gauge.h>
#include <prometheus/histogram.h>
#include <prometheus/registry.h>
#include <prometheus/text_serializer.h>

namespace bathyray {
namespace {

constexpr size_t kSensorSlots = ServerMetrics::kSensors.size() + 1;  // + "other"
constexpr size_t kOtherSensor = ServerMetrics::kSensors.size();
constexpr size_t kCodeSlots = 17;  // grpc::StatusCode 0 (OK) .. 16 (UNAUTHENTICATED)

// Indexed by the grpc::StatusCode value.
constexpr std::array<std::string_view, kCodeSlots> kCodeNames = {
    "OK",                 "CANCELLED",           "UNKNOWN",           "INVALID_ARGUMENT",
    "DEADLINE_EXCEEDED",  "NOT_FOUND",           "ALREADY_EXISTS",    "PERMISSION_DENIED",
    "RESOURCE_EXHAUSTED", "FAILED_PRECONDITION", "ABORTED",           "OUT_OF_RANGE",
    "UNIMPLEMENTED",      "INTERNAL",            "UNAVAILABLE",       "DATA_LOSS",
    "UNAUTHENTICATED"};

size_t SensorSlot(std::string_view sensor) {
  for (size_t i = 0; i < ServerMetrics::kSensors.size(); ++i) {
    if (ServerMetrics::kSensors[i] == sensor) return i;
  }
  return kOtherSensor;
}

std::string_view SensorLabel(size_t slot) {
  return slot == kOtherSensor ? std::string_view("other") : ServerMetrics::kSensors[slot];
}

size_t CodeSlot(grpc::StatusCode code) {
  const int value = static_cast<int>(code);
  return value >= 0 && value < static_cast<int>(kCodeSlots) ? static_cast<size_t>(value)
                                                             : size_t{2};  // UNKNOWN
}

HttpEndpointOptions PlainEndpoint(const std::string& listen_address) {
  HttpEndpointOptions endpoint;
  endpoint.address = listen_address;
  return endpoint;
}

}  // namespace

struct ServerMetrics::Impl {
  std::shared_ptr<prometheus::Registry> registry = std::make_shared<prometheus::Registry>();
  prometheus::Family<prometheus::Counter>* requests = nullptr;
  prometheus::Family<prometheus::Histogram>* latency = nullptr;
  prometheus::Counter* rays = nullptr;
  prometheus::Gauge* queue_depth = nullptr;
  prometheus::Gauge* in_flight = nullptr;
  prometheus::Gauge* worker_busy = nullptr;
  prometheus::Gauge* workers = nullptr;
  prometheus::Gauge* scenes_cached = nullptr;
  prometheus::Gauge* scene_cache_bytes = nullptr;
  prometheus::Counter* evictions = nullptr;
  prometheus::Gauge* serving = nullptr;

  // Series created on first use; a null slot is filled once under create_mutex.
  std::array<std::array<std::atomic<prometheus::Counter*>, kCodeSlots>, kSensorSlots>
      request_counters{};
  std::array<std::atomic<prometheus::Histogram*>, kSensorSlots> latency_histograms{};
  std::mutex create_mutex;

  std::unique_ptr<HttpEndpoint> http;

  // GET /metrics (HEAD too); the token was checked before (HttpEndpoint).
  static int ServeMetrics(mg_connection* conn, void* cbdata) {
    const Impl* self = static_cast<const Impl*>(cbdata);
    const char* method = mg_get_request_info(conn)->request_method;
    const bool head = std::strcmp(method, "HEAD") == 0;
    if (!head && std::strcmp(method, "GET") != 0) {
      mg_printf(conn,
                "HTTP/1.1 405 Method Not Allowed\r\nAllow: GET, HEAD\r\nContent-Length: 0\r\n"
                "Connection: close\r\n\r\n");
      return 405;
    }
    const std::string body = prometheus::TextSerializer().Serialize(self->registry->Collect());
    mg_printf(conn,
              "HTTP/1.1 200 OK\r\nContent-Type: text/plain; version=0.0.4; charset=utf-8\r\n"
              "Content-Length: %zu\r\nCache-Control: no-store\r\nConnection: close\r\n\r\n",
              body.size());
    if (!head) mg_write(conn, body.data(), body.size());
    return 200;
  }

  prometheus::Counter& RequestCounter(size_t sensor, size_t code) {
    std::atomic<prometheus::Counter*>& slot = request_counters[sensor][code];
    prometheus::Counter* counter = slot.load(std::memory_order_acquire);
    if (counter != nullptr) return *counter;
    std::lock_guard lock(create_mutex);
    counter = slot.load(std::memory_order_relaxed);
    if (counter == nullptr) {
      counter = &requests->Add({{"sensor", std::string(SensorLabel(sensor))},
                                {"code", std::string(kCodeNames[code])}});
      slot.store(counter, std::memory_order_release);
    }
    return *counter;
  }

  prometheus::Histogram& LatencyHistogram(size_t sensor) {
    std::atomic<prometheus::Histogram*>& slot = latency_histograms[sensor];
    prometheus::Histogram* histogram = slot.load(std::memory_order_acquire);
    if (histogram != nullptr) return *histogram;
    std::lock_guard lock(create_mutex);
    histogram = slot.load(std::memory_order_relaxed);
    if (histogram == nullptr) {
      const prometheus::Histogram::BucketBoundaries buckets(kLatencyBucketsS.begin(),
                                                            kLatencyBucketsS.end());
      histogram = &latency->Add({{"sensor", std::string(SensorLabel(sensor))}}, buckets);
      slot.store(histogram, std::memory_order_release);
    }
    return *histogram;
  }
};

ServerMetrics::ServerMetrics(const std::string& listen_address)
    : ServerMetrics(PlainEndpoint(listen_address)) {}

ServerMetrics::ServerMetrics(const HttpEndpointOptions& endpoint) : impl_(std::make_unique<Impl>()) {
  prometheus::Registry& registry = *impl_->registry;
  impl_->requests = &prometheus::BuildCounter()
                         .Name("bathyray_requests_total")
                         .Help("Finished requests by sensor (or scene rpc) and final gRPC status")
                         .Register(registry);
  impl_->latency = &prometheus::BuildHistogram()
                        .Name("bathyray_request_latency_seconds")
                        .Help("Wall time from receipt to reply, queueing included, seconds")
                        .Register(registry);
  const auto counter = [&registry](const char* name, const char* help) {
    return &prometheus::BuildCounter().Name(name).Help(help).Register(registry).Add({});
  };
  const auto gauge = [&registry](const char* name, const char* help) {
    return &prometheus::BuildGauge().Name(name).Help(help).Register(registry).Add({});
  };
  impl_->rays = counter("bathyray_rays_total", "Acoustic rays traced; rate() is rays per second");
  impl_->queue_depth = gauge("bathyray_queue_depth", "Requests waiting for a render worker");
  impl_->in_flight = gauge("bathyray_requests_in_flight", "Requests running on render workers");
  impl_->worker_busy = gauge("bathyray_worker_busy_seconds",
                             "Wall seconds render workers spent rendering, summed over workers");
  impl_->workers = gauge("bathyray_workers", "Render worker threads");
  impl_->scenes_cached = gauge("bathyray_scenes_cached", "Scenes held in the scene cache");
  impl_->scene_cache_bytes =
      gauge("bathyray_scene_cache_bytes", "Estimated memory of the cached scenes, bytes");
  impl_->evictions = counter("bathyray_scene_evictions_total",
                             "Scenes evicted from the cache to respect its memory bound");
  impl_->serving = gauge("bathyray_serving", "1 while serving, 0 while draining");
  impl_->serving->Set(1.0);
  // The known sensors' OK series and latency histograms exist from the start, so
  // rate() and histogram_quantile() see a zero before the first request.
  for (size_t sensor = 0; sensor < kSensors.size(); ++sensor) {
    impl_->RequestCounter(sensor, 0);
    impl_->LatencyHistogram(sensor);
  }

  if (!endpoint.address.empty()) {
    HttpEndpointOptions options = endpoint;
    // Two threads, as prometheus-cpp's exposer had: scrapes are rare and short.
    options.civetweb_options.emplace_back("num_threads", "2");
    impl_->http = std::make_unique<HttpEndpoint>(options);
    // "$": exactly /metrics; anything else is civetweb's 404 (after the token check).
    mg_set_request_handler(impl_->http->context(), "/metrics$", &Impl::ServeMetrics, impl_.get());
  }
}

ServerMetrics::~ServerMetrics() = default;

void ServerMetrics::RecordRequest(std::string_view sensor, grpc::StatusCode code, double latency_s,
                                  uint64_t rays) {
  const size_t sensor_slot = SensorSlot(sensor);
  impl_->RequestCounter(sensor_slot, CodeSlot(code)).Increment();
  impl_->LatencyHistogram(sensor_slot).Observe(latency_s > 0.0 ? latency_s : 0.0);
  if (rays > 0) impl_->rays->Increment(static_cast<double>(rays));
}

void ServerMetrics::SetQueueDepth(size_t queued) {
  impl_->queue_depth->Set(static_cast<double>(queued));
}

void ServerMetrics::SetWorkerBusy(double busy_seconds, int workers) {
  impl_->worker_busy->Set(busy_seconds);
  impl_->workers->Set(static_cast<double>(workers));
}

void ServerMetrics::SetInFlight(size_t running) {
  impl_->in_flight->Set(static_cast<double>(running));
}

void ServerMetrics::SetScenesCached(size_t scenes, uint64_t bytes) {
  impl_->scenes_cached->Set(static_cast<double>(scenes));
  impl_->scene_cache_bytes->Set(static_cast<double>(bytes));
}

void ServerMetrics::RecordSceneEviction() { impl_->evictions->Increment(); }

void ServerMetrics::SetServing(bool serving) { impl_->serving->Set(serving ? 1.0 : 0.0); }

int ServerMetrics::port() const { return impl_->http ? impl_->http->port() : 0; }

std::string ServerMetrics::url() const { return impl_->http ? impl_->http->Url("/metrics") : ""; }

std::string ServerMetrics::TextExposition() const {
  return prometheus::TextSerializer().Serialize(impl_->registry->Collect());
}

std::string_view ServerMetrics::StatusCodeName(grpc::StatusCode code) {
  return kCodeNames[CodeSlot(code)];
}

bool ServerMetrics::IsKnownSensor(std::string_view sensor) {
  return SensorSlot(sensor) != kOtherSensor;
}

}  // namespace bathyray
