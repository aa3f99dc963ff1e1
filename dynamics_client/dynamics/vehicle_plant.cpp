#include "dynamics_client/dynamics/vehicle_plant.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include <Eigen/Geometry>

#include "dynamics_client/actuators/fin.h"
#include "dynamics_client/actuators/thruster.h"
#include "dynamics_client/dynamics/thruster_allocation.h"
#include "dynamics_client/dynamics/fossen_dynamics.h"
#include "proto/checks.h"
#include "dynamics_client/dynamics/skew.h"
#include "proto/frames.h"

namespace bathyray {
namespace {

constexpr int kRigidStates = 13;

Eigen::Quaterniond QuaternionOf(const Eigen::VectorXd& x) {
  return Eigen::Quaterniond(x(3), x(4), x(5), x(6));
}

}  // namespace

double SubmergedFraction(double z_m, double height_m) {
  const double s = std::clamp((z_m + 0.5 * height_m) / height_m, 0.0, 1.0);
  return s * s * (3.0 - 2.0 * s);
}

VehiclePlant::VehiclePlant(const VehicleModel& model, const EnvironmentModel& environment,
                           uint64_t seed, const VehicleState& initial)
    : model_(&model), environment_(&environment), current_(environment.current, seed),
      state_(initial) {
  if (!initial.p_WB_W_m.allFinite() || !initial.nu_B.allFinite() ||
      !initial.q_WB.coeffs().allFinite()) {
    ThrowInvalidArgument("VehiclePlant: the initial state must be finite");
  }
  if (std::abs(initial.q_WB.norm() - 1.0) > 1e-6) {
    ThrowInvalidArgument("VehiclePlant: the initial q_WB must be a unit quaternion, got norm ",
                         initial.q_WB.norm());
  }
  state_.q_WB.normalize();
  int offset = kRigidStates;
  for (const ThrusterModel& t : model.thrusters) {
    thruster_offset_.push_back(offset);
    offset += ThrusterStateSize(t);
  }
  fin_offset_ = offset;
  state_size_ = offset + static_cast<int>(model.fins.size());
  for (Eigen::VectorXd* v : {&x_, &k1_, &k2_, &k3_, &k4_, &stage_, &scratch_}) {
    v->setZero(state_size_);
  }
  StoreState(&x_);
  thrust_columns_ = ThrusterAllocationMatrix(model);
  torque_columns_.setZero(6, static_cast<Eigen::Index>(model.thrusters.size()));
  for (std::size_t i = 0; i < model.thrusters.size(); ++i) {
    torque_columns_.block<3, 1>(3, static_cast<Eigen::Index>(i)) = model.thrusters[i].torque_axis_body;
  }
  efficiency_.assign(model.thrusters.size(), 1.0);
  command_thruster_.assign(model.thrusters.size(), 0.0);
  command_fin_rad_.assign(model.fins.size(), 0.0);

  for (const ThrusterModel& t : model.thrusters) {
    column_names_.push_back(t.name + "_command");
    column_names_.push_back(t.name + "_rpm");
    column_names_.push_back(t.name + "_thrust_n");
    if (t.kind == ThrusterKind::kAxialFlow) column_names_.push_back(t.name + "_axial_flow_mps");
    if (t.has_dc_motor) column_names_.push_back(t.name + "_motor_current_a");
  }
  for (const FinModel& f : model.fins) column_names_.push_back(f.name + "_rad");
  column_names_.push_back("current_n_mps");
  column_names_.push_back("current_e_mps");
  column_names_.push_back("submerged_fraction");
}

void VehiclePlant::StoreState(Eigen::VectorXd* x) const {
  x->segment<3>(0) = state_.p_WB_W_m;
  (*x)(3) = state_.q_WB.w();
  (*x)(4) = state_.q_WB.x();
  (*x)(5) = state_.q_WB.y();
  (*x)(6) = state_.q_WB.z();
  x->segment<6>(7) = state_.nu_B;
}

void VehiclePlant::LoadState(const Eigen::VectorXd& x) {
  state_.p_WB_W_m = x.segment<3>(0);
  state_.q_WB = QuaternionOf(x).normalized();
  state_.nu_B = x.segment<6>(7);
}

Vector6d VehiclePlant::RelativeVelocity(const Eigen::VectorXd& x) const {
  const Eigen::Matrix3d R_WB = QuaternionOf(x).normalized().toRotationMatrix();
  Vector6d nu_r = x.segment<6>(7);
  nu_r.head<3>() -= R_WB.transpose() * current_held_W_mps_;
  return nu_r;
}

ThrusterOutputScaled VehiclePlant::EvaluateThrusterAt(const Eigen::VectorXd& x, std::size_t i,
                                                      const Vector6d& nu_r_B, double fraction,
                                                      double* x_dot) const {
  // d . (v + omega x r) = [d; r x d] . nu_r.
  const double v_a = thrust_columns_.col(static_cast<Eigen::Index>(i)).dot(nu_r_B);
  const ThrusterOutput out =
      EvaluateThruster(model_->thrusters[i], x.data() + thruster_offset_[i], command_thruster_[i],
                       v_a, environment_->water_density_kgpm3, x_dot);
  const double scale = efficiency_[i] * fraction;
  return {out.thrust_n * scale, out.torque_nm * scale, out.rpm, out.axial_flow_mps,
          out.motor_current_a};
}

void VehiclePlant::Derivative(const Eigen::VectorXd& x, Eigen::VectorXd* dx) const {
  const VehicleModel& model = *model_;
  const double rho = environment_->water_density_kgpm3;
  const Eigen::Quaterniond q_raw = QuaternionOf(x);
  const Eigen::Matrix3d R_WB = q_raw.normalized().toRotationMatrix();
  const Vector6d nu = x.segment<6>(7);
  Vector6d nu_c = Vector6d::Zero();
  nu_c.head<3>() = R_WB.transpose() * current_held_W_mps_;
  const Vector6d nu_r = nu - nu_c;
  const double fraction = SubmergedFraction(x(2), model.hull_height_m);

  Vector6d tau = Vector6d::Zero();
  for (std::size_t i = 0; i < model.thrusters.size(); ++i) {
    const ThrusterOutputScaled out =
        EvaluateThrusterAt(x, i, nu_r, fraction, dx->data() + thruster_offset_[i]);
    const Eigen::Index c = static_cast<Eigen::Index>(i);
    tau += out.thrust_n * thrust_columns_.col(c) + out.torque_nm * torque_columns_.col(c);
  }
  for (std::size_t j = 0; j < model.fins.size(); ++j) {
    const FinModel& fin = model.fins[j];
    const int k = fin_offset_ + static_cast<int>(j);
    (*dx)(k) = fin.time_constant_s > 0.0 ? FinAngleRate(fin, x(k), command_fin_rad_[j]) : 0.0;
    tau += fraction * FinWrench(fin, x(k), nu_r, rho);
  }
  // d/dt of R_WB^T v_c for v_c constant in W: nu_c x omega.
  Vector6d nu_c_dot = Vector6d::Zero();
  nu_c_dot.head<3>() = nu_c.head<3>().cross(nu.tail<3>());
  const Vector6d rhs = tau - CoriolisForSymmetricMass(model.M_RB, nu) -
                       HydrodynamicForce(model, nu_r, rho) -
                       Restoring(model, R_WB, model.buoyancy_n * fraction) +
                       model.M_A * nu_c_dot;
  dx->segment<3>(0) = R_WB * nu.head<3>();
  dx->segment<4>(3) = QuaternionDerivative(q_raw, nu.tail<3>());
  dx->segment<6>(7) = model.M_inverse * rhs;
}

void VehiclePlant::StepKinematic(const Vector6d& nu_B, double dt_s) {
  // Exact for a constant body twist: X(t + h) = X(t) exp(h [omega, v]).
  const Eigen::Vector3d phi = nu_B.tail<3>() * dt_s;
  const double theta = phi.norm();
  const Eigen::Matrix3d S = Skew(phi);
  Eigen::Matrix3d V;
  Eigen::Quaterniond q_delta = Eigen::Quaterniond::Identity();
  if (theta < 1e-6) {
    V = Eigen::Matrix3d::Identity() + 0.5 * S + S * S / 6.0;
    q_delta = Eigen::Quaterniond(1.0, 0.5 * phi.x(), 0.5 * phi.y(), 0.5 * phi.z()).normalized();
  } else {
    V = Eigen::Matrix3d::Identity() + (1.0 - std::cos(theta)) / (theta * theta) * S +
        (theta - std::sin(theta)) / (theta * theta * theta) * S * S;
    q_delta = Eigen::Quaterniond(Eigen::AngleAxisd(theta, phi / theta));
  }
  state_.p_WB_W_m += state_.q_WB.toRotationMatrix() * (V * (nu_B.head<3>() * dt_s));
  state_.q_WB = (state_.q_WB * q_delta).normalized();
  state_.nu_B = nu_B;
}

void VehiclePlant::Step(const ActuatorCommands& commands, double dt_s) {
  const VehicleModel& model = *model_;
  RequirePositive(dt_s, "VehiclePlant::Step: dt_s");
  if (model.kinematic_only) {
    if (!commands.body_velocity_B.allFinite()) {
      ThrowInvalidArgument("VehiclePlant::Step: commands.body_velocity_B must be finite (vehicle ",
                           model.name, ")");
    }
    StepKinematic(commands.body_velocity_B, dt_s);
    current_.Step(dt_s);
    time_s_ += dt_s;
    return;
  }
  if (commands.thruster.size() != model.thrusters.size()) {
    ThrowInvalidArgument("VehiclePlant::Step: commands.thruster must have ", model.thrusters.size(),
                         " values (vehicle ", model.name, "), got ", commands.thruster.size());
  }
  if (commands.fin_angle_rad.size() != model.fins.size()) {
    ThrowInvalidArgument("VehiclePlant::Step: commands.fin_angle_rad must have ", model.fins.size(),
                         " values (vehicle ", model.name, "), got ", commands.fin_angle_rad.size());
  }
  for (std::size_t i = 0; i < model.thrusters.size(); ++i) {
    if (!std::isfinite(commands.thruster[i])) {
      ThrowInvalidArgument("VehiclePlant::Step: commands.thruster[", i, "] (",
                           model.thrusters[i].name, ") must be finite, got ", commands.thruster[i]);
    }
    command_thruster_[i] = SaturateThrusterCommand(model.thrusters[i], commands.thruster[i]);
  }
  for (std::size_t j = 0; j < model.fins.size(); ++j) {
    if (!std::isfinite(commands.fin_angle_rad[j])) {
      ThrowInvalidArgument("VehiclePlant::Step: commands.fin_angle_rad[", j, "] (",
                           model.fins[j].name, ") must be finite, got ", commands.fin_angle_rad[j]);
    }
    command_fin_rad_[j] = SaturateFinAngle(model.fins[j], commands.fin_angle_rad[j]);
    if (model.fins[j].time_constant_s == 0.0) {
      x_(fin_offset_ + static_cast<int>(j)) = command_fin_rad_[j];
    }
  }
  current_held_W_mps_ = current_.VelocityAt_W_mps(state_.p_WB_W_m.z());

  const double h = dt_s;
  Derivative(x_, &k1_);
  stage_ = x_ + (0.5 * h) * k1_;
  Derivative(stage_, &k2_);
  stage_ = x_ + (0.5 * h) * k2_;
  Derivative(stage_, &k3_);
  stage_ = x_ + h * k3_;
  Derivative(stage_, &k4_);
  stage_ = x_ + (h / 6.0) * (k1_ + 2.0 * k2_ + 2.0 * k3_ + k4_);

  const double q_norm = stage_.segment<4>(3).norm();
  if (!stage_.allFinite() || q_norm == 0.0) {
    std::ostringstream os;
    os << "VehiclePlant::Step: the state of vehicle " << model.name
       << " became non-finite with dt_s = " << dt_s << " (check the commands and the step size)";
    throw std::runtime_error(os.str());
  }
  stage_.segment<4>(3) /= q_norm;
  // The surface: the origin stays at or below z = -h/2, the hull's top out of the water.
  const double z_min = -0.5 * model.hull_height_m;
  if (stage_(2) < z_min) {
    stage_(2) = z_min;
    const Eigen::Matrix3d R_WB = QuaternionOf(stage_).toRotationMatrix();
    Eigen::Vector3d v_W = R_WB * stage_.segment<3>(7);
    if (v_W.z() < 0.0) {
      v_W.z() = 0.0;
      stage_.segment<3>(7) = R_WB.transpose() * v_W;
    }
  }
  x_.swap(stage_);
  LoadState(x_);
  current_.Step(dt_s);
  time_s_ += dt_s;
  stepped_ = true;
}

Vector6d VehiclePlant::body_acceleration_B() const {
  if (!stepped_ || model_->kinematic_only) return Vector6d::Zero();
  Derivative(x_, &scratch_);
  return scratch_.segment<6>(7);
}

Eigen::Vector3d VehiclePlant::current_W_mps() const {
  return current_.VelocityAt_W_mps(state_.p_WB_W_m.z());
}

void VehiclePlant::SetThrusterEfficiency(std::size_t thruster_index, double efficiency) {
  if (thruster_index >= efficiency_.size()) {
    std::ostringstream os;
    os << "SetThrusterEfficiency: thruster index " << thruster_index << " out of range (vehicle "
       << model_->name << " has " << efficiency_.size() << " thrusters)";
    throw std::out_of_range(os.str());
  }
  RequireInRange(
      efficiency, 0.0, 1.0,
      "SetThrusterEfficiency: efficiency of thruster " + model_->thrusters[thruster_index].name);
  efficiency_[thruster_index] = efficiency;
}

double VehiclePlant::thruster_thrust_n(std::size_t thruster_index) const {
  if (thruster_index >= efficiency_.size()) {
    throw std::out_of_range("thruster_thrust_n: thruster index out of range");
  }
  if (model_->kinematic_only) return 0.0;
  return EvaluateThrusterAt(x_, thruster_index, RelativeVelocity(x_), submerged_fraction(),
                            nullptr)
      .thrust_n;
}

double VehiclePlant::fin_angle_rad(std::size_t fin_index) const {
  if (fin_index >= model_->fins.size()) {
    throw std::out_of_range("fin_angle_rad: fin index out of range");
  }
  return x_(fin_offset_ + static_cast<int>(fin_index));
}

double VehiclePlant::submerged_fraction() const {
  return SubmergedFraction(state_.p_WB_W_m.z(), model_->hull_height_m);
}

bool VehiclePlant::at_surface() const { return submerged_fraction() < 1.0; }

void VehiclePlant::ActuatorColumnValues(std::vector<double>* values) const {
  values->resize(column_names_.size());
  std::size_t c = 0;
  const Vector6d nu_r = RelativeVelocity(x_);
  const double fraction = submerged_fraction();
  for (std::size_t i = 0; i < model_->thrusters.size(); ++i) {
    const ThrusterModel& t = model_->thrusters[i];
    const ThrusterOutputScaled out =
        model_->kinematic_only ? ThrusterOutputScaled{}
                               : EvaluateThrusterAt(x_, i, nu_r, fraction, nullptr);
    (*values)[c++] = command_thruster_[i];
    (*values)[c++] = out.rpm;
    (*values)[c++] = out.thrust_n;
    if (t.kind == ThrusterKind::kAxialFlow) (*values)[c++] = out.axial_flow_mps;
    if (t.has_dc_motor) (*values)[c++] = out.motor_current_a;
  }
  for (std::size_t j = 0; j < model_->fins.size(); ++j) {
    (*values)[c++] = x_(fin_offset_ + static_cast<int>(j));
  }
  const Eigen::Vector3d v_c = current_W_mps();
  (*values)[c++] = v_c.x();
  (*values)[c++] = v_c.y();
  (*values)[c++] = fraction;
}

}  // namespace bathyray
