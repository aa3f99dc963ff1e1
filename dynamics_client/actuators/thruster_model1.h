// NEPTUNE's dynamic thruster model 1 (eq. 5; Yoerger, Cooke and Slotine 1991): the
// propeller speed omega (rad/s) is driven by the motor torque Q (N m):
//   omega' = beta Q - alpha omega |omega|,   T = C_T |n| n  (n = 60 omega / 2 pi rpm).
// Steady state: omega |omega| = beta Q / alpha. For a step Q > 0 from rest the exact
// solution is omega(t) = omega_ss tanh(t / tau), omega_ss = sqrt(beta Q / alpha),
// tau = 1 / sqrt(alpha beta Q).
// Pure functions; thread safe.
#pragma once

#include "dynamics_client/actuators/thruster_model.h"

namespace bathyray {

double Model1OmegaDot(const ThrusterModel& thruster, double omega_radps, double torque_nm);

// The steady-state speed for a constant torque, rad/s.
double Model1SteadyOmega(const ThrusterModel& thruster, double torque_nm);

// The torque whose steady state gives thrust_n (via the affine inverse), saturated to
// max_torque_nm.
double Model1TorqueForThrust(const ThrusterModel& thruster, double thrust_n);

}  // namespace bathyray
