#include "dynamics_client/guidance/thrust_allocator.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <Eigen/QR>

#include "dynamics_client/actuators/thruster.h"
#include "dynamics_client/dynamics/thruster_allocation.h"

namespace bathyray {
namespace {

// The command limit of a thruster (0 = unlimited), as SaturateThrusterCommand applies it.
double CommandLimit(const ThrusterModel& t) {
  if (t.has_dc_motor) return t.dc_motor.max_voltage_v;
  if (t.kind == ThrusterKind::kAxialFlow && !t.axial_flow.speed_commanded) {
    return t.axial_flow.max_voltage_v;
  }
  if (t.kind == ThrusterKind::kDynamicModel1) return t.model1.max_torque_nm;
  return t.max_rpm;
}

}  // namespace

ThrustAllocator::ThrustAllocator(const VehicleModel& model, double assumed_max_rpm,
                                 double water_density_kgpm3, std::string_view field)
    : model_(&model), water_density_kgpm3_(water_density_kgpm3) {
  const auto n = static_cast<Eigen::Index>(model.thrusters.size());
  if (n == 0) {
    throw std::invalid_argument(std::string(field) + ": vehicle \"" + model.name +
                                "\" has no thrusters to steer with");
  }
  B_ = ThrusterAllocationMatrix(model);
  B_pinv_ = B_.completeOrthogonalDecomposition().pseudoInverse();
  thrust_min_n_.resize(n);
  thrust_max_n_.resize(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const ThrusterModel& t = model.thrusters[static_cast<size_t>(i)];
    double limit = CommandLimit(t);
    if (limit == 0.0) {
      if (ThrusterCommandUnit(t) != "rpm") {
        throw std::invalid_argument(std::string(field) + ": thruster \"" + t.name +
                                    "\" is commanded in " + std::string(ThrusterCommandUnit(t)) +
                                    " without a command limit; the autopilot needs one");
      }
      limit = assumed_max_rpm;
    }
    const double forward = SteadyStateThrust(t, limit, 0.0, water_density_kgpm3);
    const double backward = SteadyStateThrust(t, -limit, 0.0, water_density_kgpm3);
    thrust_max_n_(i) = std::max(0.0, std::max(forward, backward));
    thrust_min_n_(i) = std::min(0.0, std::min(forward, backward));
  }
  primary_.resize(n);
  secondary_.resize(n);
  zero_ = Eigen::VectorXd::Zero(n);
}

bool ThrustAllocator::CanProduce(std::initializer_list<int> dofs) const {
  Eigen::MatrixXd rows(static_cast<Eigen::Index>(dofs.size()), B_.cols());
  Eigen::Index k = 0;
  for (int dof : dofs) rows.row(k++) = B_.row(dof);
  Eigen::FullPivLU<Eigen::MatrixXd> lu(rows);
  lu.setThreshold(1e-9);
  return lu.rank() == static_cast<Eigen::Index>(dofs.size());
}

double ThrustAllocator::LargestFit(const Eigen::VectorXd& base, const Eigen::VectorXd& add) const {
  double a = 1.0;
  for (Eigen::Index i = 0; i < base.size(); ++i) {
    if (add(i) > 0.0) {
      a = std::min(a, std::max(0.0, (thrust_max_n_(i) - base(i)) / add(i)));
    } else if (add(i) < 0.0) {
      a = std::min(a, std::max(0.0, (thrust_min_n_(i) - base(i)) / add(i)));
    }
  }
  return a;
}

double ThrustAllocator::MaxAlong(int dof, bool positive) const {
  Vector6d e = Vector6d::Zero();
  e(dof) = positive ? 1.0 : -1.0;
  const Eigen::VectorXd per_unit = B_pinv_ * e;
  if ((B_ * per_unit - e).norm() > 1e-6) return 0.0;  // not producible alone
  double scale = std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < per_unit.size(); ++i) {
    if (per_unit(i) > 1e-12) scale = std::min(scale, thrust_max_n_(i) / per_unit(i));
    if (per_unit(i) < -1e-12) scale = std::min(scale, thrust_min_n_(i) / per_unit(i));
  }
  return std::isfinite(scale) ? scale : 0.0;
}

Vector6d ThrustAllocator::Allocate(const Vector6d& tau_primary_B, const Vector6d& tau_secondary_B,
                                   const Vector6d& nu_B, std::vector<double>* commands) {
  primary_.noalias() = B_pinv_ * tau_primary_B;
  primary_ *= LargestFit(zero_, primary_);
  secondary_.noalias() = B_pinv_ * tau_secondary_B;
  primary_ += LargestFit(primary_, secondary_) * secondary_;
  commands->resize(model_->thrusters.size());
  for (size_t i = 0; i < model_->thrusters.size(); ++i) {
    const ThrusterModel& t = model_->thrusters[i];
    const auto k = static_cast<Eigen::Index>(i);
    primary_(k) = std::clamp(primary_(k), thrust_min_n_(k), thrust_max_n_(k));
    const Eigen::Vector3d v_thruster_B =
        nu_B.head<3>() + nu_B.tail<3>().cross(t.position_body_m);
    (*commands)[i] = ThrusterCommandForThrust(t, primary_(k), t.direction_body.dot(v_thruster_B),
                                              water_density_kgpm3_);
  }
  return B_ * primary_;
}

}  // namespace bathyray
