// Helpers shared by the internal-sensor tests: a TrueMotion at a given attitude.
#pragma once

#include <cmath>
#include <numbers>

#include "dynamics_client/sensors/internal/true_motion.h"
#include "proto/frames.h"

namespace bathyray::testing_internal {

inline constexpr double kDeg = std::numbers::pi / 180.0;

inline TrueMotion MotionAt(double t_s, const Eigen::Vector3d& p_WB_W_m, double roll_rad = 0.0,
                           double pitch_rad = 0.0, double yaw_rad = 0.0) {
  TrueMotion motion;
  motion.t_s = t_s;
  motion.p_WB_W_m = p_WB_W_m;
  motion.q_WB = QuaternionFromRollPitchYaw({roll_rad, pitch_rad, yaw_rad});
  return motion;
}

}  // namespace bathyray::testing_internal
