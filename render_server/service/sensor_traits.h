// The sensor kinds the service renders, as one table of traits. Each kind names its
// request and result messages, its name (the RenderRequest / RenderResult oneof field,
// which is also the metrics label and, on a stream, the prefix of its errors' fields),
// its unary rpc, its validation (request_validation.h), its per-thread scratch, how one
// frame is rendered and how many rays that traced. RenderServiceImpl serves every kind
// through one path (render_service.cpp); its memory comes from RequestMemoryBytes
// (request_memory.h), overloaded on Request.
//
// Thread safety: the traits are stateless; Render may run concurrently, each thread with
// its own Scratch.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include <grpcpp/support/status.h>

#include "bathyray/v1/render_service.pb.h"
#include "proto/frames.h"
#include "proto/service_limits.h"
#include "render_server/acoustic/echo_sounder.h"
#include "render_server/acoustic/imaging_sonar.h"
#include "render_server/acoustic/multibeam.h"
#include "render_server/acoustic/scanning_sonar.h"
#include "render_server/acoustic/side_scan.h"
#include "render_server/camera/camera_context_pool.h"
#include "render_server/camera/camera_frame.h"
#include "render_server/scene/scene.h"
#include "render_server/service/request_validation.h"

namespace bathyray {

// "field.rest", or "rest" when field is empty (a unary request's own fields).
std::string FieldPath(std::string_view field, std::string_view rest);

// What every frame is rendered from besides its spec: the found scene, the request's
// FrameContext, and the service's GL contexts (used by the camera only).
struct SensorFrame {
  const Scene& scene;
  // The vehicle body B in the world W (NED), from FrameContext.vehicle_pose_ned.
  RigidTransform X_WB;
  uint64_t seed = 0;
  double t_s = 0.0;
  CameraContextPool& cameras;
  // The request's path ("" unary, "camera" etc. on a stream), for error messages.
  std::string_view field;
};

// Each kind's Render takes a valid request (Validate OK) and returns OK, or an error
// status for what only rendering finds out; it throws RenderStopped when the frame's stop
// condition fires (render_stop.h) and std::runtime_error on internal failures.

struct EchoSounderSensor {
  using Request = v1::EchoSounderRequest;
  using Result = v1::EchoSounderResult;
  using Scratch = EchoSounderScratch;
  static constexpr v1::RenderRequest::SensorCase kCase = v1::RenderRequest::kEchoSounder;
  static constexpr std::string_view kName = "echo_sounder";
  static constexpr const char* kRpc = "RenderEchoSounder";

  static const Request& Of(const v1::RenderRequest& request) { return request.echo_sounder(); }
  static const Result& Of(const v1::RenderResult& result) { return result.echo_sounder(); }
  static Result* MutableOf(v1::RenderResult* result) { return result->mutable_echo_sounder(); }
  static grpc::Status Validate(const Request& request, const ServiceLimits& limits,
                               std::string_view field) {
    return ValidateEchoSounderRequest(request, limits, field);
  }
  static grpc::Status Render(const SensorFrame& frame, const Request& request, Scratch* scratch,
                             Result* result);
  static uint64_t RaysTraced(const Result& result) { return result.rays_traced(); }
};

struct SideScanSensor {
  using Request = v1::SideScanRequest;
  using Result = v1::SideScanResult;
  using Scratch = SideScanScratch;
  static constexpr v1::RenderRequest::SensorCase kCase = v1::RenderRequest::kSideScan;
  static constexpr std::string_view kName = "side_scan";
  static constexpr const char* kRpc = "RenderSideScan";

  static const Request& Of(const v1::RenderRequest& request) { return request.side_scan(); }
  static const Result& Of(const v1::RenderResult& result) { return result.side_scan(); }
  static Result* MutableOf(v1::RenderResult* result) { return result->mutable_side_scan(); }
  static grpc::Status Validate(const Request& request, const ServiceLimits& limits,
                               std::string_view field) {
    return ValidateSideScanRequest(request, limits, field);
  }
  static grpc::Status Render(const SensorFrame& frame, const Request& request, Scratch* scratch,
                             Result* result);
  static uint64_t RaysTraced(const Result& result) { return result.rays_traced(); }
};

struct MultibeamSensor {
  using Request = v1::MultibeamRequest;
  using Result = v1::MultibeamResult;
  using Scratch = MultibeamScratch;
  static constexpr v1::RenderRequest::SensorCase kCase = v1::RenderRequest::kMultibeam;
  static constexpr std::string_view kName = "multibeam";
  static constexpr const char* kRpc = "RenderMultibeam";

  static const Request& Of(const v1::RenderRequest& request) { return request.multibeam(); }
  static const Result& Of(const v1::RenderResult& result) { return result.multibeam(); }
  static Result* MutableOf(v1::RenderResult* result) { return result->mutable_multibeam(); }
  static grpc::Status Validate(const Request& request, const ServiceLimits& limits,
                               std::string_view field) {
    return ValidateMultibeamRequest(request, limits, field);
  }
  static grpc::Status Render(const SensorFrame& frame, const Request& request, Scratch* scratch,
                             Result* result);
  static uint64_t RaysTraced(const Result& result) { return result.rays_traced(); }
};

struct FlsSensor {
  using Request = v1::ImagingSonarRequest;
  using Result = v1::ImagingSonarResult;
  using Scratch = ImagingScratch;
  static constexpr v1::RenderRequest::SensorCase kCase = v1::RenderRequest::kFls;
  static constexpr std::string_view kName = "fls";
  static constexpr const char* kRpc = "RenderFls";

  static const Request& Of(const v1::RenderRequest& request) { return request.fls(); }
  static const Result& Of(const v1::RenderResult& result) { return result.fls(); }
  static Result* MutableOf(v1::RenderResult* result) { return result->mutable_fls(); }
  static grpc::Status Validate(const Request& request, const ServiceLimits& limits,
                               std::string_view field) {
    return ValidateImagingSonarRequest(request, limits, field);
  }
  static grpc::Status Render(const SensorFrame& frame, const Request& request, Scratch* scratch,
                             Result* result);
  static uint64_t RaysTraced(const Result& result) { return result.rays_traced(); }
};

// One ping of an MSIS or profiler head (the request's ping_index sets the head angle).
struct ScanningSonarSensor {
  using Request = v1::ScanningSonarRequest;
  using Result = v1::ScanningSonarResult;
  using Scratch = ImagingScratch;
  static constexpr v1::RenderRequest::SensorCase kCase = v1::RenderRequest::kScanningSonar;
  static constexpr std::string_view kName = "scanning_sonar";
  static constexpr const char* kRpc = "RenderScanningSonar";

  static const Request& Of(const v1::RenderRequest& request) { return request.scanning_sonar(); }
  static const Result& Of(const v1::RenderResult& result) { return result.scanning_sonar(); }
  static Result* MutableOf(v1::RenderResult* result) { return result->mutable_scanning_sonar(); }
  static grpc::Status Validate(const Request& request, const ServiceLimits& limits,
                               std::string_view field) {
    return ValidateScanningSonarRequest(request, limits, field);
  }
  static grpc::Status Render(const SensorFrame& frame, const Request& request, Scratch* scratch,
                             Result* result);
  static uint64_t RaysTraced(const Result& result) { return result.rays_traced(); }
};

// A frame is drawn in one pass: the stop condition is checked once, before it.
// Lens distortion coefficients that fold the image are INVALID_ARGUMENT naming
// spec.distortion (only building the distortion plan finds them).
struct CameraSensor {
  using Request = v1::CameraRequest;
  using Result = v1::CameraResult;
  using Scratch = CameraFrameScratch;
  static constexpr v1::RenderRequest::SensorCase kCase = v1::RenderRequest::kCamera;
  static constexpr std::string_view kName = "camera";
  static constexpr const char* kRpc = "RenderCamera";

  static const Request& Of(const v1::RenderRequest& request) { return request.camera(); }
  static const Result& Of(const v1::RenderResult& result) { return result.camera(); }
  static Result* MutableOf(v1::RenderResult* result) { return result->mutable_camera(); }
  static grpc::Status Validate(const Request& request, const ServiceLimits& limits,
                               std::string_view field) {
    return ValidateCameraRequest(request, limits, field);
  }
  static grpc::Status Render(const SensorFrame& frame, const Request& request, Scratch* scratch,
                             Result* result);
  // Camera frames trace no rays (ServerMetrics' rays_total counts them as 0).
  static uint64_t RaysTraced(const Result&) { return 0; }
};

// The table: calls f(Sensor{}) for the kind whose kCase is sensor and returns true, or
// returns false when sensor is SENSOR_NOT_SET.
template <typename F>
bool VisitSensor(v1::RenderRequest::SensorCase sensor, F&& f) {
  const auto visit = [&](auto kind) {
    if (sensor != decltype(kind)::kCase) return false;
    f(kind);
    return true;
  };
  return visit(EchoSounderSensor{}) || visit(SideScanSensor{}) || visit(MultibeamSensor{}) ||
         visit(CameraSensor{}) || visit(FlsSensor{}) || visit(ScanningSonarSensor{});
}

}  // namespace bathyray
