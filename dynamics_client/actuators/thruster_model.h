// The immutable parameters of one thruster, built by MakeVehicleModel from a validated
// ThrusterSpec (vehicle.proto documents every field, its unit and its equation):
// its geometry in B, the steady-state or dynamic model (NEPTUNE eqs. 3-10, SubSim's
// lookup table) and an optional DC motor (SubSim) driving it.
// Plain data; thruster.h evaluates it.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

namespace bathyray {

enum class ThrusterKind {
  kAffine,          // NEPTUNE eq. 4
  kBilinear,        // NEPTUNE eq. 3
  kDynamicModel1,   // NEPTUNE eq. 5
  kAxialFlow,       // NEPTUNE eqs. 6-10 (model 2) or 7-10 (model 3, speed_commanded)
  kLookupTable,     // SubSim
};

struct BilinearParams {
  double speed_coeff_forward_n_per_rpm_mps = 0.0;
  double speed_coeff_backward_n_per_rpm_mps = 0.0;
  double torque_speed_coeff_forward_nm_per_rpm_mps = 0.0;
  double torque_speed_coeff_backward_nm_per_rpm_mps = 0.0;
};

struct DynamicModel1Params {
  double alpha_per_rad = 0.0;
  double beta_per_kgm2 = 0.0;
  double max_torque_nm = 0.0;  // 0 = unlimited
};

struct AxialFlowParams {
  bool speed_commanded = false;  // model 3
  double k1_per_s = 0.0;
  double k2_radps2_per_v = 0.0;
  double ka_per_kgm2 = 0.0;
  double gamma_per_kg = 0.0;
  double delta_kg_per_m = 0.0;
  double blade_radius_m = 0.0;
  double pitch_angle_rad = 0.0;
  double duct_area_m2 = 0.0;
  double lift_coeff_max = 0.0;
  double drag_coeff_max = 0.0;
  double max_voltage_v = 0.0;  // 0 = unlimited
};

struct LookupTableParams {
  std::vector<double> command;   // strictly increasing
  std::vector<double> thrust_n;
  std::vector<double> torque_nm;  // empty or same size
};

struct DcMotorParams {
  double inertia_kgm2 = 0.0;
  double damping_nms_per_rad = 0.0;
  double inductance_h = 0.0;
  double resistance_ohm = 0.0;
  double emf_constant_vs_per_rad = 0.0;
  double load_torque_coeff_nm_per_rpm2 = 0.0;
  double max_voltage_v = 0.0;  // 0 = unlimited
};

struct ThrusterModel {
  std::string name;
  Eigen::Vector3d position_body_m = Eigen::Vector3d::Zero();
  // Unit force direction in B for positive rpm.
  Eigen::Vector3d direction_body = Eigen::Vector3d::UnitX();
  // Unit axis of the reaction torque in B; zero when the model has no torque.
  Eigen::Vector3d torque_axis_body = Eigen::Vector3d::Zero();
  double thrust_coeff_forward_n_per_rpm2 = 0.0;
  double thrust_coeff_backward_n_per_rpm2 = 0.0;
  double torque_coeff_forward_nm_per_rpm2 = 0.0;
  double torque_coeff_backward_nm_per_rpm2 = 0.0;
  // Saturation of the commanded speed, rpm; 0 means unlimited.
  double max_rpm = 0.0;
  ThrusterKind kind = ThrusterKind::kAffine;
  BilinearParams bilinear;
  DynamicModel1Params model1;
  AxialFlowParams axial_flow;
  LookupTableParams lookup_table;
  bool has_dc_motor = false;
  DcMotorParams dc_motor;
  // First-order lag of the propeller speed towards its command, s; 0 = instant.
  double speed_time_constant_s = 0.0;
};

}  // namespace bathyray
