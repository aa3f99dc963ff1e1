#include "dynamics_client/dynamics/rk4_integrator.h"

#include <cmath>
#include <stdexcept>

#include <Eigen/Geometry>

#include "dynamics_client/dynamics/fossen_dynamics.h"
#include "proto/checks.h"
#include "proto/frames.h"

namespace bathyray {
namespace {

// The integrated state; the quaternion as plain (w, x, y, z) coefficients so RK4's
// linear combinations are ordinary vector sums.
struct StateVector {
  Eigen::Vector3d p_WB_W_m;
  Eigen::Vector4d q_WB_wxyz;
  Vector6d nu_B;
};

StateVector Axpy(const StateVector& x, double h, const StateVector& dx) {
  return {x.p_WB_W_m + h * dx.p_WB_W_m, x.q_WB_wxyz + h * dx.q_WB_wxyz, x.nu_B + h * dx.nu_B};
}

StateVector Derivative(const VehicleModel& model, const Vector6d& tau_B, const StateVector& x) {
  const Eigen::Quaterniond q_WB(x.q_WB_wxyz(0), x.q_WB_wxyz(1), x.q_WB_wxyz(2), x.q_WB_wxyz(3));
  // Stage quaternions drift off the unit sphere by O(h^5); the rotation uses the unit one.
  const Eigen::Quaterniond q_WB_unit = q_WB.normalized();
  VehicleState stage;
  stage.p_WB_W_m = x.p_WB_W_m;
  stage.q_WB = q_WB_unit;
  stage.nu_B = x.nu_B;
  StateVector dx;
  dx.p_WB_W_m = q_WB_unit.toRotationMatrix() * x.nu_B.head<3>();
  dx.q_WB_wxyz = QuaternionDerivative(q_WB, x.nu_B.tail<3>());
  dx.nu_B = BodyAcceleration(model, stage, tau_B);
  return dx;
}

}  // namespace

void StepRk4(const VehicleModel& model, const Vector6d& tau_B, double dt_s,
             VehicleState* state) {
  if (state == nullptr) throw std::invalid_argument("StepRk4: state must not be null");
  RequirePositive(dt_s, "StepRk4: dt_s");
  const StateVector x{state->p_WB_W_m,
                      {state->q_WB.w(), state->q_WB.x(), state->q_WB.y(), state->q_WB.z()},
                      state->nu_B};
  const StateVector k1 = Derivative(model, tau_B, x);
  const StateVector k2 = Derivative(model, tau_B, Axpy(x, 0.5 * dt_s, k1));
  const StateVector k3 = Derivative(model, tau_B, Axpy(x, 0.5 * dt_s, k2));
  const StateVector k4 = Derivative(model, tau_B, Axpy(x, dt_s, k3));
  const double h6 = dt_s / 6.0;
  const Eigen::Vector3d p = x.p_WB_W_m + h6 * (k1.p_WB_W_m + 2.0 * k2.p_WB_W_m +
                                               2.0 * k3.p_WB_W_m + k4.p_WB_W_m);
  const Eigen::Vector4d q = x.q_WB_wxyz + h6 * (k1.q_WB_wxyz + 2.0 * k2.q_WB_wxyz +
                                                2.0 * k3.q_WB_wxyz + k4.q_WB_wxyz);
  const Vector6d nu = x.nu_B + h6 * (k1.nu_B + 2.0 * k2.nu_B + 2.0 * k3.nu_B + k4.nu_B);

  const double q_norm = q.norm();
  if (!p.allFinite() || !nu.allFinite() || !std::isfinite(q_norm) || q_norm == 0.0) {
    std::ostringstream os;
    os << "StepRk4: the state became non-finite with dt_s = " << dt_s
       << " (check tau_B and the step size)";
    throw std::runtime_error(os.str());
  }
  state->p_WB_W_m = p;
  state->q_WB = Eigen::Quaterniond(q(0) / q_norm, q(1) / q_norm, q(2) / q_norm, q(3) / q_norm);
  state->nu_B = nu;
}

}  // namespace bathyray
