// Any thruster of a vehicle, whatever its model (thruster_model.h): the number and
// meaning of its internal states, their derivatives, its thrust and torque, the
// saturation of its command, and the steady-state map between command and thrust and
// its inverse (what a controller uses after ThrusterAllocationMatrix).
//
// Internal states, in this order (ThrusterStateSize values, integrated by the plant):
//   DC motor driven:      motor current i (A), motor speed omega (rad/s) [, v_p (m/s)
//                         for model 3]
//   dynamic model 1:      omega (rad/s)
//   axial flow model 2:   omega (rad/s), v_p (m/s)
//   axial flow model 3:   [n (rpm) if speed_time_constant_s > 0,] v_p (m/s)
//   affine / bilinear / lookup table: n (rpm) if speed_time_constant_s > 0, else none
// The speed lag is n' = (n_c - n) / T_n (Fossen's propeller time constant).
//
// Pure functions; thread safe; no heap allocation.
#pragma once

#include <string_view>

#include "dynamics_client/actuators/thruster_model.h"

namespace bathyray {

inline constexpr int kMaxThrusterStates = 3;

struct ThrusterOutput {
  double thrust_n = 0.0;        // along direction_body
  double torque_nm = 0.0;       // about torque_axis_body
  double rpm = 0.0;             // propeller speed
  double axial_flow_mps = 0.0;  // v_p (axial flow models), else 0
  double motor_current_a = 0.0; // DC motor, else 0
};

int ThrusterStateSize(const ThrusterModel& thruster);

// "rpm", "V" or "N m": the unit of the thruster's command.
std::string_view ThrusterCommandUnit(const ThrusterModel& thruster);

// The command clamped to the thruster's limit (max_rpm, max_voltage_v, max_torque_nm).
double SaturateThrusterCommand(const ThrusterModel& thruster, double command);

// Thrust and torque at the states x (ThrusterStateSize values) under a saturated
// command, with axial_speed_mps the water-relative speed of the thruster along its
// direction (bilinear model) and the water density (axial flow models). Writes the
// states' derivatives to x_dot when it is not null.
ThrusterOutput EvaluateThruster(const ThrusterModel& thruster, const double* x,
                                double command, double axial_speed_mps,
                                double water_density_kgpm3, double* x_dot);

// The thrust (N) once every internal state has settled under a constant command at a
// constant axial speed.
double SteadyStateThrust(const ThrusterModel& thruster, double command,
                         double axial_speed_mps, double water_density_kgpm3);

// The inverse of SteadyStateThrust: the command (in ThrusterCommandUnit) whose steady
// state gives thrust_n, saturated to the thruster's limit (so an unreachable thrust
// gives the limit).
double ThrusterCommandForThrust(const ThrusterModel& thruster, double thrust_n,
                                double axial_speed_mps, double water_density_kgpm3);

}  // namespace bathyray
