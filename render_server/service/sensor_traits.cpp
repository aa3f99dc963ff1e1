#include "render_server/service/sensor_traits.h"

#include <stdexcept>

#include "render_server/acoustic/render_stop.h"
#include "render_server/camera/camera_params.h"

namespace bathyray {

std::string FieldPath(std::string_view field, std::string_view rest) {
  std::string out(field);
  if (!out.empty()) out += '.';
  out += rest;
  return out;
}

namespace {

// An acoustic ping: its parameters from the spec, then the sensor's render.
template <typename Spec, typename Params, typename Scratch, typename Result>
grpc::Status RenderPing(Params (*make_params)(const Spec&),
                        void (*render)(const Scene&, const RigidTransform&, const Params&, uint64_t,
                                       double, Scratch*, Result*),
                        const SensorFrame& frame, const Spec& spec, Scratch* scratch,
                        Result* result) {
  render(frame.scene, frame.X_WB, make_params(spec), frame.seed, frame.t_s, scratch, result);
  return grpc::Status::OK;
}

}  // namespace

grpc::Status EchoSounderSensor::Render(const SensorFrame& frame, const Request& request,
                                       Scratch* scratch, Result* result) {
  return RenderPing(MakeEchoSounderParams, RenderEchoSounder, frame, request.spec(), scratch,
                    result);
}

grpc::Status SideScanSensor::Render(const SensorFrame& frame, const Request& request,
                                    Scratch* scratch, Result* result) {
  return RenderPing(MakeSideScanParams, RenderSideScan, frame, request.spec(), scratch, result);
}

grpc::Status MultibeamSensor::Render(const SensorFrame& frame, const Request& request,
                                     Scratch* scratch, Result* result) {
  return RenderPing(MakeMultibeamParams, RenderMultibeam, frame, request.spec(), scratch, result);
}

grpc::Status FlsSensor::Render(const SensorFrame& frame, const Request& request,
                               Scratch* scratch, Result* result) {
  return RenderPing(MakeImagingSonarParams, RenderImagingSonar, frame, request.spec(), scratch,
                    result);
}

grpc::Status ScanningSonarSensor::Render(const SensorFrame& frame, const Request& request,
                                         Scratch* scratch, Result* result) {
  RenderScanningSonar(frame.scene, frame.X_WB, MakeScanningSonarParams(request.spec()),
                      request.ping_index(), frame.seed, frame.t_s, scratch, result);
  return grpc::Status::OK;
}

grpc::Status CameraSensor::Render(const SensorFrame& frame, const Request& request,
                                  Scratch* scratch, Result* result) {
  try {
    CheckRenderStop();
    RenderCameraFrame(frame.cameras, frame.scene, frame.X_WB, MakeCameraParams(request.spec()),
                      frame.seed, frame.t_s, scratch, result);
  } catch (const std::invalid_argument& e) {
    // Only the lens distortion plan throws this: coefficients that fold the image.
    return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT,
                        FieldPath(frame.field, std::string("spec.distortion: ") + e.what()));
  }
  return grpc::Status::OK;
}

}  // namespace bathyray
