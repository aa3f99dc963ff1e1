// Rigid-body kinematics of a sensor frame S mounted at X_BS on the body: its pose in
// W and its velocity, from the vehicle's true motion. With r = p_BS_B,
//   p_WS_W = p_WB_W + R_WB r,   R_WS = R_WB R_BS,
//   v_S (over ground, in B) = v_B + w_B x r   (rigid-body velocity transfer),
// expressed in S by R_BS^T. Pure functions, no allocation.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "dynamics_client/sensors/internal/true_motion.h"
#include "proto/frames.h"

namespace bathyray {

struct MountedMotion {
  Eigen::Matrix3d R_WS = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_WS_W_m = Eigen::Vector3d::Zero();
  // Velocity of S's origin relative to W (over ground), expressed in S, m/s.
  Eigen::Vector3d v_WS_S_mps = Eigen::Vector3d::Zero();
  // Velocity of S's origin relative to the water, expressed in S, m/s.
  Eigen::Vector3d v_rel_S_mps = Eigen::Vector3d::Zero();
};

inline MountedMotion ComputeMountedMotion(const TrueMotion& motion, const RigidTransform& X_BS) {
  const Eigen::Matrix3d R_WB = motion.q_WB.toRotationMatrix();
  const Eigen::Matrix3d R_BS = X_BS.linear();
  const Eigen::Vector3d r_B = X_BS.translation();
  const Eigen::Vector3d v_B = motion.nu_B.head<3>();
  const Eigen::Vector3d w_B = motion.nu_B.tail<3>();
  MountedMotion out;
  out.R_WS = R_WB * R_BS;
  out.p_WS_W_m = motion.p_WB_W_m + R_WB * r_B;
  const Eigen::Vector3d v_WS_B = v_B + w_B.cross(r_B);
  out.v_WS_S_mps = R_BS.transpose() * v_WS_B;
  out.v_rel_S_mps = R_BS.transpose() * (v_WS_B - R_WB.transpose() * motion.current_W_mps);
  return out;
}

}  // namespace bathyray
