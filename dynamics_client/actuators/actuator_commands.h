// What a controller (or an open-loop script) commands a vehicle's actuators to do over
// one plant step (zero-order hold). One value per thruster and per fin, in the order of
// VehicleModel::thrusters and VehicleModel::fins.
//
// Units: thruster[i] is in ThrusterCommandUnit(model.thrusters[i]): rpm for affine,
// bilinear, lookup-table and model-3 thrusters, V for a DC-motor-driven thruster or a
// model-2 thruster, N m (motor torque) for dynamic model 1. fin_angle_rad[i] is the
// commanded deflection, rad (clamped to the fin's max_angle_rad). body_velocity_B is
// used only by a kinematic_only vehicle: the commanded nu_B = (u, v, w, p, q, r) in
// m/s and rad/s, body frame FRD.
#pragma once

#include <vector>

#include "proto/vehicle_state.h"

namespace bathyray {

struct ActuatorCommands {
  std::vector<double> thruster;
  std::vector<double> fin_angle_rad;
  Vector6d body_velocity_B = Vector6d::Zero();
};

}  // namespace bathyray
