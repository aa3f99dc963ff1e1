// The plant: one vehicle in its environment, the object the mission runner and the
// controllers drive. It integrates, with one fixed-step RK4 over a single state vector,
//   - the pose and body velocity (Fossen 2011 eq. 10.x, water-relative form):
//       M_RB nu' + C_RB(nu) nu + M_A nu_r' + C_A(nu_r) nu_r + D(nu_r) nu_r + g(eta)
//         = tau_thrusters + tau_fins + tau_hull(nu_r)
//     with nu_r = nu - nu_c, nu_c = (R_WB^T v_c_W, 0) and, for a current constant in W
//     over the step, nu_c' = (nu_c_lin x omega, 0); tau_hull is the hull's axial drag and
//     lift and its cross-flow drag (hull_forces.h);
//   - every actuator state: propeller speeds, axial flow, motor currents (thruster.h)
//     and fin angles (fin.h);
//   - at the surface (z = 0, NED): buoyancy times the submerged fraction of the hull,
//     and thruster and fin forces times the same fraction; the body origin never rises
//     above z = -height/2 (the hull fully out of the water), where any upward world
//     velocity is removed.
// A kinematic_only vehicle (NEPTUNE eq. 1) takes commands.body_velocity_B as nu_B and
// moves its pose by the exact exponential of that constant body twist over the step
// (it ignores thrusters, fins, current and the surface).
// The current (ocean_current.h) advances once per step and is held over it.
//
// Frames: W local NED, B body FRD (vehicle_state.h). Units SI.
// The model and environment are referenced, not copied: they must outlive the plant.
// Not thread safe; one plant per vehicle run. Step() allocates nothing.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "dynamics_client/actuators/actuator_commands.h"
#include "dynamics_client/dynamics/vehicle_model.h"
#include "proto/vehicle_state.h"
#include "dynamics_client/environment/environment_model.h"
#include "dynamics_client/environment/ocean_current.h"

namespace bathyray {

// Thrust (N) and reaction torque (N m) of one thruster after efficiency and surface.
struct ThrusterOutputScaled {
  double thrust_n = 0.0;
  double torque_nm = 0.0;
  double rpm = 0.0;
  double axial_flow_mps = 0.0;
  double motor_current_a = 0.0;
};

// Fraction of a hull of vertical extent height_m centred at depth z_m (NED) that is
// under the surface z = 0: s^2 (3 - 2 s), s = clamp((z + h/2) / h, 0, 1) (exact for a
// sphere, smooth for any hull).
double SubmergedFraction(double z_m, double height_m);

class VehiclePlant {
 public:
  // Actuator states start at rest (zero speeds, flows, currents, angles); seed drives
  // the current. Throws std::invalid_argument if initial is not finite or q_WB is not
  // unit within 1e-6.
  VehiclePlant(const VehicleModel& model, const EnvironmentModel& environment,
               uint64_t seed, const VehicleState& initial);

  // Advances by dt_s with the commands held. Throws std::invalid_argument if dt_s is
  // not finite and > 0, or commands.thruster / fin_angle_rad do not have one finite
  // value per thruster / fin (kinematic mode: body_velocity_B must be finite), and
  // std::runtime_error (state unchanged) if the step produces a non-finite state.
  void Step(const ActuatorCommands& commands, double dt_s);

  const VehicleState& state() const { return state_; }
  double time_s() const { return time_s_; }

  // nu_B' (m/s^2, rad/s^2, in B) at the end of the last step with its commands (zero
  // before the first step and in kinematic mode). What an IMU's accelerometer needs
  // (plus gravity and the lever arm, the sensor's business).
  Vector6d body_acceleration_B() const;

  // The current's velocity in W at the vehicle's depth, m/s.
  Eigen::Vector3d current_W_mps() const;

  // Faults: 1 = healthy, 0 = failed, in between = loss of efficiency (thrust and
  // torque scaled). Throws std::out_of_range for a bad index, std::invalid_argument if
  // efficiency is not in [0, 1].
  void SetThrusterEfficiency(std::size_t thruster_index, double efficiency);

  // Thrust of thruster i now (N along its direction, after efficiency and surface).
  double thruster_thrust_n(std::size_t thruster_index) const;
  // Angle of fin i now, rad.
  double fin_angle_rad(std::size_t fin_index) const;

  // Columns for trajectory.csv, in a fixed order: per thruster NAME_command (its unit),
  // NAME_rpm, NAME_thrust_n and its model's states (NAME_axial_flow_mps,
  // NAME_motor_current_a); per fin NAME_rad; then current_n_mps, current_e_mps and
  // submerged_fraction.
  const std::vector<std::string>& actuator_column_names() const { return column_names_; }
  // Values in the same order (resizes *values once, then reuses it).
  void ActuatorColumnValues(std::vector<double>* values) const;

  // True when the hull breaks the surface (submerged fraction < 1).
  bool at_surface() const;
  // Fraction of the hull's volume under z = 0, in [0, 1].
  double submerged_fraction() const;

 private:
  // dx = f(x) for the stacked state, with the step's commands and current.
  void Derivative(const Eigen::VectorXd& x, Eigen::VectorXd* dx) const;
  Vector6d RelativeVelocity(const Eigen::VectorXd& x) const;
  ThrusterOutputScaled EvaluateThrusterAt(const Eigen::VectorXd& x, std::size_t i,
                                          const Vector6d& nu_r_B, double fraction,
                                          double* x_dot) const;
  void StepKinematic(const Vector6d& nu_B, double dt_s);
  void LoadState(const Eigen::VectorXd& x);
  void StoreState(Eigen::VectorXd* x) const;

  const VehicleModel* model_;
  const EnvironmentModel* environment_;
  OceanCurrent current_;
  VehicleState state_;
  double time_s_ = 0.0;

  // Offsets of each thruster's states in the stacked state, after the 13 rigid-body
  // ones (p 3, q 4, nu 6); fins follow the thrusters.
  std::vector<int> thruster_offset_;
  int fin_offset_ = 0;
  int state_size_ = 13;
  Eigen::VectorXd x_, k1_, k2_, k3_, k4_, stage_;
  mutable Eigen::VectorXd scratch_;
  // Per thruster: [d; r x d] (v_a = column . nu_r, wrench = T column + Q axis column).
  Eigen::Matrix<double, 6, Eigen::Dynamic> thrust_columns_;
  Eigen::Matrix<double, 6, Eigen::Dynamic> torque_columns_;
  std::vector<double> efficiency_;
  // The commands of the last step (saturated) and the current held over it.
  std::vector<double> command_thruster_;
  std::vector<double> command_fin_rad_;
  Eigen::Vector3d current_held_W_mps_ = Eigen::Vector3d::Zero();
  bool stepped_ = false;
  std::vector<std::string> column_names_;
};

}  // namespace bathyray
