// SubSim's armature-controlled DC motor (Braunl 2006 §13.7, after Dorf and Bishop):
//   L i' = V - R i - K omega,   J omega' = K i - b omega - Q_load,
// voltage V in, rotor speed omega (rad/s) out; armature current i (A). With no load its
// transfer function is omega(s) / V(s) = K / ((J s + b)(L s + R) + K^2), a second-order
// system with DC gain K / (b R + K^2).
// Pure functions; thread safe.
#pragma once

#include "dynamics_client/actuators/thruster_model.h"

namespace bathyray {

struct DcMotorRates {
  double current_a_per_s = 0.0;
  double omega_radps2 = 0.0;
};

DcMotorRates DcMotorDerivative(const DcMotorParams& motor, double current_a,
                               double omega_radps, double voltage_v, double load_torque_nm);

// The voltage holding omega (rad/s) steady against load_torque_nm:
// i = (b omega + Q) / K, V = R i + K omega. Saturated to max_voltage_v.
double DcMotorVoltageForSpeed(const DcMotorParams& motor, double omega_radps,
                              double load_torque_nm);

// The steady speed at voltage V with no load: K V / (b R + K^2), rad/s.
double DcMotorNoLoadSpeed(const DcMotorParams& motor, double voltage_v);

}  // namespace bathyray
