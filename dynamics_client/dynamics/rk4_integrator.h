// Fixed-step classical Runge-Kutta (RK4) integration of one vehicle's 13-dim state
// (p_WB_W, the quaternion coefficients of q_WB, nu_B) under Fossen's dynamics:
//   p_WB_W' = R_WB nu_lin,   q_WB' = 1/2 q_WB (x) (0, nu_ang),   nu_B' = BodyAcceleration.
// Frames: W local NED, B body FRD (see vehicle_state.h). Units: SI, dt in seconds.
//
// No heap allocation; thread safe for distinct states (the model is only read).
#pragma once

#include "dynamics_client/dynamics/vehicle_model.h"
#include "proto/vehicle_state.h"

namespace bathyray {

// Advances *state by dt_s. tau_B (N and N m in B about O) is held constant over the
// step (zero-order hold). The quaternion is renormalised after the step.
// Throws std::invalid_argument if state is null or dt_s is not finite and > 0, and
// std::runtime_error (leaving *state unchanged) if the step produces a non-finite
// state, e.g. a dt far beyond the model's stability limit or a non-finite tau.
void StepRk4(const VehicleModel& model, const Vector6d& tau_B, double dt_s,
             VehicleState* state);

}  // namespace bathyray
