// The thruster allocation (configuration) matrix B (Fossen 2011 §12.3): column i is the
// generalised force (surge, sway, heave, roll, pitch, yaw), in N and N m in the body
// frame B about O, of one newton of thrust from model.thrusters[i]:
//   B_i = [ d_i ; r_i x d_i ],
// d_i the thruster's unit direction_body and r_i its position_body_m. tau_B = B T for
// the vector of thrusts T (N); reaction torques are not part of it.
// A controller maps a desired wrench to thrusts with a (pseudo-)inverse of B, then each
// thrust to a command with ThrusterCommandForThrust (thruster.h).
//
// Thread safe; ThrusterAllocationMatrix allocates the returned matrix (call it once,
// not per step).
#pragma once

#include <span>

#include <Eigen/Core>

#include "dynamics_client/dynamics/vehicle_model.h"

namespace bathyray {

Eigen::Matrix<double, 6, Eigen::Dynamic> ThrusterAllocationMatrix(const VehicleModel& model);

// The sum over model.thrusters, each taken as affine (affine_thruster.h); rpm[i]
// commands model.thrusters[i]. Throws std::invalid_argument if rpm.size() !=
// model.thrusters.size() or an rpm is not finite.
Vector6d TotalThrusterWrench(const VehicleModel& model, std::span<const double> rpm);

}  // namespace bathyray
