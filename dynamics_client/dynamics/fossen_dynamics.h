// The terms of Fossen's body-frame equation of motion (NEPTUNE eq. 2, Fossen 2011)
//   M nu' + C_RB(nu) nu + C_A(nu) nu + D(nu) nu + g(eta) = tau
// each returned as a generalised force: a 6-vector (surge, sway, heave, roll, pitch,
// yaw) in N and N m, expressed in the body frame B (FRD) about its origin O.
// nu_B = (u, v, w, p, q, r) in m/s and rad/s in B. No current: nu is relative to water.
//
// Pure functions on fixed-size Eigen types: no heap allocation, thread safe, nothing
// throws. Inputs are assumed finite (the model was validated by MakeVehicleModel).
#pragma once

#include <Eigen/Core>

#include "dynamics_client/dynamics/vehicle_model.h"
#include "proto/vehicle_state.h"

namespace bathyray {

// C(nu) nu for any symmetric 6x6 mass matrix M = [M11 M12; M21 M22] in the
// skew-symmetric form of Fossen (2011) Thm 3.2 / eq. 6.43:
//   C(nu) = [ 0, -S(M11 nu1 + M12 nu2); -S(M11 nu1 + M12 nu2), -S(M21 nu1 + M22 nu2) ].
// nu . (C(nu) nu) == 0: these forces do no work.
Vector6d CoriolisForSymmetricMass(const Matrix6d& M, const Vector6d& nu_B);

// C_RB(nu) nu from model.M_RB.
Vector6d CoriolisRigidBody(const VehicleModel& model, const Vector6d& nu_B);

// C_A(nu) nu from model.M_A (includes the Munk moment when M_A is not isotropic).
Vector6d CoriolisAddedMass(const VehicleModel& model, const Vector6d& nu_B);

// D(nu) nu = D_L nu + D_Q (|nu| nu), positive for positive velocity (it is subtracted).
// Row i uses the forward matrices when nu_B(i) >= 0 and the backward ones otherwise
// (URIS.DYN's DLf/DLb, DQf/DQb). D_Q row i contributes sum_j D_Q(i,j) |nu_j| nu_j.
Vector6d Damping(const VehicleModel& model, const Vector6d& nu_B);

// g(eta): the restoring generalised force of weight and buoyancy (Fossen 2011 eq. 4.6),
// in vector form so it holds at any attitude:
//   f_g = R_WB^T (0, 0, W),  f_b = -R_WB^T (0, 0, B)   (NED: z is down)
//   g   = -[ f_g + f_b ; r_bg x f_g + r_bb x f_b ].
// It sits on the left of the equation: a heavy vehicle has g_z = -(W - B) and sinks.
// R_WB must be a rotation matrix.
Vector6d Restoring(const VehicleModel& model, const Eigen::Matrix3d& R_WB);

// The same with the buoyancy given (the plant reduces it at the surface), N.
Vector6d Restoring(const VehicleModel& model, const Eigen::Matrix3d& R_WB, double buoyancy_n);

// C_A(nu_r) nu_r with Fossen's remus100.py simplification when
// model.hull.drop_munk_moments: the terms of C_A's pitch row in u and p and of its yaw
// row in u and v are zeroed (CA[4][0], CA[4][3], CA[5][0], CA[5][1]).
Vector6d CoriolisAddedMassRelative(const VehicleModel& model, const Vector6d& nu_r_B);

// The water-relative hydrodynamic generalised force on the left of the equation,
//   C_A(nu_r) nu_r + D(nu_r) nu_r - tau_hull(nu_r),
// with D the file's damping plus the hull's linear damping (its surge, sway and, unless
// constant_yaw_damping, yaw terms times exp(-speed_decay |v_r|)) and tau_hull the hull's axial drag, lift and
// cross-flow drag (hull.h) at water density rho.
Vector6d HydrodynamicForce(const VehicleModel& model, const Vector6d& nu_r_B,
                           double water_density_kgpm3);

// nu' (m/s^2, rad/s^2 in B) = M^-1 (tau - C(nu) nu - D(nu) nu - g(eta)), with tau_B
// the applied generalised force (thrusters, N and N m in B about O). state.q_WB is
// normalised here, so a slightly non-unit quaternion (an RK4 stage) is fine.
Vector6d BodyAcceleration(const VehicleModel& model, const VehicleState& state,
                          const Vector6d& tau_B);

}  // namespace bathyray
