#include "render_server/service/render_service.h"

#include <condition_variable>
#include <cstdio>
#include <deque>
#include <mutex>
#include <string>
#include <thread>

#include "proto/proto_conversions.h"
#include "render_server/acoustic/render_stop.h"
#include "render_server/scene/scene_builder.h"
#include "render_server/scene/scene_bundle.h"
#include "render_server/scene/scene_error.h"
#include "render_server/scene/seabed_map.h"
#include "render_server/service/sensor_traits.h"
#include "render_server/service/server_metrics.h"
#include "render_server/service/server_security.h"

namespace bathyray {
namespace {

constexpr auto kPollInterval = std::chrono::milliseconds(50);

// The call's deadline on the steady clock (max when it has none).
RenderStopCondition::Clock::time_point SteadyDeadline(const grpc::ServerContext& context) {
  const auto deadline = context.deadline();
  const auto now = std::chrono::system_clock::now();
  if (deadline - now > std::chrono::hours(24 * 365)) {
    return RenderStopCondition::Clock::time_point::max();
  }
  return RenderStopCondition::Clock::now() +
         std::chrono::duration_cast<RenderStopCondition::Clock::duration>(deadline - now);
}

grpc::Status StoppedStatus(const RenderStopped& stopped) {
  return grpc::Status(stopped.deadline_exceeded() ? grpc::StatusCode::DEADLINE_EXCEEDED
                                                  : grpc::StatusCode::CANCELLED,
                      std::string("render stopped between ray batches: ") + stopped.what());
}

// A stream frame's metrics label ("none" when it names no sensor) and the rays it traced
// (0 unless it was rendered).
struct FrameMetrics {
  std::string_view sensor = "none";
  uint64_t rays = 0;
};

FrameMetrics MetricsOf(const v1::RenderRequest& request, const v1::RenderResult& result,
                       const grpc::Status& status) {
  FrameMetrics metrics;
  VisitSensor(request.sensor_case(), [&](auto kind) {
    using Sensor = decltype(kind);
    metrics.sensor = Sensor::kName;
    if (status.ok()) metrics.rays = Sensor::RaysTraced(Sensor::Of(result));
  });
  return metrics;
}

// Maps the scene store's and the bundle assembler's errors to statuses.
template <typename Body>
grpc::Status SceneStatus(Body&& body) {
  try {
    return body();
  } catch (const SceneFileMissing& e) {
    return grpc::Status(grpc::StatusCode::NOT_FOUND, e.what());
  } catch (const SceneStoreFull& e) {
    return grpc::Status(grpc::StatusCode::RESOURCE_EXHAUSTED, e.what());
  } catch (const SceneBundleTooLarge& e) {
    return grpc::Status(grpc::StatusCode::RESOURCE_EXHAUSTED, e.what());
  } catch (const SceneInputError& e) {
    return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, e.what());
  } catch (const SceneError& e) {
    return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, e.what());
  }
}

// Waits for a task handed to the pool (on the waiting thread's stack).
struct Completion {
  std::mutex mutex;
  std::condition_variable done_cv;
  bool done = false;
  grpc::Status status;

  void Finish(grpc::Status s) {
    std::lock_guard lock(mutex);
    status = std::move(s);
    done = true;
    done_cv.notify_all();
  }
};

}  // namespace

// One RenderStream call. The gRPC thread reads and hands frames to the pool; workers
// file results in the outbox; a writer thread writes them in the order they finish,
// so no worker ever waits on the network.
struct RenderServiceImpl::StreamSession {
  grpc::ServerContext* context = nullptr;
  grpc::ServerReaderWriter<v1::RenderResult, v1::RenderRequest>* stream = nullptr;
  std::mutex mutex;
  std::condition_variable changed;
  // Read and not yet written (queued, rendering or in the outbox).
  size_t unanswered = 0;
  // A result waiting to be written keeps its memory reserved until it is.
  struct Pending {
    v1::RenderResult result;
    std::shared_ptr<RequestMemoryBudget::Reservation> memory;
  };
  std::deque<Pending> outbox;
  bool reading_done = false;
  bool write_failed = false;
  std::atomic<bool> cancelled{false};
  const std::atomic<bool>* draining = nullptr;
  std::unique_ptr<SceneBundleAssembler> bundle;
  SceneStore::Reservation upload_memory;  // the bundle's, while it is assembled and built

  // While draining, a stream with nothing unanswered is ended at once: its gRPC thread
  // may be blocked reading a client that sends nothing more. Called under mutex.
  void EndIfDrainedLocked() {
    if (draining->load() && unanswered == 0 && !reading_done) context->TryCancel();
  }

  void Answer(v1::RenderResult result,
              std::shared_ptr<RequestMemoryBudget::Reservation> memory = nullptr) {
    {
      std::lock_guard lock(mutex);
      outbox.push_back({std::move(result), std::move(memory)});
    }
    changed.notify_all();
  }

  void WriterLoop() {
    std::unique_lock lock(mutex);
    for (;;) {
      changed.wait(lock, [this] { return !outbox.empty() || (reading_done && unanswered == 0); });
      if (outbox.empty()) return;
      Pending pending = std::move(outbox.front());
      outbox.pop_front();
      const bool failed = write_failed;
      lock.unlock();
      // After a failed write the results are dropped: the client is gone.
      const bool ok = !failed && stream->Write(pending.result);
      pending = Pending();  // the result's memory goes back to the budget
      lock.lock();
      if (!ok) {
        write_failed = true;
        cancelled.store(true);
      }
      --unanswered;
      EndIfDrainedLocked();
      changed.notify_all();
    }
  }
};

void RenderServiceImpl::StartDraining() {
  draining_.store(true);
  std::lock_guard lock(sessions_mutex_);
  for (StreamSession* session : sessions_) {
    std::lock_guard session_lock(session->mutex);
    session->EndIfDrainedLocked();
  }
}

namespace {

uint64_t MemoryLimitBytes(const RenderServiceOptions& options) {
  return options.memory_limit_bytes > 0 ? options.memory_limit_bytes : DefaultMemoryLimitBytes();
}

uint64_t SceneBudgetBytes(const RenderServiceOptions& options) {
  if (options.scene_cache_bytes > 0) return options.scene_cache_bytes;
  return std::min<uint64_t>(4ull << 30, MemoryLimitBytes(options) / 2);
}

SceneStoreOptions StoreOptions(const RenderServiceOptions& options, const MemoryCeiling* ceiling) {
  SceneStoreOptions store;
  store.camera_contexts = options.camera.gl_contexts > 0 ? options.camera.gl_contexts : 2;
  store.ceiling = ceiling;
  store.budget_name = options.scene_budget_name;
  return store;
}

// The least request memory a server starts with: one large frame.
constexpr uint64_t kMinRequestMemoryBytes = 64ull << 20;

}  // namespace

RenderServiceImpl::RenderServiceImpl(const RenderServiceOptions& options)
    : limits_(options.limits),
      token_(options.token),
      stream_window_(std::max<size_t>(1, options.stream_window)),
      metrics_(options.metrics),
      ceiling_(std::make_unique<MemoryCeiling>(MemoryLimitBytes(options))),
      scenes_(options.terrains_dir, options.limits.max_scenes, SceneBudgetBytes(options),
              StoreOptions(options, ceiling_.get())),
      cameras_(std::make_unique<CameraContextPool>(LoadShaderSources(options.camera.shaders_dir),
                                                   options.camera.gl_contexts)),
      pool_(std::make_unique<RenderWorkerPool>(options.worker_threads, options.max_queued)) {
  // What the process holds now (libraries, GL contexts, workers) is not for requests.
  const uint64_t limit = ceiling_->limit_bytes();
  const uint64_t own = ReadProcessMemory().resident_bytes;
  const uint64_t scene_budget = scenes_.max_bytes();
  if (limit < scene_budget + own + kMinRequestMemoryBytes) {
    throw std::invalid_argument(
        "--memory-limit-mb " + std::to_string(limit >> 20) + " leaves less than " +
        FormatBytes(kMinRequestMemoryBytes) + " for requests after --scene-cache-mb " +
        std::to_string(scene_budget >> 20) + " and the " + FormatBytes(own) +
        " the server holds at start; raise --memory-limit-mb or lower --scene-cache-mb");
  }
  request_memory_ = std::make_unique<RequestMemoryBudget>(limit - scene_budget - own, ceiling_.get());
  // An evicted scene's camera geometry goes with it: the store counted it in the scene.
  scenes_.SetEvictionListener([this](const std::string& scene_id) {
    cameras_->Forget(scene_id);
    if (metrics_ != nullptr) metrics_->RecordSceneEviction();
  });
}

namespace {
RenderServiceOptions MakeOptions(std::filesystem::path terrains_dir, ServiceLimits limits,
                                 const CameraServiceOptions& camera) {
  RenderServiceOptions options;
  options.terrains_dir = std::move(terrains_dir);
  options.limits = limits;
  options.camera = camera;
  return options;
}
}  // namespace

RenderServiceImpl::RenderServiceImpl(std::filesystem::path terrains_dir, ServiceLimits limits,
                                     const CameraServiceOptions& camera)
    : RenderServiceImpl(MakeOptions(std::move(terrains_dir), limits, camera)) {}

// The pool goes first: its workers may still hold scenes and GL contexts.
RenderServiceImpl::~RenderServiceImpl() { pool_.reset(); }

template <typename Body>
grpc::Status RenderServiceImpl::Guard(const char* rpc, Body&& body) {
  const uint64_t request_id = next_request_id_.fetch_add(1);
  try {
    return body();
  } catch (const RenderStopped& stopped) {
    return StoppedStatus(stopped);
  } catch (const std::bad_alloc&) {
    // Admission should have refused it; the request fails, the server goes on.
    std::fprintf(stderr, "render_server: %s request %llu ran out of memory\n", rpc,
                 static_cast<unsigned long long>(request_id));
    return grpc::Status(grpc::StatusCode::RESOURCE_EXHAUSTED,
                        std::string(rpc) + ": out of memory (request " + std::to_string(request_id) +
                            "); the server is near its memory limit (--memory-limit-mb)");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "render_server: %s request %llu failed: %s\n", rpc,
                 static_cast<unsigned long long>(request_id), e.what());
    return grpc::Status(grpc::StatusCode::INTERNAL,
                        std::string(rpc) + ": internal error (request " +
                            std::to_string(request_id) + "): " + e.what());
  } catch (...) {
    std::fprintf(stderr, "render_server: %s request %llu failed: unknown exception\n", rpc,
                 static_cast<unsigned long long>(request_id));
    return grpc::Status(grpc::StatusCode::INTERNAL,
                        std::string(rpc) + ": internal error (request " +
                            std::to_string(request_id) + ")");
  }
}

grpc::Status RenderServiceImpl::Authorize(const grpc::ServerContext& context) const {
  if (token_.empty()) return grpc::Status::OK;
  return CheckToken(context, token_);
}

void RenderServiceImpl::UpdateGauges() const {
  if (metrics_ == nullptr) return;
  metrics_->SetQueueDepth(pool_->queued());
  metrics_->SetInFlight(pool_->running());
  metrics_->SetWorkerBusy(pool_->busy_seconds(), pool_->threads());
  metrics_->SetScenesCached(scenes_.size(), scenes_.bytes_held());
}

void RenderServiceImpl::Record(std::string_view sensor, const grpc::Status& status,
                               Clock::time_point start, uint64_t rays) const {
  if (metrics_ == nullptr) return;
  const double latency_s = std::chrono::duration<double>(Clock::now() - start).count();
  metrics_->RecordRequest(sensor, status.error_code(), latency_s, rays);
  UpdateGauges();
}

template <typename Body>
grpc::Status RenderServiceImpl::RunOnWorker(grpc::ServerContext* context, const char* rpc,
                                            Body&& body) {
  std::atomic<bool> cancelled{false};
  RenderStopCondition stop;
  stop.deadline = SteadyDeadline(*context);
  stop.cancelled = &cancelled;
  Completion completion;
  const bool queued = pool_->TrySubmit([&] {
    grpc::Status status = Guard(rpc, [&] {
      ScopedRenderStop scoped(stop);
      CheckRenderStop();  // it may have waited in the queue past its deadline
      return body();
    });
    completion.Finish(std::move(status));
  });
  if (!queued) {
    return grpc::Status(grpc::StatusCode::RESOURCE_EXHAUSTED,
                        std::string(rpc) + ": server busy: " +
                            std::to_string(pool_->max_queued()) +
                            " requests already wait for a render worker");
  }
  UpdateGauges();
  std::unique_lock lock(completion.mutex);
  while (!completion.done) {
    if (completion.done_cv.wait_for(lock, kPollInterval) == std::cv_status::timeout &&
        context->IsCancelled()) {
      cancelled.store(true);
    }
  }
  return completion.status;
}

grpc::Status RenderServiceImpl::DoLoadScene(v1::SceneDescription scene,
                                            const std::string& expected_id,
                                            v1::SceneInfo* response) {
  return SceneStatus([&] {
    *response = scenes_.Load(std::move(scene), expected_id)->info();
    UpdateGauges();
    return grpc::Status::OK;
  });
}

grpc::Status RenderServiceImpl::LoadScene(grpc::ServerContext* context,
                                          const v1::LoadSceneRequest* request,
                                          v1::SceneInfo* response) {
  const Clock::time_point start = Clock::now();
  grpc::Status status = Authorize(*context);
  if (status.ok() && !request->has_scene()) {
    status = grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, "scene must be set");
  }
  if (status.ok()) {
    status = RunOnWorker(context, "LoadScene", [&] {
      return SceneStatus([&] {
        // gRPC holds the request already: it counts until the scene is built.
        const uint64_t bytes = request->ByteSizeLong();
        SceneStore::Reservation held = scenes_.Reserve(
            bytes, "LoadScene of " + FormatBytes(bytes) + " needs about " + FormatBytes(bytes) + " to hold");
        return DoLoadScene(request->scene(), "", response);
      });
    });
  }
  Record("load_scene", status, start, 0);
  return status;
}

grpc::Status RenderServiceImpl::UploadScene(grpc::ServerContext* context,
                                            grpc::ServerReader<v1::SceneUploadChunk>* reader,
                                            v1::SceneInfo* response) {
  const Clock::time_point start = Clock::now();
  grpc::Status status = Authorize(*context);
  if (status.ok()) {
    status = Guard("UploadScene", [&] {
      SceneStore::Reservation memory;
      SceneBundleAssembler bundle(limits_.max_scene_bundle_bytes,
                                  [&](uint64_t total_bytes) { memory = ReserveUpload(total_bytes); });
      v1::SceneUploadChunk chunk;
      bool complete = false;
      grpc::Status chunk_status = grpc::Status::OK;
      while (reader->Read(&chunk)) {
        if (complete) {
          return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT,
                              "scene_upload: data after the bundle's last byte (offset " +
                                  std::to_string(chunk.offset()) + ")");
        }
        chunk_status = SceneStatus([&] {
          complete = bundle.Add(chunk);
          return grpc::Status::OK;
        });
        if (!chunk_status.ok()) return chunk_status;
      }
      if (!complete) {
        return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT,
                            "scene_upload: the stream ended before the bundle was complete");
      }
      v1::SceneDescription scene;
      grpc::Status parsed = SceneStatus([&] {
        scene = bundle.Finish();
        return grpc::Status::OK;
      });
      if (!parsed.ok()) return parsed;
      // Finish() verified the hash already.
      return RunOnWorker(context, "UploadScene",
                         [&] { return DoLoadScene(std::move(scene), /*expected_id=*/"", response); });
    });
  }
  Record("upload_scene", status, start, 0);
  return status;
}

SceneStore::Reservation RenderServiceImpl::ReserveUpload(uint64_t total_bytes) {
  // The assembled bytes, then the description parsed from them while the bytes go.
  const uint64_t bytes = 2 * total_bytes;
  return scenes_.Reserve(bytes, "scene_upload of " + FormatBytes(total_bytes) + " needs about " +
                                    FormatBytes(bytes) + " to assemble");
}

grpc::Status RenderServiceImpl::AdmitRequestMemory(
    uint64_t bytes, std::string_view field, bool prepaid,
    std::shared_ptr<RequestMemoryBudget::Reservation>* held) {
  const std::string what = FieldPath(field, "spec");
  if (prepaid) return request_memory_->CheckFits(bytes, what);
  return request_memory_->TryReserve(bytes, what, held);
}

uint64_t RenderServiceImpl::StreamFrameBytes(const v1::RenderRequest& request) const {
  bool valid = false;
  VisitSensor(request.sensor_case(), [&](auto kind) {
    using Sensor = decltype(kind);
    valid = Sensor::Validate(Sensor::Of(request), limits_, "").ok();
  });
  return valid ? RequestMemoryBytes(request) : RequestMemoryBytes(v1::RenderRequest());
}

grpc::Status RenderServiceImpl::DescribeScene(grpc::ServerContext* context,
                                              const v1::DescribeSceneRequest* request,
                                              v1::SceneInfo* response) {
  const Clock::time_point start = Clock::now();
  grpc::Status status = Authorize(*context);
  if (status.ok()) {
    status = Guard("DescribeScene", [&] {
      const auto scene = scenes_.Find(request->scene_id());
      if (!scene) {
        return grpc::Status(grpc::StatusCode::NOT_FOUND, "scene_id '" + request->scene_id() +
                                                             "' is not loaded on this server");
      }
      *response = scene->info();
      return grpc::Status::OK;
    });
  }
  Record("describe_scene", status, start, 0);
  return status;
}

grpc::Status RenderServiceImpl::ListScenes(grpc::ServerContext* context,
                                           const v1::ListScenesRequest*,
                                           v1::ListScenesResponse* response) {
  const Clock::time_point start = Clock::now();
  grpc::Status status = Authorize(*context);
  if (status.ok()) {
    status = Guard("ListScenes", [&] {
      for (const v1::SceneInfo& info : scenes_.List()) *response->add_scenes() = info;
      return grpc::Status::OK;
    });
  }
  Record("list_scenes", status, start, 0);
  return status;
}

grpc::Status RenderServiceImpl::DescribeSeabedMap(grpc::ServerContext* context,
                                                  const v1::SeabedMapRequest* request,
                                                  v1::SeabedMap* response) {
  const Clock::time_point start = Clock::now();
  grpc::Status status = Authorize(*context);
  if (status.ok()) {
    status = Guard("DescribeSeabedMap", [&] {
      constexpr uint32_t kMaxCellsPerSide = 4096;
      const uint32_t cells = request->max_cells_per_side();
      if (cells < 2 || cells > kMaxCellsPerSide) {
        return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT,
                            "max_cells_per_side must be 2 to 4096, got " + std::to_string(cells));
      }
      const auto scene = scenes_.Find(request->scene_id());
      if (!scene) {
        return grpc::Status(grpc::StatusCode::NOT_FOUND, "scene_id '" + request->scene_id() +
                                                             "' is not loaded on this server");
      }
      // The grid, its reply and the serialized copy: 3 floats per cell at most.
      std::shared_ptr<RequestMemoryBudget::Reservation> held;
      const uint64_t bytes = 3ull * 4ull * cells * cells;
      grpc::Status admitted = request_memory_->TryReserve(
          bytes, "seabed map of " + std::to_string(cells) + " x " + std::to_string(cells) + " cells",
          &held);
      if (!admitted.ok()) return admitted;
      try {
        *response = SeabedMapProto(RasteriseSeabed(scene->meshes(), static_cast<int>(cells)));
      } catch (const std::invalid_argument& e) {
        return grpc::Status(grpc::StatusCode::FAILED_PRECONDITION, e.what());
      }
      return grpc::Status::OK;
    });
  }
  Record("describe_seabed_map", status, start, 0);
  return status;
}

grpc::Status RenderServiceImpl::FindScene(const v1::FrameContext& context, std::string_view field,
                                          std::shared_ptr<const Scene>* scene,
                                          std::string* missing_scene_id) const {
  *scene = scenes_.Find(context.scene_id());
  if (*scene) return grpc::Status::OK;
  if (missing_scene_id != nullptr) *missing_scene_id = context.scene_id();
  return grpc::Status(grpc::StatusCode::NOT_FOUND,
                      FieldPath(field, "context.scene_id '" + context.scene_id() +
                                           "' is not loaded on this server"));
}

template <typename Sensor>
grpc::Status RenderServiceImpl::DoSensor(const typename Sensor::Request& request,
                                         std::string_view field, bool prepaid,
                                         typename Sensor::Result* response,
                                         std::string* missing_scene_id) {
  grpc::Status status = Sensor::Validate(request, limits_, field);
  if (!status.ok()) return status;
  std::shared_ptr<RequestMemoryBudget::Reservation> memory;
  status = AdmitRequestMemory(RequestMemoryBytes(request), field, prepaid, &memory);
  if (!status.ok()) return status;
  std::shared_ptr<const Scene> scene;
  status = FindScene(request.context(), field, &scene, missing_scene_id);
  if (!status.ok()) return status;
  thread_local typename Sensor::Scratch scratch;
  const v1::FrameContext& context = request.context();
  const SensorFrame frame{.scene = *scene,
                          .X_WB = ToEigen(context.vehicle_pose_ned()),
                          .seed = context.seed(),
                          .t_s = context.t_s(),
                          .cameras = *cameras_,
                          .field = field};
  return Sensor::Render(frame, request, &scratch, response);
}

template <typename Sensor>
grpc::Status RenderServiceImpl::RenderUnary(grpc::ServerContext* context,
                                            const typename Sensor::Request& request,
                                            typename Sensor::Result* response) {
  const Clock::time_point start = Clock::now();
  grpc::Status status = Authorize(*context);
  if (status.ok()) {
    status = RunOnWorker(context, Sensor::kRpc, [&] {
      return DoSensor<Sensor>(request, "", /*prepaid=*/false, response, nullptr);
    });
  }
  Record(Sensor::kName, status, start, status.ok() ? Sensor::RaysTraced(*response) : 0);
  return status;
}

grpc::Status RenderServiceImpl::RenderEchoSounder(grpc::ServerContext* context,
                                                  const v1::EchoSounderRequest* request,
                                                  v1::EchoSounderResult* response) {
  return RenderUnary<EchoSounderSensor>(context, *request, response);
}

grpc::Status RenderServiceImpl::RenderSideScan(grpc::ServerContext* context,
                                               const v1::SideScanRequest* request,
                                               v1::SideScanResult* response) {
  return RenderUnary<SideScanSensor>(context, *request, response);
}

grpc::Status RenderServiceImpl::RenderMultibeam(grpc::ServerContext* context,
                                                const v1::MultibeamRequest* request,
                                                v1::MultibeamResult* response) {
  return RenderUnary<MultibeamSensor>(context, *request, response);
}

grpc::Status RenderServiceImpl::RenderCamera(grpc::ServerContext* context,
                                             const v1::CameraRequest* request,
                                             v1::CameraResult* response) {
  return RenderUnary<CameraSensor>(context, *request, response);
}

grpc::Status RenderServiceImpl::RenderFls(grpc::ServerContext* context,
                                          const v1::ImagingSonarRequest* request,
                                          v1::ImagingSonarResult* response) {
  return RenderUnary<FlsSensor>(context, *request, response);
}

grpc::Status RenderServiceImpl::RenderScanningSonar(grpc::ServerContext* context,
                                                    const v1::ScanningSonarRequest* request,
                                                    v1::ScanningSonarResult* response) {
  return RenderUnary<ScanningSonarSensor>(context, *request, response);
}

grpc::Status RenderServiceImpl::DoRender(const v1::RenderRequest& request,
                                         v1::RenderResult* result) {
  std::string* missing = result->mutable_missing_scene_id();
  grpc::Status status;
  const bool sensor_set = VisitSensor(request.sensor_case(), [&](auto kind) {
    using Sensor = decltype(kind);
    // On a stream, the sensor's oneof field prefixes its errors' fields.
    status = DoSensor<Sensor>(Sensor::Of(request), Sensor::kName, /*prepaid=*/true,
                              Sensor::MutableOf(result), missing);
  });
  if (sensor_set) return status;
  return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT,
                      "sensor must be set (one of: echo_sounder, side_scan, multibeam, camera, fls, "
                      "scanning_sonar), "
                      "or scene_upload");
}

namespace {
v1::RenderResult StatusResult(uint64_t sequence, const grpc::Status& status) {
  v1::RenderResult result;
  result.set_sequence(sequence);
  result.set_status_code(status.error_code());
  result.set_status_message(status.error_message());
  return result;
}
}  // namespace

void RenderServiceImpl::HandleStreamUpload(StreamSession* session, v1::RenderRequest request) {
  const uint64_t sequence = request.sequence();
  const Clock::time_point start = Clock::now();
  if (request.sensor_case() != v1::RenderRequest::SENSOR_NOT_SET) {
    session->Answer(StatusResult(
        sequence, grpc::Status(grpc::StatusCode::INVALID_ARGUMENT,
                               "scene_upload and a sensor are both set; send them apart")));
    return;
  }
  if (!session->bundle) {
    session->bundle = std::make_unique<SceneBundleAssembler>(
        limits_.max_scene_bundle_bytes,
        [this, session](uint64_t total_bytes) { session->upload_memory = ReserveUpload(total_bytes); });
  }
  bool complete = false;
  grpc::Status status = SceneStatus([&] {
    complete = session->bundle->Add(request.scene_upload());
    return grpc::Status::OK;
  });
  if (status.ok() && !complete) {
    // Slices before the last are not answered; they count as answered at once.
    std::lock_guard lock(session->mutex);
    --session->unanswered;
    session->changed.notify_all();
    return;
  }
  v1::RenderResult result;
  result.set_sequence(sequence);
  if (status.ok()) {
    v1::SceneDescription scene;
    status = SceneStatus([&] {
      scene = session->bundle->Finish();
      return grpc::Status::OK;
    });
    if (status.ok()) {
      // The build is heavy: it runs on a worker; the stream reads on once it is held.
      // Finish() verified the hash already.
      Completion completion;
      const bool queued = pool_->Submit(
          [&] {
            completion.Finish(Guard("RenderStream scene_upload", [&] {
              return DoLoadScene(std::move(scene), /*expected_id=*/"", result.mutable_scene_loaded());
            }));
          },
          [&] { return session->cancelled.load(); });
      if (queued) {
        std::unique_lock lock(completion.mutex);
        completion.done_cv.wait(lock, [&] { return completion.done; });
        status = completion.status;
      } else {
        status = grpc::Status(grpc::StatusCode::CANCELLED, "stream cancelled during upload");
      }
    }
  }
  session->bundle.reset();
  session->upload_memory.Release();
  if (!status.ok()) result = StatusResult(sequence, status);
  Record("upload_scene", status, start, 0);
  session->Answer(std::move(result));
}

void RenderServiceImpl::HandleStreamFrame(StreamSession* session, v1::RenderRequest request,
                                          std::shared_ptr<RequestMemoryBudget::Reservation> memory) {
  const Clock::time_point start = Clock::now();
  auto owned = std::make_shared<v1::RenderRequest>(std::move(request));
  auto task = [this, session, owned, start, memory] {
    v1::RenderResult result;
    result.set_sequence(owned->sequence());
    RenderStopCondition stop;
    if (owned->timeout_ms() > 0) stop.deadline = start + std::chrono::milliseconds(owned->timeout_ms());
    stop.cancelled = &session->cancelled;
    const grpc::Status status = Guard("RenderStream frame", [&] {
      ScopedRenderStop scoped(stop);
      CheckRenderStop();
      return DoRender(*owned, &result);
    });
    if (!status.ok()) {
      result.clear_sensor();
      result.set_status_code(status.error_code());
      result.set_status_message(status.error_message());
    } else {
      result.clear_missing_scene_id();
    }
    const FrameMetrics metrics = MetricsOf(*owned, result, status);
    Record(metrics.sensor, status, start, metrics.rays);
    session->Answer(std::move(result), memory);
  };
  const uint64_t sequence = owned->sequence();
  const bool queued = pool_->Submit(std::move(task), [&] {
    if (session->context->IsCancelled()) session->cancelled.store(true);
    return session->cancelled.load() || draining();
  });
  if (!queued) {
    session->Answer(StatusResult(
        sequence, grpc::Status(grpc::StatusCode::UNAVAILABLE,
                               draining() ? "server draining: send the frame elsewhere"
                                          : "stream cancelled")));
  }
  UpdateGauges();
}

grpc::Status RenderServiceImpl::RenderStream(
    grpc::ServerContext* context,
    grpc::ServerReaderWriter<v1::RenderResult, v1::RenderRequest>* stream) {
  grpc::Status status = Authorize(*context);
  if (!status.ok()) return status;
  StreamSession session;
  session.context = context;
  session.stream = stream;
  session.draining = &draining_;
  {
    std::lock_guard lock(sessions_mutex_);
    sessions_.insert(&session);
  }
  std::thread writer([&session] { session.WriterLoop(); });
  v1::RenderRequest request;
  while (!draining() && !session.cancelled.load() && stream->Read(&request)) {
    {
      // At most stream_window requests unanswered: beyond it the stream is not read,
      // so HTTP/2 flow control holds the client back.
      std::unique_lock lock(session.mutex);
      while (session.unanswered >= stream_window_ && !session.cancelled.load()) {
        if (session.changed.wait_for(lock, kPollInterval) == std::cv_status::timeout &&
            context->IsCancelled()) {
          session.cancelled.store(true);
        }
      }
      if (session.cancelled.load()) break;
      ++session.unanswered;
    }
    if (request.has_scene_upload()) {
      HandleStreamUpload(&session, std::move(request));
    } else {
      // The frame's memory is promised before the stream reads on: while requests in
      // flight hold the budget, the stream waits, and flow control holds the client back.
      std::shared_ptr<RequestMemoryBudget::Reservation> memory;
      const grpc::Status admitted = request_memory_->ReserveWaiting(
          StreamFrameBytes(request),
          [&] { return session.cancelled.load() || draining() || context->IsCancelled(); }, &memory);
      if (admitted.ok()) {
        HandleStreamFrame(&session, std::move(request), std::move(memory));
      } else {
        session.Answer(StatusResult(request.sequence(), admitted));
      }
    }
    request.Clear();
  }
  {
    std::lock_guard lock(session.mutex);
    session.reading_done = true;
  }
  session.changed.notify_all();
  writer.join();
  {
    std::lock_guard lock(sessions_mutex_);
    sessions_.erase(&session);
  }
  if (session.cancelled.load()) return grpc::Status(grpc::StatusCode::CANCELLED, "cancelled");
  if (draining()) {
    return grpc::Status(grpc::StatusCode::UNAVAILABLE,
                        "server draining: requests not answered on this stream were not read");
  }
  return grpc::Status::OK;
}

}  // namespace bathyray
