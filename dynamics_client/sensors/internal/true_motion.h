// The true motion of one vehicle at one instant: what the runner hands to every
// internal sensor. Sensors add their mount, range, resolution and error model to it.
//
// Frames: W local NED (x north, y east, z down), B body FRD. Generalised 6-vectors are
// ordered (surge, sway, heave, roll, pitch, yaw) as in Fossen.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "proto/vehicle_state.h"

namespace bathyray {

struct TrueMotion {
  // Simulation time, seconds; non-decreasing from one sample of a sensor to the next.
  double t_s = 0.0;
  // Position of the body origin O in W, metres.
  Eigen::Vector3d p_WB_W_m = Eigen::Vector3d::Zero();
  // R_WB (maps B vectors into W), unit.
  Eigen::Quaterniond q_WB = Eigen::Quaterniond::Identity();
  // nu_B = (u, v, w, p, q, r): velocity of O relative to W (over ground) and angular
  // velocity of B, both expressed in B; m/s, rad/s.
  Vector6d nu_B = Vector6d::Zero();
  // Time derivative of the components of nu_B (as the dynamics integrate it,
  // M nu' = tau - C nu - D nu - g): m/s^2, rad/s^2. The inertial acceleration of O
  // in B is nu_dot_B.head<3>() + w x v.
  Vector6d nu_dot_B = Vector6d::Zero();
  // Ocean current at the vehicle, expressed in W, m/s.
  Eigen::Vector3d current_W_mps = Eigen::Vector3d::Zero();
  double water_density_kgpm3 = 1025.0;
  // Gravitational acceleration, m/s^2, pointing down (+z of W).
  double gravity_mps2 = 9.81;
};

}  // namespace bathyray
