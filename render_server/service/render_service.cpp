#include "render_server/service/render_service.h"

#include <cstdio>
#include <string>

#include "proto/proto_conversions.h"
#include "render_server/acoustic/echo_sounder.h"
#include "render_server/acoustic/multibeam.h"
#include "render_server/acoustic/side_scan.h"
#include "render_server/camera/camera_frame.h"
#include "render_server/scene/scene_builder.h"
#include "render_server/scene/scene_error.h"
#include "render_server/service/request_validation.h"

namespace bathyray {

RenderServiceImpl::RenderServiceImpl(std::filesystem::path terrains_dir, ServiceLimits limits,
                                     const CameraServiceOptions& camera)
    : limits_(limits),
      scenes_(std::move(terrains_dir), limits.max_scenes),
      cameras_(std::make_unique<CameraContextPool>(LoadShaderSources(camera.shaders_dir),
                                                   camera.gl_contexts)) {}

template <typename Body>
grpc::Status RenderServiceImpl::Guard(const char* rpc, Body&& body) {
  const uint64_t request_id = next_request_id_.fetch_add(1);
  try {
    return body();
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

grpc::Status RenderServiceImpl::DoLoadScene(const v1::LoadSceneRequest& request,
                                            v1::SceneInfo* response) {
  if (!request.has_scene()) {
    return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, "scene must be set");
  }
  try {
    *response = scenes_.Load(request.scene())->info();
    return grpc::Status::OK;
  } catch (const SceneFileMissing& e) {
    return grpc::Status(grpc::StatusCode::NOT_FOUND, e.what());
  } catch (const SceneStoreFull& e) {
    return grpc::Status(grpc::StatusCode::RESOURCE_EXHAUSTED, e.what());
  } catch (const SceneInputError& e) {
    return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, e.what());
  } catch (const SceneError& e) {
    return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, e.what());
  }
}

grpc::Status RenderServiceImpl::LoadScene(grpc::ServerContext*, const v1::LoadSceneRequest* request,
                                          v1::SceneInfo* response) {
  return Guard("LoadScene", [&] { return DoLoadScene(*request, response); });
}

grpc::Status RenderServiceImpl::DescribeScene(grpc::ServerContext*,
                                              const v1::DescribeSceneRequest* request,
                                              v1::SceneInfo* response) {
  return Guard("DescribeScene", [&] {
    const auto scene = scenes_.Find(request->scene_id());
    if (!scene) {
      return grpc::Status(grpc::StatusCode::NOT_FOUND,
                          "scene_id '" + request->scene_id() + "' is not loaded on this server");
    }
    *response = scene->info();
    return grpc::Status::OK;
  });
}

grpc::Status RenderServiceImpl::ListScenes(grpc::ServerContext*, const v1::ListScenesRequest*,
                                           v1::ListScenesResponse* response) {
  return Guard("ListScenes", [&] {
    for (const v1::SceneInfo& info : scenes_.List()) *response->add_scenes() = info;
    return grpc::Status::OK;
  });
}

grpc::Status RenderServiceImpl::FindScene(const v1::FrameContext& context, std::string_view field,
                                          std::shared_ptr<const Scene>* scene) const {
  *scene = scenes_.Find(context.scene_id());
  if (*scene) return grpc::Status::OK;
  return grpc::Status(grpc::StatusCode::NOT_FOUND,
                      std::string(field) + (field.empty() ? "" : ".") + "context.scene_id '" +
                          context.scene_id() + "' is not loaded on this server");
}

grpc::Status RenderServiceImpl::DoEchoSounder(const v1::EchoSounderRequest& request,
                                              std::string_view field,
                                              v1::EchoSounderResult* response) {
  grpc::Status status = ValidateEchoSounderRequest(request, limits_, field);
  if (!status.ok()) return status;
  std::shared_ptr<const Scene> scene;
  if (!(status = FindScene(request.context(), field, &scene)).ok()) return status;
  thread_local EchoSounderScratch scratch;
  bathyray::RenderEchoSounder(*scene, ToEigen(request.context().vehicle_pose_ned()),
                              MakeEchoSounderParams(request.spec()), request.context().seed(),
                              request.context().t_s(), &scratch, response);
  return grpc::Status::OK;
}

grpc::Status RenderServiceImpl::DoSideScan(const v1::SideScanRequest& request,
                                           std::string_view field, v1::SideScanResult* response) {
  grpc::Status status = ValidateSideScanRequest(request, limits_, field);
  if (!status.ok()) return status;
  std::shared_ptr<const Scene> scene;
  if (!(status = FindScene(request.context(), field, &scene)).ok()) return status;
  thread_local SideScanScratch scratch;
  bathyray::RenderSideScan(*scene, ToEigen(request.context().vehicle_pose_ned()),
                           MakeSideScanParams(request.spec()), request.context().seed(),
                           request.context().t_s(), &scratch, response);
  return grpc::Status::OK;
}

grpc::Status RenderServiceImpl::DoMultibeam(const v1::MultibeamRequest& request,
                                            std::string_view field, v1::MultibeamResult* response) {
  grpc::Status status = ValidateMultibeamRequest(request, limits_, field);
  if (!status.ok()) return status;
  std::shared_ptr<const Scene> scene;
  if (!(status = FindScene(request.context(), field, &scene)).ok()) return status;
  thread_local MultibeamScratch scratch;
  bathyray::RenderMultibeam(*scene, ToEigen(request.context().vehicle_pose_ned()),
                            MakeMultibeamParams(request.spec()), request.context().seed(),
                            request.context().t_s(), &scratch, response);
  return grpc::Status::OK;
}

grpc::Status RenderServiceImpl::DoCamera(const v1::CameraRequest& request, std::string_view field,
                                         v1::CameraResult* response) {
  grpc::Status status = ValidateCameraRequest(request, limits_, field);
  if (!status.ok()) return status;
  std::shared_ptr<const Scene> scene;
  if (!(status = FindScene(request.context(), field, &scene)).ok()) return status;
  thread_local CameraFrameScratch scratch;
  try {
    RenderCameraFrame(*cameras_, *scene, ToEigen(request.context().vehicle_pose_ned()),
                      MakeCameraParams(request.spec()), request.context().seed(),
                      request.context().t_s(), &scratch, response);
  } catch (const std::invalid_argument& e) {
    // Only the lens distortion plan throws this: coefficients that fold the image.
    return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT,
                        std::string(field) + (field.empty() ? "" : ".") + "spec.distortion: " +
                            e.what());
  }
  return grpc::Status::OK;
}

grpc::Status RenderServiceImpl::RenderCamera(grpc::ServerContext*, const v1::CameraRequest* request,
                                             v1::CameraResult* response) {
  return Guard("RenderCamera", [&] { return DoCamera(*request, "", response); });
}

grpc::Status RenderServiceImpl::RenderSideScan(grpc::ServerContext*,
                                               const v1::SideScanRequest* request,
                                               v1::SideScanResult* response) {
  return Guard("RenderSideScan", [&] { return DoSideScan(*request, "", response); });
}

grpc::Status RenderServiceImpl::RenderMultibeam(grpc::ServerContext*,
                                                const v1::MultibeamRequest* request,
                                                v1::MultibeamResult* response) {
  return Guard("RenderMultibeam", [&] { return DoMultibeam(*request, "", response); });
}

grpc::Status RenderServiceImpl::RenderEchoSounder(grpc::ServerContext*,
                                                  const v1::EchoSounderRequest* request,
                                                  v1::EchoSounderResult* response) {
  return Guard("RenderEchoSounder", [&] { return DoEchoSounder(*request, "", response); });
}

grpc::Status RenderServiceImpl::DoRender(const v1::RenderRequest& request,
                                         v1::RenderResult* result) {
  switch (request.sensor_case()) {
    case v1::RenderRequest::kEchoSounder:
      return DoEchoSounder(request.echo_sounder(), "echo_sounder",
                           result->mutable_echo_sounder());
    case v1::RenderRequest::kSideScan:
      return DoSideScan(request.side_scan(), "side_scan", result->mutable_side_scan());
    case v1::RenderRequest::kMultibeam:
      return DoMultibeam(request.multibeam(), "multibeam", result->mutable_multibeam());
    case v1::RenderRequest::kCamera:
      return DoCamera(request.camera(), "camera", result->mutable_camera());
    case v1::RenderRequest::SENSOR_NOT_SET:
      break;
  }
  return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT,
                      "sensor must be set (one of: echo_sounder, side_scan, multibeam, camera)");
}

grpc::Status RenderServiceImpl::RenderStream(
    grpc::ServerContext* context,
    grpc::ServerReaderWriter<v1::RenderResult, v1::RenderRequest>* stream) {
  return Guard("RenderStream", [&] {
    v1::RenderRequest request;
    v1::RenderResult result;
    while (stream->Read(&request)) {
      if (context->IsCancelled()) return grpc::Status(grpc::StatusCode::CANCELLED, "cancelled");
      result.Clear();
      result.set_sequence(request.sequence());
      const grpc::Status status =
          Guard("RenderStream frame", [&] { return DoRender(request, &result); });
      if (!status.ok()) {
        result.clear_sensor();
        result.set_status_code(status.error_code());
        result.set_status_message(status.error_message());
      }
      if (!stream->Write(result)) break;
    }
    return grpc::Status::OK;
  });
}

}  // namespace bathyray
