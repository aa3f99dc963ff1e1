// Thrust allocation for a thruster-steered vehicle (Fossen 2021 §11.2, unconstrained
// allocation with the Moore-Penrose pseudo-inverse, then saturation):
//   T = B^+ tau,   B = ThrusterAllocationMatrix(model)  (6 x n, N and N m per N),
// then each thrust T_i -> command by the inverse steady-state thruster model
// (ThrusterCommandForThrust), which saturates at the thruster's limit.
//
// Saturation keeps priorities: the demanded wrench is split into a primary part
// (heading, depth, roll and pitch) and a secondary one (surge). The primary thrusts
// are scaled by the largest a1 <= 1 that keeps every thrust within
// [T_min_i, T_max_i]; the secondary ones are then added scaled by the largest
// a2 <= 1 that still fits. So a full-speed surge demand never costs heading or depth
// authority, and the delivered wrench keeps the demanded direction in each part.
//
// Thrust limits: T at the command limit (max_rpm, max_voltage_v, max_torque_nm) in
// steady state at zero advance speed; for an rpm-commanded thruster without max_rpm,
// at assumed_max_rpm.
//
// Allocate() does no heap allocation; not thread safe (holds scratch vectors).
#pragma once

#include <cstddef>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "dynamics_client/dynamics/vehicle_model.h"
#include "proto/vehicle_state.h"

namespace bathyray {

class ThrustAllocator {
 public:
  ThrustAllocator() = default;
  // Throws std::invalid_argument naming `field` when the model has no thrusters, or a
  // thruster commanded in V or N m has no command limit.
  ThrustAllocator(const VehicleModel& model, double assumed_max_rpm,
                  double water_density_kgpm3, std::string_view field);

  // Whether B has full rank over these generalised directions (0..5): the thrusters can
  // produce any combination of them.
  bool CanProduce(std::initializer_list<int> dofs) const;

  // The largest force or moment the thrusters can give along +e_dof (positive) or -e_dof,
  // alone, N or N m.
  double MaxAlong(int dof, bool positive) const;

  // Writes one command per thruster into *commands (resized once to n). nu_B gives each
  // thruster's advance speed d_i . (v + omega x r_i). Returns the delivered wrench B T.
  Vector6d Allocate(const Vector6d& tau_primary_B, const Vector6d& tau_secondary_B,
                    const Vector6d& nu_B, std::vector<double>* commands);

  const Eigen::Matrix<double, 6, Eigen::Dynamic>& allocation_matrix() const { return B_; }
  const Eigen::VectorXd& thrust_min_n() const { return thrust_min_n_; }
  const Eigen::VectorXd& thrust_max_n() const { return thrust_max_n_; }

 private:
  // Largest a in [0, 1] with base + a * add inside the limits (base inside).
  double LargestFit(const Eigen::VectorXd& base, const Eigen::VectorXd& add) const;

  const VehicleModel* model_ = nullptr;
  double water_density_kgpm3_ = 1026.0;
  Eigen::Matrix<double, 6, Eigen::Dynamic> B_;
  Eigen::Matrix<double, Eigen::Dynamic, 6> B_pinv_;
  Eigen::VectorXd thrust_min_n_, thrust_max_n_;
  Eigen::VectorXd primary_, secondary_, zero_;
};

}  // namespace bathyray
