// OpenCV plumb-bob distortion applied after rendering. The distorted output pixel p_d
// shows what the ideal pinhole camera sees at p_u = undistort(p_d) (cv::undistortPoints,
// iterated to convergence), so a point that cv::projectPoints puts at p_d appears at p_d.
// The pinhole view is rendered large enough to hold every p_u (barrel distortion pulls
// in scene from outside the undistorted frame), at most kMaxDistortionEnlargement times
// the image per axis; beyond that the edge pixels repeat.
//
// Thread safety: a plan is immutable; MakeDistortionPlan is pure. Throws
// std::invalid_argument when the distortion folds the image (no inverse).
#pragma once

#include <opencv2/core.hpp>

#include "render_server/camera/camera_params.h"
#include "render_server/camera/camera_projection.h"

namespace bathyray {

inline constexpr double kMaxDistortionEnlargement = 2.0;

struct DistortionPlan {
  DistortionCoefficients coefficients;
  CameraIntrinsics output;  // the camera's own
  CameraIntrinsics render;  // the enlarged pinhole view to render
  cv::Mat map_x, map_y;     // CV_32F, output size: source pixel in the render view
};

DistortionPlan MakeDistortionPlan(const CameraIntrinsics& k, const DistortionCoefficients& d);

// Same intrinsics and coefficients as the plan was made for.
bool PlanMatches(const DistortionPlan& plan, const CameraIntrinsics& k,
                 const DistortionCoefficients& d);

}  // namespace bathyray
