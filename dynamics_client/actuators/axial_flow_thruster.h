// NEPTUNE's dynamic thruster models 2 and 3 (eqs. 6-10; Healey, Rock, Cody, Miles and
// Brown 1995): blade-element lift and drag at 0.7 r from the propeller speed omega
// (rad/s) and the axial flow speed v_p (m/s) at the propeller:
//   v_t = 0.7 r omega,  theta = atan2(v_p, v_t),  alpha = p - theta,           (8)
//   V^2 = v_p^2 + v_t^2,
//   L = 1/2 rho a V^2 C_Lmax sin(2 alpha),  D = 1/2 rho a V^2 C_Dmax (1 - cos 2 alpha), (9)
//   T = L cos(theta) - D sin(theta),  Q = 0.7 r (L sin(theta) + D cos(theta)),  (10)
//   v_p' = gamma T - gamma delta v_p |v_p|,                                      (7)
//   omega' = k1 omega + k2 V_m - k_a Q             (6, model 2; model 3 servos omega).
// Eq. 10's torque in the seed reads "0.7 r L sin(theta) - D cos(theta)"; Healey et al.
// have Q = 0.7 r (L sin theta + D cos theta) (both lift and drag resist the motor),
// used here. For omega < 0 the forces are mirrored, (T, Q)(-omega, -v_p) =
// -(T, Q)(omega, v_p), so a reversed propeller pushes back.
// Pure functions; thread safe.
#pragma once

#include "dynamics_client/actuators/thruster_model.h"

namespace bathyray {

struct BladeForces {
  double thrust_n = 0.0;
  double torque_nm = 0.0;
};

BladeForces AxialFlowBladeForces(const AxialFlowParams& params, double omega_radps,
                                 double axial_flow_mps, double water_density_kgpm3);

// Eq. 7.
double AxialFlowDot(const AxialFlowParams& params, double thrust_n, double axial_flow_mps);

// Eq. 6 (model 2).
double AxialFlowOmegaDot(const AxialFlowParams& params, double omega_radps, double voltage_v,
                         double torque_nm);

// The steady state (eq. 7 at rest: T = delta v_p |v_p|) for a thrust: v_p and the speed
// omega >= 0 (rad/s) with T(omega, v_p) = thrust_n, found by bisection on
// [0, omega_max_radps]; returns false when no speed in that range reaches the thrust.
bool AxialFlowSteadyStateForThrust(const AxialFlowParams& params, double thrust_n,
                                   double water_density_kgpm3, double omega_max_radps,
                                   double* omega_radps, double* axial_flow_mps);

// The steady state for a constant propeller speed: v_p with
// gamma T(omega, v_p) = gamma delta v_p |v_p| (bisection), and its thrust.
double AxialFlowSteadyThrustAtOmega(const AxialFlowParams& params, double omega_radps,
                                    double water_density_kgpm3, double* axial_flow_mps);

}  // namespace bathyray
