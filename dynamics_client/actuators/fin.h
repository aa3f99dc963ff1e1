// A control surface: SubSim's fin lift (Braunl 2006 §13.7, after Ridley, Fontan and
// Corke 2003), L = 1/2 rho A C_L'(delta_e) v_e^2, as in Fossen's REMUS 100 rudder and
// stern planes (Fossen 2021 §8.4.2, remus100.py):
//   U_e^2   = (v_f . x_B)^2 + (v_f . l)^2        water-relative flow at the fin in the
//                                                plane of body x and the lift direction l
//   alpha_e = delta - atan2(v_f . l, v_f . x_B)  effective angle of attack (SubSim's
//                                                effective fin angle), or delta alone
//                                                with ignore_flow_incidence (Fossen's
//                                                remus100.py: Y_r = -q A C_L' delta_r)
//   C_L     = C_L' alpha_e, held at +-C_L' alpha_stall beyond the stall angle
//   F_B     = 1/2 rho A U_e^2 (C_L l - C_L' alpha_e^2 x_B)   (Fossen's fin drag X = -q A C_L' delta^2)
// with v_f = v_r + omega x r_fin the fin's water-relative velocity, in B; the wrench is
// [F; r_fin x F] about O. In reverse flow (v_f . x_B < 0) the x component is taken as 0:
// the fin then sees only the cross-flow, which it damps.
// The angle follows its command: delta' = clamp((clamp(delta_c) - delta) / T, +-rate_max),
// or delta = clamp(delta_c) at once when T = 0.
// Pure functions; thread safe.
#pragma once

#include <string>

#include <Eigen/Core>

#include "proto/vehicle_state.h"

namespace bathyray {

struct FinModel {
  std::string name;
  Eigen::Vector3d position_body_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d lift_direction_body = Eigen::Vector3d::UnitY();
  double area_m2 = 0.0;
  double lift_slope_per_rad = 0.0;
  double stall_angle_rad = 0.0;  // 0 = no stall
  double max_angle_rad = 0.0;
  double max_rate_radps = 0.0;   // 0 = unlimited
  double time_constant_s = 0.0;  // 0 = instant
  bool ignore_flow_incidence = false;
};

// C_L(alpha) with the stall limit.
double FinLiftCoefficient(const FinModel& fin, double alpha_rad);

// The fin's wrench (N, N m, in B about O) at angle delta_rad for the body's
// water-relative velocity nu_r_B.
Vector6d FinWrench(const FinModel& fin, double delta_rad, const Vector6d& nu_r_B,
                   double water_density_kgpm3);

// The commanded angle clamped to max_angle_rad.
double SaturateFinAngle(const FinModel& fin, double commanded_rad);

// delta' for a fin with time_constant_s > 0 (the command already saturated).
double FinAngleRate(const FinModel& fin, double delta_rad, double commanded_rad);

}  // namespace bathyray
