// libFuzzer target: a binary v1::RenderRequest (one message of the RenderStream rpc),
// decoded with ParseFromArray and validated as RenderServiceImpl::DoRender does, with the
// default ServiceLimits and the field prefix of the sensor that is set.
//   - A rejected request has status INVALID_ARGUMENT or RESOURCE_EXHAUSTED and a UTF-8
//     message that starts with the field path ("side_scan.spec....").
//   - An accepted request must be usable: its params are built (Make...Params, which
//     assume a valid spec) and, when it traces at most kMaxRenderedRays rays (so that a
//     run stays fast), an acoustic request is rendered against a small fixed scene. Any
//     exception or sanitizer report there is a gap in validation. Camera requests stop
//     at MakeCameraParams (rendering needs OSMesa).
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <typeinfo>

#include <google/protobuf/stubs/logging.h>

#include "bathyray/v1/render_service.pb.h"
#include "proto/proto_conversions.h"
#include "render_server/acoustic/echo_sounder.h"
#include "render_server/acoustic/imaging_sonar.h"
#include "render_server/acoustic/multibeam.h"
#include "render_server/acoustic/scanning_sonar.h"
#include "render_server/acoustic/side_scan.h"
#include "render_server/camera/camera_params.h"
#include "render_server/scene/scene_builder.h"
#include "render_server/service/request_validation.h"
#include "proto/service_limits.h"
#include "tests/fuzz/fuzz_support.h"

namespace {

using bathyray::fuzz::Finding;

constexpr uint64_t kMaxRenderedRays = 1u << 13;

// A 21 x 21 grid, 5 m cells, centred on the NED origin, 30 m deep and sloping down to the
// east; one box on it.
std::shared_ptr<const bathyray::Scene> MakeScene() {
  std::string asc = "ncols 21\nnrows 21\nxllcenter -50\nyllcenter -50\ncellsize 5\n";
  for (int r = 0; r < 21; ++r) {
    for (int c = 0; c < 21; ++c) asc += std::to_string(-30.0 - 0.25 * c) + (c == 20 ? "\n" : " ");
  }
  bathyray::v1::SceneDescription scene;
  scene.set_name("fuzz");
  scene.mutable_terrain()->mutable_file()->set_name("fuzz.asc");
  scene.mutable_terrain()->mutable_file()->set_content(asc);
  bathyray::v1::SceneObject* box = scene.add_objects();
  box->set_id(1);
  box->mutable_mesh()->set_name("box.off");
  box->mutable_mesh()->set_content(
      "OFF\n8 6 0\n-1 -1 0\n1 -1 0\n1 1 0\n-1 1 0\n-1 -1 -1\n1 -1 -1\n1 1 -1\n-1 1 -1\n"
      "4 0 1 2 3\n4 7 6 5 4\n4 0 4 5 1\n4 1 5 6 2\n4 2 6 7 3\n4 3 7 4 0\n");
  box->mutable_pose_ned()->mutable_position_m()->set_x(10);
  box->mutable_pose_ned()->mutable_position_m()->set_z(30);
  box->mutable_pose_ned()->mutable_orientation()->set_w(1);
  const std::string error = bathyray::ValidateSceneDescription(scene);
  if (!error.empty()) Finding("the fixed scene is invalid: " + error);
  return bathyray::BuildScene(scene);
}

const bathyray::Scene& FixedScene() {
  static const std::shared_ptr<const bathyray::Scene> scene = MakeScene();
  return *scene;
}

void CheckRejection(const grpc::Status& status, std::string_view field) {
  if (status.error_code() != grpc::StatusCode::INVALID_ARGUMENT &&
      status.error_code() != grpc::StatusCode::RESOURCE_EXHAUSTED) {
    Finding("validation returned status code " + std::to_string(status.error_code()) + ": " +
            status.error_message());
  }
  bathyray::fuzz::CheckErrorMessage(status.error_message(), field);
}

// Params and, for a small ray budget, one rendered frame of a request validation accepted.
void UseAccepted(const bathyray::v1::RenderRequest& request) {
  const bathyray::RigidTransform X_WB = [&] {
    switch (request.sensor_case()) {
      case bathyray::v1::RenderRequest::kEchoSounder:
        return bathyray::ToEigen(request.echo_sounder().context().vehicle_pose_ned());
      case bathyray::v1::RenderRequest::kSideScan:
        return bathyray::ToEigen(request.side_scan().context().vehicle_pose_ned());
      case bathyray::v1::RenderRequest::kMultibeam:
        return bathyray::ToEigen(request.multibeam().context().vehicle_pose_ned());
      case bathyray::v1::RenderRequest::kFls:
        return bathyray::ToEigen(request.fls().context().vehicle_pose_ned());
      case bathyray::v1::RenderRequest::kScanningSonar:
        return bathyray::ToEigen(request.scanning_sonar().context().vehicle_pose_ned());
      default:
        return bathyray::ToEigen(request.camera().context().vehicle_pose_ned());
    }
  }();
  switch (request.sensor_case()) {
    case bathyray::v1::RenderRequest::kEchoSounder: {
      const bathyray::v1::EchoSounderRequest& r = request.echo_sounder();
      const bathyray::EchoSounderParams params = bathyray::MakeEchoSounderParams(r.spec());
      if (params.ray_count > kMaxRenderedRays) return;
      bathyray::EchoSounderScratch scratch;
      bathyray::v1::EchoSounderResult result;
      bathyray::RenderEchoSounder(FixedScene(), X_WB, params, r.context().seed(), r.context().t_s(), &scratch,
                                  &result);
      return;
    }
    case bathyray::v1::RenderRequest::kSideScan: {
      const bathyray::v1::SideScanRequest& r = request.side_scan();
      const bathyray::SideScanParams params = bathyray::MakeSideScanParams(r.spec());
      if (bathyray::SideScanRayBudget(params) > kMaxRenderedRays) return;
      bathyray::SideScanScratch scratch;
      bathyray::v1::SideScanResult result;
      bathyray::RenderSideScan(FixedScene(), X_WB, params, r.context().seed(), r.context().t_s(), &scratch,
                               &result);
      return;
    }
    case bathyray::v1::RenderRequest::kMultibeam: {
      const bathyray::v1::MultibeamRequest& r = request.multibeam();
      const bathyray::MultibeamParams params = bathyray::MakeMultibeamParams(r.spec());
      if (static_cast<uint64_t>(params.beam_count) * params.rays_per_beam > kMaxRenderedRays) return;
      bathyray::MultibeamScratch scratch;
      bathyray::v1::MultibeamResult result;
      bathyray::RenderMultibeam(FixedScene(), X_WB, params, r.context().seed(), r.context().t_s(), &scratch,
                                &result);
      return;
    }
    case bathyray::v1::RenderRequest::kFls: {
      const bathyray::v1::ImagingSonarRequest& r = request.fls();
      const bathyray::ImagingSonarParams params = bathyray::MakeImagingSonarParams(r.spec());
      if (params.beam_count * params.beams.rays_per_beam() > kMaxRenderedRays) return;
      bathyray::ImagingScratch scratch;
      bathyray::v1::ImagingSonarResult result;
      bathyray::RenderImagingSonar(FixedScene(), X_WB, params, r.context().seed(), r.context().t_s(),
                                   &scratch, &result);
      return;
    }
    case bathyray::v1::RenderRequest::kScanningSonar: {
      const bathyray::v1::ScanningSonarRequest& r = request.scanning_sonar();
      const bathyray::ScanningSonarParams params = bathyray::MakeScanningSonarParams(r.spec());
      if (params.beam.rays_per_beam() > kMaxRenderedRays) return;
      bathyray::ImagingScratch scratch;
      bathyray::v1::ScanningSonarResult result;
      bathyray::RenderScanningSonar(FixedScene(), X_WB, params, r.ping_index(), r.context().seed(),
                                    r.context().t_s(), &scratch, &result);
      return;
    }
    case bathyray::v1::RenderRequest::kCamera:
      (void)bathyray::MakeCameraParams(request.camera().spec());
      return;
    case bathyray::v1::RenderRequest::SENSOR_NOT_SET:
      return;
  }
}

}  // namespace

// protobuf logs every string field that is not UTF-8 as it refuses the message; at
// thousands of inputs a second that is only noise.
extern "C" int LLVMFuzzerInitialize(int*, char***) {
  google::protobuf::SetLogHandler(nullptr);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  bathyray::v1::RenderRequest request;
  if (!request.ParseFromArray(data, static_cast<int>(size))) return 0;
  const bathyray::ServiceLimits limits;
  grpc::Status status;
  std::string_view field;
  switch (request.sensor_case()) {
    case bathyray::v1::RenderRequest::kEchoSounder:
      field = "echo_sounder";
      status = bathyray::ValidateEchoSounderRequest(request.echo_sounder(), limits, field);
      break;
    case bathyray::v1::RenderRequest::kSideScan:
      field = "side_scan";
      status = bathyray::ValidateSideScanRequest(request.side_scan(), limits, field);
      break;
    case bathyray::v1::RenderRequest::kMultibeam:
      field = "multibeam";
      status = bathyray::ValidateMultibeamRequest(request.multibeam(), limits, field);
      break;
    case bathyray::v1::RenderRequest::kCamera:
      field = "camera";
      status = bathyray::ValidateCameraRequest(request.camera(), limits, field);
      break;
    case bathyray::v1::RenderRequest::kFls:
      field = "fls";
      status = bathyray::ValidateImagingSonarRequest(request.fls(), limits, field);
      break;
    case bathyray::v1::RenderRequest::kScanningSonar:
      field = "scanning_sonar";
      status = bathyray::ValidateScanningSonarRequest(request.scanning_sonar(), limits, field);
      break;
    case bathyray::v1::RenderRequest::SENSOR_NOT_SET:
      return 0;
  }
  if (!status.ok()) {
    CheckRejection(status, field);
    return 0;
  }
  try {
    UseAccepted(request);
  } catch (const std::exception& e) {
    Finding(std::string("an accepted request threw ") + typeid(e).name() + ": " + e.what());
  }
  return 0;
}
