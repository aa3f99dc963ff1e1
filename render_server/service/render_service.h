// The gRPC RenderService: validates every request first, renders on the calling
// thread, maps every failure to a precise status. Nothing escapes a handler: an
// unexpected exception becomes INTERNAL with a request id that is also logged.
//
// Thread safety: handlers run concurrently; scenes are shared read-only.
#pragma once

#include <atomic>
#include <filesystem>
#include <memory>

#include "bathyray/v1/render_service.grpc.pb.h"
#include "render_server/camera/camera_context_pool.h"
#include "render_server/scene/scene_store.h"
#include "render_server/service/service_limits.h"

namespace bathyray {

// Camera rendering: where the GLSL shaders are and how many OSMesa contexts to keep.
struct CameraServiceOptions {
  // Empty: the source tree's shaders/ (DefaultShadersDir()).
  std::filesystem::path shaders_dir;
  // GL contexts (concurrent camera renders); 0 means 2.
  int gl_contexts = 0;
};

class RenderServiceImpl final : public v1::RenderService::Service {
 public:
  // Loads and compiles the camera shaders: throws ShaderError (a broken or missing
  // shader, by file and line) or std::runtime_error (no OSMesa context).
  RenderServiceImpl(std::filesystem::path terrains_dir, ServiceLimits limits,
                    const CameraServiceOptions& camera = {});

  grpc::Status LoadScene(grpc::ServerContext* context, const v1::LoadSceneRequest* request,
                         v1::SceneInfo* response) override;
  grpc::Status DescribeScene(grpc::ServerContext* context,
                             const v1::DescribeSceneRequest* request,
                             v1::SceneInfo* response) override;
  grpc::Status ListScenes(grpc::ServerContext* context, const v1::ListScenesRequest* request,
                          v1::ListScenesResponse* response) override;
  grpc::Status RenderEchoSounder(grpc::ServerContext* context,
                                 const v1::EchoSounderRequest* request,
                                 v1::EchoSounderResult* response) override;
  grpc::Status RenderSideScan(grpc::ServerContext* context, const v1::SideScanRequest* request,
                              v1::SideScanResult* response) override;
  grpc::Status RenderMultibeam(grpc::ServerContext* context, const v1::MultibeamRequest* request,
                               v1::MultibeamResult* response) override;
  grpc::Status RenderCamera(grpc::ServerContext* context, const v1::CameraRequest* request,
                            v1::CameraResult* response) override;
  grpc::Status RenderStream(
      grpc::ServerContext* context,
      grpc::ServerReaderWriter<v1::RenderResult, v1::RenderRequest>* stream) override;

  const ServiceLimits& limits() const { return limits_; }

 private:
  grpc::Status DoLoadScene(const v1::LoadSceneRequest& request, v1::SceneInfo* response);
  grpc::Status DoEchoSounder(const v1::EchoSounderRequest& request, std::string_view field,
                             v1::EchoSounderResult* response);
  grpc::Status DoSideScan(const v1::SideScanRequest& request, std::string_view field,
                          v1::SideScanResult* response);
  grpc::Status DoMultibeam(const v1::MultibeamRequest& request, std::string_view field,
                           v1::MultibeamResult* response);
  grpc::Status DoCamera(const v1::CameraRequest& request, std::string_view field,
                        v1::CameraResult* response);
  // The scene a frame names, or NOT_FOUND naming the field.
  grpc::Status FindScene(const v1::FrameContext& context, std::string_view field,
                         std::shared_ptr<const Scene>* scene) const;
  grpc::Status DoRender(const v1::RenderRequest& request, v1::RenderResult* result);
  // Runs body, turning any exception into INTERNAL with a logged request id.
  template <typename Body>
  grpc::Status Guard(const char* rpc, Body&& body);

  ServiceLimits limits_;
  SceneStore scenes_;
  std::unique_ptr<CameraContextPool> cameras_;
  std::atomic<uint64_t> next_request_id_{1};
};

}  // namespace bathyray
