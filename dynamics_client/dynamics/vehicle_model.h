// The immutable model of one vehicle: Fossen's M, D and g(eta) parameters, its
// thrusters (any model of thruster_model.h), fins and hull, built once from a validated VehicleSpec and shared read-only by
// every run (thread safe to read concurrently).
//
// Frames and units: everything is expressed in the body frame B (FRD) about its origin
// O, SI units. Generalised 6-vectors and 6x6 matrices are ordered (surge, sway, heave,
// roll, pitch, yaw): N and N m, m/s and rad/s.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "bathyray/v1/vehicle.pb.h"
#include "dynamics_client/actuators/fin.h"
#include "dynamics_client/actuators/thruster_model.h"
#include "dynamics_client/dynamics/hull.h"
#include "proto/proto_conversions.h"

namespace bathyray {

struct VehicleModel {
  std::string name;
  double mass_kg = 0.0;
  // Rigid-body inertia about O (not about the CG), kg m^2.
  Eigen::Matrix3d inertia_kgm2 = Eigen::Matrix3d::Zero();
  // M_RB (Fossen 2011 eq. 3.44), M_A (added mass), M = M_RB + M_A and its inverse.
  // All symmetric; M is positive definite.
  Matrix6d M_RB = Matrix6d::Zero();
  Matrix6d M_A = Matrix6d::Zero();
  Matrix6d M = Matrix6d::Zero();
  Matrix6d M_inverse = Matrix6d::Zero();
  // Damping: row i uses the forward matrix when nu_i >= 0, the backward one otherwise.
  // D_L in N/(m/s) and N m/(rad/s); D_Q in N/(m/s)^2 and N m/(rad/s)^2.
  Matrix6d D_L_forward = Matrix6d::Zero();
  Matrix6d D_L_backward = Matrix6d::Zero();
  Matrix6d D_Q_forward = Matrix6d::Zero();
  Matrix6d D_Q_backward = Matrix6d::Zero();
  // False when D_Q is zero and the backward D_L equals the forward one, so that
  // D(nu) nu = D_L nu (a fast path; MakeVehicleModel sets it, true is always correct).
  bool damping_general = true;
  // Weight W = m g and buoyancy B, newtons.
  double weight_n = 0.0;
  double buoyancy_n = 0.0;
  // Centres of gravity (r_bg) and buoyancy (r_bb) measured from O, in B, metres.
  Eigen::Vector3d r_bg_body_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d r_bb_body_m = Eigen::Vector3d::Zero();
  std::vector<ThrusterModel> thrusters;
  std::vector<FinModel> fins;
  bool has_hull = false;
  HullModel hull;
  // Vertical extent of the hull about O used at the surface, m: the hull's diameter,
  // else the diameter of a sphere of the displaced volume B / (rho_1026 g_9.81).
  double hull_height_m = 0.0;
  bool kinematic_only = false;
};

// Validates `spec` and builds the model. Backward damping matrices default to the
// forward ones when absent (0 values); an absent added mass or damping is zero.
//
// Throws std::invalid_argument naming the field path and the offending value, e.g.
// "thrusters[2].direction_body must be a unit vector, got (0, 0, 0)", when:
//   name is empty; mass_kg is not finite and > 0; inertia_kgm2 has neither 3 nor 9
//   finite values or is not symmetric; a Matrix6 has a bad value count, a non-finite
//   value or (added_mass) is not symmetric; a damping matrix has a negative diagonal;
//   weight_n is not finite and > 0 or buoyancy_n not finite and >= 0; a centre is not
//   finite; M_RB (inertia about the CG) or M = M_RB + M_A is not positive definite;
//   a thruster has an empty or duplicate name, a non-finite position, a direction that
//   is not a unit vector, thrust_coeff_forward not > 0, thrust_coeff_backward not >= 0,
//   a non-finite torque coefficient, a non-zero torque coefficient without a unit
//   torque_axis_body, or max_rpm not finite and >= 0; a thruster model's parameters
//   out of the ranges vehicle.proto gives (e.g. "thrusters[0].dc_motor.inductance_h
//   must be finite and > 0, got 0"), a lookup table with unequal or too few columns or
//   commands not strictly increasing, a DC motor with dynamic_model1 or model 2;
//   a fin with an empty or duplicate name, a non-unit lift direction or a parameter out
//   of range; a hull with non-positive dimensions (length > diameter), or
//   spheroid_mass_properties with mass_kg, inertia_kgm2, added_mass, weight_n or
//   buoyancy_n also given. With spheroid_mass_properties those five come from the hull
//   (hull.h), W = B = m g.
// Sensors are not read here.
VehicleModel MakeVehicleModel(const v1::VehicleSpec& spec);

}  // namespace bathyray
