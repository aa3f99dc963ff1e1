// The per-run state of one vehicle: its pose in the world and its body velocity.
//
// Frames: W is local NED (x north, y east, z down), B is the body frame FRD with origin
// O (the reference point of the vehicle file). Generalised 6-vectors are ordered
// (surge, sway, heave, roll, pitch, yaw) as in Fossen.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace bathyray {

using Vector6d = Eigen::Matrix<double, 6, 1>;

struct VehicleState {
  // Position of O measured from the origin of W, expressed in W, metres.
  Eigen::Vector3d p_WB_W_m = Eigen::Vector3d::Zero();
  // Orientation R_WB (maps vectors in B to vectors in W); kept unit by the integrator.
  Eigen::Quaterniond q_WB = Eigen::Quaterniond::Identity();
  // nu = (u, v, w, p, q, r): velocity of O relative to W and angular velocity of B,
  // both expressed in B; m/s and rad/s.
  Vector6d nu_B = Vector6d::Zero();
};

}  // namespace bathyray
