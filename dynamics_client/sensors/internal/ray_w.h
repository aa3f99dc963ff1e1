// A ray an internal sensor needs traced by the render server (a DVL beam, a contact
// probe), in the world frame, and how to ask for it: one echo-sounder request per ray,
// the "vehicle" pose being the ray's own frame R (origin at the ray origin, +x along
// the ray, the echo-sounder boresight) and the mount identity. The runner hands the
// first-return range back, std::nullopt when the frame has no return (has_return false).
#pragma once

#include <Eigen/Core>

#include "bathyray/v1/echo_sounder.pb.h"
#include "bathyray/v1/geometry.pb.h"
#include "proto/frames.h"

namespace bathyray {

struct Ray_W {
  // Ray origin in W (NED), metres.
  Eigen::Vector3d origin_W_m = Eigen::Vector3d::Zero();
  // Unit direction in W.
  Eigen::Vector3d direction_W = Eigen::Vector3d::UnitZ();
  // Longest range of interest, metres, > 0.
  double max_range_m = 1.0;
  // Half-angle of the cone to trace about the direction, rad, in (0, pi/2).
  double cone_half_angle_rad = 0.01;
};

// X_WR: origin at the ray origin, +x along the ray. Its y axis is chosen
// perpendicular to the ray and to W's z (or W's x when the ray is vertical); the
// echo-sounder cone is symmetric, so the roll about the ray does not matter.
RigidTransform RayFrame_W(const Ray_W& ray);

// The echo-sounder request that traces `ray`: spec (identity mount, cone, max range,
// bin size max_range / 256, ray count left to the server) and the pose to send as the
// frame's vehicle_pose_ned (X_WR). The caller sets scene id, seed and time.
void MakeEchoSounderRayRequest(const Ray_W& ray, v1::EchoSounderSpec* spec,
                               v1::Pose* vehicle_pose_ned);

}  // namespace bathyray
