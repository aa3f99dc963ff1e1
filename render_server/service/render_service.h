// The gRPC RenderService. Every request is handed to the worker pool
// (render_worker_pool.h), which validates and renders it; the gRPC thread waits
// (unary) or goes on reading (RenderStream). Every failure maps to a precise status;
// nothing escapes a handler: an unexpected exception becomes INTERNAL with a request
// id that is also logged.
//
// Backpressure: the pool's queue is bounded (beyond it a unary call gets
// RESOURCE_EXHAUSTED; a stream stops reading, so gRPC's flow control holds the client
// back), and each stream has at most stream_window requests read but not yet
// answered. Deadlines (the call's, or RenderRequest.timeout_ms) and cancellation stop
// a render between ray batches (render_stop.h).
//
// Scenes are content-addressed: a frame names its scene by hash; a server that lacks
// it answers NOT_FOUND with missing_scene_id, and the client uploads the bundle
// (UploadScene, or SceneUploadChunk messages on the stream).
//
// Memory (memory is admitted before it is allocated): the service has one ceiling,
// memory_limit_bytes (render_server --memory-limit-mb), split into the scene budget
// (the scene store: held scenes, builds and uploads in progress) and the request memory
// (request_memory.h: every frame's result and scratch, reserved from its validated spec
// before it is rendered), less what the process held when the service started. Every
// reservation is also checked against the process's actual use (MemoryCeiling), so work
// is refused (RESOURCE_EXHAUSTED) before the process could be killed.
//
// Thread safety: handlers run concurrently; scenes are shared read-only.
#pragma once

#include <atomic>
#include <chrono>
#include <filesystem>
#include <memory>
#include <mutex>
#include <set>
#include <string>

#include "bathyray/v1/render_service.grpc.pb.h"
#include "render_server/camera/camera_context_pool.h"
#include "render_server/scene/process_memory.h"
#include "render_server/scene/scene_store.h"
#include "render_server/service/render_worker_pool.h"
#include "render_server/service/request_memory.h"
#include "proto/service_limits.h"

namespace bathyray {

class ServerMetrics;

// Camera rendering: where the GLSL shaders are and how many OSMesa contexts to keep.
struct CameraServiceOptions {
  // Empty: the source tree's shaders/ (DefaultShadersDir()).
  std::filesystem::path shaders_dir;
  // GL contexts (concurrent camera renders); 0 means 2.
  int gl_contexts = 0;
};

struct RenderServiceOptions {
  std::filesystem::path terrains_dir;
  ServiceLimits limits;
  CameraServiceOptions camera;
  // Render workers; 0 means one per core.
  int worker_threads = 0;
  // Requests waiting for a worker, over all calls.
  size_t max_queued = 256;
  // Requests read from one stream and not yet answered.
  size_t stream_window = 32;
  // The process's memory ceiling; 0: DefaultMemoryLimitBytes() (process_memory.h).
  uint64_t memory_limit_bytes = 0;
  // Memory bound of the scene cache (least recently used scenes are evicted), part of
  // the ceiling; 0: half of memory_limit_bytes, at most 4 GiB.
  uint64_t scene_cache_bytes = 0;
  // How the scene budget is set, named in its errors.
  std::string scene_budget_name = "--scene-cache-mb";
  // Non-empty: every RenderService call must carry "authorization: Bearer <token>".
  std::string token;
  // Optional; must outlive the service.
  ServerMetrics* metrics = nullptr;
};

class RenderServiceImpl final : public v1::RenderService::Service {
 public:
  // Loads and compiles the camera shaders: throws ShaderError (a broken or missing
  // shader, by file and line) or std::runtime_error (no OSMesa context);
  // std::invalid_argument when the memory limit leaves too little for requests after
  // the scene budget and the process's own memory.
  explicit RenderServiceImpl(const RenderServiceOptions& options);
  RenderServiceImpl(std::filesystem::path terrains_dir, ServiceLimits limits,
                    const CameraServiceOptions& camera = {});
  ~RenderServiceImpl() override;

  grpc::Status LoadScene(grpc::ServerContext* context, const v1::LoadSceneRequest* request,
                         v1::SceneInfo* response) override;
  grpc::Status UploadScene(grpc::ServerContext* context,
                           grpc::ServerReader<v1::SceneUploadChunk>* reader,
                           v1::SceneInfo* response) override;
  grpc::Status DescribeScene(grpc::ServerContext* context,
                             const v1::DescribeSceneRequest* request,
                             v1::SceneInfo* response) override;
  grpc::Status ListScenes(grpc::ServerContext* context, const v1::ListScenesRequest* request,
                          v1::ListScenesResponse* response) override;
  grpc::Status DescribeSeabedMap(grpc::ServerContext* context,
                                 const v1::SeabedMapRequest* request,
                                 v1::SeabedMap* response) override;
  grpc::Status RenderEchoSounder(grpc::ServerContext* context,
                                 const v1::EchoSounderRequest* request,
                                 v1::EchoSounderResult* response) override;
  grpc::Status RenderSideScan(grpc::ServerContext* context, const v1::SideScanRequest* request,
                              v1::SideScanResult* response) override;
  grpc::Status RenderMultibeam(grpc::ServerContext* context, const v1::MultibeamRequest* request,
                               v1::MultibeamResult* response) override;
  grpc::Status RenderCamera(grpc::ServerContext* context, const v1::CameraRequest* request,
                            v1::CameraResult* response) override;
  grpc::Status RenderFls(grpc::ServerContext* context, const v1::ImagingSonarRequest* request,
                         v1::ImagingSonarResult* response) override;
  grpc::Status RenderScanningSonar(grpc::ServerContext* context,
                                   const v1::ScanningSonarRequest* request,
                                   v1::ScanningSonarResult* response) override;
  grpc::Status RenderStream(
      grpc::ServerContext* context,
      grpc::ServerReaderWriter<v1::RenderResult, v1::RenderRequest>* stream) override;

  // Draining: streams stop taking new requests, finish what they hold and end with
  // UNAVAILABLE so their clients send the rest elsewhere.
  void StartDraining();
  bool draining() const { return draining_.load(); }

  const ServiceLimits& limits() const { return limits_; }
  const MemoryCeiling& memory_ceiling() const { return *ceiling_; }
  const SceneStore& scenes() const { return scenes_; }
  const RequestMemoryBudget& request_memory() const { return *request_memory_; }
  const RenderWorkerPool& pool() const { return *pool_; }

 private:
  using Clock = std::chrono::steady_clock;
  struct StreamSession;

  grpc::Status Authorize(const grpc::ServerContext& context) const;
  grpc::Status DoLoadScene(v1::SceneDescription scene, const std::string& expected_id,
                           v1::SceneInfo* response);
  // One frame of a sensor kind (sensor_traits.h): validated, its memory admitted, its
  // scene found, rendered. field: its path in the request ("" unary, the oneof field on a
  // stream). prepaid: its memory was reserved when it was read (a stream's frame);
  // otherwise it is reserved here, after validation.
  template <typename Sensor>
  grpc::Status DoSensor(const typename Sensor::Request& request, std::string_view field,
                        bool prepaid, typename Sensor::Result* response,
                        std::string* missing_scene_id);
  // A unary render rpc: authorized, rendered on a worker, recorded in the metrics.
  template <typename Sensor>
  grpc::Status RenderUnary(grpc::ServerContext* context, const typename Sensor::Request& request,
                           typename Sensor::Result* response);
  // OK when bytes for the request at `field` are admitted: prepaid only checks that they
  // fit at all, else they are reserved into *held.
  grpc::Status AdmitRequestMemory(uint64_t bytes, std::string_view field, bool prepaid,
                                  std::shared_ptr<RequestMemoryBudget::Reservation>* held);
  // A stream frame's memory, reserved before it is read on: its estimate when valid, a
  // reply's when not (its worker answers the error).
  uint64_t StreamFrameBytes(const v1::RenderRequest& request) const;
  // Reserves an upload's assembly (the bundle and its parsed copy) from the scene budget.
  SceneStore::Reservation ReserveUpload(uint64_t total_bytes);
  // The scene a frame names, or NOT_FOUND naming the field (and *missing_scene_id set).
  grpc::Status FindScene(const v1::FrameContext& context, std::string_view field,
                         std::shared_ptr<const Scene>* scene,
                         std::string* missing_scene_id) const;
  grpc::Status DoRender(const v1::RenderRequest& request, v1::RenderResult* result);
  // Runs body on a worker with the call's deadline and cancellation installed, and
  // waits for it. RESOURCE_EXHAUSTED when the queue is full.
  template <typename Body>
  grpc::Status RunOnWorker(grpc::ServerContext* context, const char* rpc, Body&& body);
  // One stream request (a frame or an upload slice), answered into the session.
  void HandleStreamUpload(StreamSession* session, v1::RenderRequest request);
  void HandleStreamFrame(StreamSession* session, v1::RenderRequest request,
                         std::shared_ptr<RequestMemoryBudget::Reservation> memory);
  // Runs body, turning any exception into INTERNAL with a logged request id.
  template <typename Body>
  grpc::Status Guard(const char* rpc, Body&& body);
  void Record(std::string_view sensor, const grpc::Status& status, Clock::time_point start,
              uint64_t rays) const;
  void UpdateGauges() const;

  ServiceLimits limits_;
  std::string token_;
  size_t stream_window_;
  ServerMetrics* metrics_;
  std::unique_ptr<MemoryCeiling> ceiling_;
  SceneStore scenes_;
  std::unique_ptr<CameraContextPool> cameras_;
  std::unique_ptr<RenderWorkerPool> pool_;
  std::unique_ptr<RequestMemoryBudget> request_memory_;
  std::atomic<uint64_t> next_request_id_{1};
  std::atomic<bool> draining_{false};
  std::mutex sessions_mutex_;
  std::set<StreamSession*> sessions_;
};

}  // namespace bathyray
