// A slender hull of revolution along body x (length L, diameter D, centred at O), as
// Fossen models REMUS 100 (Handbook of Marine Craft Hydrodynamics and Motion Control,
// 2nd ed. 2021, §8.4.2; his Python Vehicle Simulator's remus100.py and gnc.py):
//   - spheroid mass properties: a = L/2, b = D/2, m = 4/3 pi rho a b^2 (neutral),
//     I_x = 2/5 m b^2, I_y = I_z = 1/5 m (a^2 + b^2) about the CG; added mass from
//     Lamb's k-factors: e = sqrt(1 - (b/a)^2),
//       alpha_0 = 2 (1 - e^2) / e^3 (1/2 ln((1+e)/(1-e)) - e),
//       beta_0  = 1/e^2 - (1 - e^2) / (2 e^3) ln((1+e)/(1-e)),
//       k1 = alpha_0 / (2 - alpha_0), k2 = beta_0 / (2 - beta_0),
//       k' = e^4 (beta_0 - alpha_0) / ((2 - e^2)(2 e^2 - (2 - e^2)(beta_0 - alpha_0))),
//     M_A = diag(m k1, m k2, m k2, r44 I_x, k' I_y, k' I_y);
//   - axial drag and hull lift (Beard and McLain 2012, Fossen's forceLiftDrag) on
//     S = lift_area_ratio L D with CD_0 = C_d pi b^2 / S, AR = D^2 / S,
//     C_L = pi AR / (1 + sqrt(1 + (AR/2)^2)) alpha, C_D = CD_0 + C_L^2 / (pi e_O AR),
//     alpha = atan2(w_r, u_r), rotated from flow to body axes;
//   - cross-flow drag by strip theory (Fossen's crossFlowDrag, 21 stations x_k = -L/2 +
//     k L/20 of width L/20, Hoerner's 2D coefficient at B/(2T) = 1/2 for a circle):
//       Y = -sum 1/2 rho D C_d2D |v + x r|(v + x r) dx,   N = sum x Y_k,
//     and, the hull being axisymmetric, the same in heave and pitch with w - x q
//     (Fossen's python model has sway/yaw only; his MSS toolbox adds heave/pitch).
// Pure functions; thread safe.
#pragma once

#include <Eigen/Core>

#include "proto/vehicle_state.h"

namespace bathyray {

struct HullModel {
  double length_m = 0.0;
  double diameter_m = 0.0;
  double axial_drag_coefficient = 0.0;  // 0 = no axial drag or lift
  double lift_area_ratio = 0.0;
  double oswald_efficiency = 0.0;
  bool cross_flow_drag = false;
  // Hoerner's C_d2D for this hull (HoernerCrossFlowCoefficient(D, D)), set with it.
  double cross_flow_coefficient = 0.0;
  // Low-speed linear damping (diagonal) and its decay with speed on surge, sway and,
  // unless constant_yaw_damping, yaw.
  Vector6d linear_damping_diagonal = Vector6d::Zero();
  double speed_decay_s_per_m = 0.0;
  bool constant_yaw_damping = false;
  // Fossen's remus100.py zeroes the Munk moments of C_A (only linear damping balances
  // them there); true reproduces his model.
  bool drop_munk_moments = false;
};

struct SpheroidMassProperties {
  double mass_kg = 0.0;
  Eigen::Vector3d inertia_cg_kgm2 = Eigen::Vector3d::Zero();  // diagonal about the CG
  Vector6d added_mass_diagonal = Vector6d::Zero();
};

SpheroidMassProperties ComputeSpheroidMassProperties(double length_m, double diameter_m,
                                                     double density_kgpm3,
                                                     double roll_added_inertia_ratio);

// Hoerner's 2D cross-flow drag coefficient against B / (2 T) (Fossen's digitised
// curve, linear interpolation, clamped).
double HoernerCrossFlowCoefficient(double beam_m, double draft_m);

// tau_crossflow (N, N m in B) for the water-relative velocity nu_r_B.
Vector6d HullCrossFlowDrag(const HullModel& hull, const Vector6d& nu_r_B,
                           double water_density_kgpm3);

// tau_liftdrag (N in B): surge and heave.
Vector6d HullLiftDrag(const HullModel& hull, const Vector6d& nu_r_B, double water_density_kgpm3);

}  // namespace bathyray
