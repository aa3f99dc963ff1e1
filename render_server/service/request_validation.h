// Validation of render requests at the service boundary. Each function returns OK or
// INVALID_ARGUMENT / RESOURCE_EXHAUSTED with the offending field (path relative to the
// request message, prefixed by `field`) and its value.
#pragma once

#include <string_view>

#include <grpcpp/support/status.h>

#include "bathyray/v1/camera.pb.h"
#include "bathyray/v1/echo_sounder.pb.h"
#include "bathyray/v1/imaging_sonar.pb.h"
#include "bathyray/v1/multibeam.pb.h"
#include "bathyray/v1/side_scan.pb.h"
#include "proto/service_limits.h"

namespace bathyray {

grpc::Status ValidateFrameContext(const v1::FrameContext& context, std::string_view field);

grpc::Status ValidateEchoSounderSpec(const v1::EchoSounderSpec& spec, const ServiceLimits& limits,
                                     std::string_view field);

grpc::Status ValidateEchoSounderRequest(const v1::EchoSounderRequest& request,
                                        const ServiceLimits& limits, std::string_view field);

grpc::Status ValidateSideScanRequest(const v1::SideScanRequest& request, const ServiceLimits& limits,
                                     std::string_view field);

grpc::Status ValidateMultibeamRequest(const v1::MultibeamRequest& request,
                                      const ServiceLimits& limits, std::string_view field);

// Imaging sonars: beams, bins, beams x bins (max_image_cells) and rays beyond the limits
// are RESOURCE_EXHAUSTED; every other bad field INVALID_ARGUMENT.
grpc::Status ValidateImagingSonarRequest(const v1::ImagingSonarRequest& request,
                                         const ServiceLimits& limits, std::string_view field);
grpc::Status ValidateScanningSonarRequest(const v1::ScanningSonarRequest& request,
                                          const ServiceLimits& limits, std::string_view field);

// Camera: pixel count beyond limits.max_camera_pixels or far_m beyond limits.max_range_m
// is RESOURCE_EXHAUSTED; every other bad field INVALID_ARGUMENT.
grpc::Status ValidateCameraRequest(const v1::CameraRequest& request, const ServiceLimits& limits,
                                   std::string_view field);

}  // namespace bathyray
