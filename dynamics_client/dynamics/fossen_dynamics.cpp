#include "dynamics_client/dynamics/fossen_dynamics.h"

#include <cmath>

#include <Eigen/Geometry>

namespace bathyray {

Vector6d CoriolisForSymmetricMass(const Matrix6d& M, const Vector6d& nu_B) {
  const Eigen::Vector3d nu1 = nu_B.head<3>();
  const Eigen::Vector3d nu2 = nu_B.tail<3>();
  // The momenta; -S(a) x = x cross a.
  const Eigen::Vector3d a = M.topLeftCorner<3, 3>() * nu1 + M.topRightCorner<3, 3>() * nu2;
  const Eigen::Vector3d b = M.bottomLeftCorner<3, 3>() * nu1 + M.bottomRightCorner<3, 3>() * nu2;
  Vector6d out;
  out.head<3>() = nu2.cross(a);
  out.tail<3>() = nu1.cross(a) + nu2.cross(b);
  return out;
}

Vector6d CoriolisRigidBody(const VehicleModel& model, const Vector6d& nu_B) {
  return CoriolisForSymmetricMass(model.M_RB, nu_B);
}

Vector6d CoriolisAddedMass(const VehicleModel& model, const Vector6d& nu_B) {
  return CoriolisForSymmetricMass(model.M_A, nu_B);
}

Vector6d CoriolisAddedMassRelative(const VehicleModel& model, const Vector6d& nu_r_B) {
  Vector6d out = CoriolisForSymmetricMass(model.M_A, nu_r_B);
  if (model.hull.drop_munk_moments) {
    const Eigen::Vector3d a =
        model.M_A.topLeftCorner<3, 3>() * nu_r_B.head<3>() + model.M_A.topRightCorner<3, 3>() * nu_r_B.tail<3>();
    const Eigen::Vector3d b = model.M_A.bottomLeftCorner<3, 3>() * nu_r_B.head<3>() +
                              model.M_A.bottomRightCorner<3, 3>() * nu_r_B.tail<3>();
    // -S(a) row 1 col 0 is -a_z, -S(b) row 1 col 0 is -b_z; -S(a) row 2 cols 0, 1 are
    // a_y and -a_x.
    out(4) -= -a.z() * nu_r_B(0) - b.z() * nu_r_B(3);
    out(5) -= a.y() * nu_r_B(0) - a.x() * nu_r_B(1);
  }
  return out;
}

Vector6d HydrodynamicForce(const VehicleModel& model, const Vector6d& nu_r_B,
                           double water_density_kgpm3) {
  Vector6d out = CoriolisAddedMassRelative(model, nu_r_B) + Damping(model, nu_r_B);
  if (model.has_hull) {
    Vector6d d = model.hull.linear_damping_diagonal;
    if (model.hull.speed_decay_s_per_m > 0.0) {
      const double decay = std::exp(-model.hull.speed_decay_s_per_m * nu_r_B.head<3>().norm());
      d(0) *= decay;
      d(1) *= decay;
      if (!model.hull.constant_yaw_damping) d(5) *= decay;
    }
    out += d.cwiseProduct(nu_r_B);
    out -= HullLiftDrag(model.hull, nu_r_B, water_density_kgpm3);
    out -= HullCrossFlowDrag(model.hull, nu_r_B, water_density_kgpm3);
  }
  return out;
}

Vector6d Damping(const VehicleModel& model, const Vector6d& nu_B) {
  if (!model.damping_general) return model.D_L_forward * nu_B;
  const Vector6d abs_nu_nu = nu_B.cwiseAbs().cwiseProduct(nu_B);
  Vector6d out;
  for (int i = 0; i < 6; ++i) {
    const bool forward = nu_B(i) >= 0.0;
    const Matrix6d& D_L = forward ? model.D_L_forward : model.D_L_backward;
    const Matrix6d& D_Q = forward ? model.D_Q_forward : model.D_Q_backward;
    out(i) = D_L.row(i).dot(nu_B) + D_Q.row(i).dot(abs_nu_nu);
  }
  return out;
}

Vector6d Restoring(const VehicleModel& model, const Eigen::Matrix3d& R_WB) {
  return Restoring(model, R_WB, model.buoyancy_n);
}

Vector6d Restoring(const VehicleModel& model, const Eigen::Matrix3d& R_WB, double buoyancy_n) {
  // R_BW (0, 0, 1): the world's down direction expressed in B.
  const Eigen::Vector3d down_B = R_WB.row(2).transpose();
  const Eigen::Vector3d f_g_B_n = model.weight_n * down_B;
  const Eigen::Vector3d f_b_B_n = -buoyancy_n * down_B;
  Vector6d g;
  g.head<3>() = -(f_g_B_n + f_b_B_n);
  g.tail<3>() = -(model.r_bg_body_m.cross(f_g_B_n) + model.r_bb_body_m.cross(f_b_B_n));
  return g;
}

Vector6d BodyAcceleration(const VehicleModel& model, const VehicleState& state,
                          const Vector6d& tau_B) {
  const Eigen::Matrix3d R_WB = state.q_WB.normalized().toRotationMatrix();
  // C is linear in M, so C_RB(nu) nu + C_A(nu) nu is one evaluation with M.
  const Vector6d rhs = tau_B - CoriolisForSymmetricMass(model.M, state.nu_B) -
                       Damping(model, state.nu_B) - Restoring(model, R_WB);
  return model.M_inverse * rhs;
}

}  // namespace bathyray
