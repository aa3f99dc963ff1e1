#include "dynamics_client/dynamics/fossen_dynamics.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "proto/frames.h"

namespace bathyray {
namespace {

Eigen::Matrix3d Skew(const Eigen::Vector3d& r) {
  Eigen::Matrix3d S;
  S << 0, -r.z(), r.y(), r.z(), 0, -r.x(), -r.y(), r.x(), 0;
  return S;
}

Vector6d RandomVector6(std::mt19937* rng, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  Vector6d v;
  for (int i = 0; i < 6; ++i) v(i) = u(*rng);
  return v;
}

Eigen::Matrix3d RandomRotation(std::mt19937* rng) {
  std::uniform_real_distribution<double> angle(-3.0, 3.0), half(-1.5, 1.5);
  return QuaternionFromRollPitchYaw({angle(*rng), half(*rng), angle(*rng)}).toRotationMatrix();
}

// A symmetric positive definite 6x6 with every coupling non-zero.
Matrix6d RandomSpd(std::mt19937* rng, double scale) {
  Matrix6d A;
  for (int i = 0; i < 6; ++i) A.col(i) = RandomVector6(rng, scale);
  return A * A.transpose() + scale * Matrix6d::Identity();
}

// A model set field by field (MakeVehicleModel is tested on its own): CG offset, full
// inertia and a fully coupled added mass, so every block of C(nu) is exercised.
VehicleModel CoupledModel(std::mt19937* rng) {
  VehicleModel model;
  model.mass_kg = 40.0;
  model.r_bg_body_m = Eigen::Vector3d(0.02, -0.01, 0.05);
  model.inertia_kgm2 << 3.0, 0.1, -0.2, 0.1, 4.0, 0.05, -0.2, 0.05, 5.0;
  const Eigen::Matrix3d S = Skew(model.r_bg_body_m);
  model.M_RB << model.mass_kg * Eigen::Matrix3d::Identity(), -model.mass_kg * S,
      model.mass_kg * S, model.inertia_kgm2;
  model.M_A = RandomSpd(rng, 2.0);
  model.M = model.M_RB + model.M_A;
  model.M_inverse = model.M.inverse();
  model.weight_n = 392.0;
  model.buoyancy_n = 400.0;
  model.r_bb_body_m = Eigen::Vector3d(0.01, 0.0, -0.03);
  return model;
}

// Diagonal masses, no coupling: the restoring and damping checks read one axis.
VehicleModel DiagonalModel(double weight_n, double buoyancy_n, const Eigen::Vector3d& r_bg_m,
                           const Eigen::Vector3d& r_bb_m) {
  VehicleModel model;
  model.mass_kg = 30.0;
  model.inertia_kgm2 = 0.27 * Eigen::Matrix3d::Identity();
  model.M_RB.diagonal() << 30, 30, 30, 0.27, 0.27, 0.27;
  model.M_A.diagonal() << 29, 29, 29, 0.87, 0.87, 1.54;
  model.M = model.M_RB + model.M_A;
  model.M_inverse = model.M.inverse();
  model.weight_n = weight_n;
  model.buoyancy_n = buoyancy_n;
  model.r_bg_body_m = r_bg_m;
  model.r_bb_body_m = r_bb_m;
  return model;
}

TEST(FossenDynamicsTest, CoriolisForcesDoNoWork) {
  std::mt19937 rng(20240601);
  for (int trial = 0; trial < 200; ++trial) {
    const VehicleModel model = CoupledModel(&rng);
    const Vector6d nu = RandomVector6(&rng, 3.0);
    const Vector6d c_rb = CoriolisRigidBody(model, nu);
    const Vector6d c_a = CoriolisAddedMass(model, nu);
    // Scale of the individual products, so the tolerance is relative to them.
    const double scale = nu.squaredNorm() * (model.M.norm() + 1.0) * nu.norm();
    EXPECT_NEAR(nu.dot(c_rb), 0.0, 1e-14 * scale) << "trial " << trial;
    EXPECT_NEAR(nu.dot(c_a), 0.0, 1e-14 * scale) << "trial " << trial;
    EXPECT_GT(c_rb.norm() + c_a.norm(), 1e-3) << "a zero C(nu) would pass trivially";
  }
}

// Fossen (2011) eq. 3.60: C_RB = [m S(nu2), -m S(nu2) S(r_g); m S(r_g) S(nu2), -S(I_o nu2)].
TEST(FossenDynamicsTest, RigidBodyCoriolisMatchesFossenEq360) {
  std::mt19937 rng(7);
  const VehicleModel model = CoupledModel(&rng);
  const double m = model.mass_kg;
  const Eigen::Matrix3d S_rg = Skew(model.r_bg_body_m);
  for (int trial = 0; trial < 50; ++trial) {
    const Vector6d nu = RandomVector6(&rng, 2.0);
    const Eigen::Vector3d nu2 = nu.tail<3>();
    Matrix6d C;
    C << m * Skew(nu2), -m * Skew(nu2) * S_rg, m * S_rg * Skew(nu2),
        -Skew(model.inertia_kgm2 * nu2);
    EXPECT_TRUE(CoriolisRigidBody(model, nu).isApprox(C * nu, 1e-12)) << "trial " << trial;
  }
}

// Fossen (2011) eq. 6.51 for a diagonal M_A = diag(a1..a6) (a_i = -X_u', -Y_v', ...).
TEST(FossenDynamicsTest, AddedMassCoriolisMatchesFossenDiagonalForm) {
  VehicleModel model;
  const double a1 = 1.0, a2 = 2.0, a3 = 3.0, a4 = 0.4, a5 = 0.5, a6 = 0.6;
  model.M_A.diagonal() << a1, a2, a3, a4, a5, a6;
  std::mt19937 rng(11);
  for (int trial = 0; trial < 50; ++trial) {
    const Vector6d nu = RandomVector6(&rng, 2.0);
    const double u = nu(0), v = nu(1), w = nu(2), p = nu(3), q = nu(4), r = nu(5);
    Matrix6d C;
    C << 0, 0, 0, 0, a3 * w, -a2 * v,
         0, 0, 0, -a3 * w, 0, a1 * u,
         0, 0, 0, a2 * v, -a1 * u, 0,
         0, a3 * w, -a2 * v, 0, a6 * r, -a5 * q,
         -a3 * w, 0, a1 * u, -a6 * r, 0, a4 * p,
         a2 * v, -a1 * u, 0, a5 * q, -a4 * p, 0;
    EXPECT_TRUE(CoriolisAddedMass(model, nu).isApprox(C * nu, 1e-12)) << "trial " << trial;
  }
}

TEST(FossenDynamicsTest, CoriolisIsLinearInTheMassMatrix) {
  std::mt19937 rng(3);
  const VehicleModel model = CoupledModel(&rng);
  const Vector6d nu = RandomVector6(&rng, 2.0);
  EXPECT_TRUE(CoriolisForSymmetricMass(model.M, nu)
                  .isApprox(CoriolisRigidBody(model, nu) + CoriolisAddedMass(model, nu), 1e-13));
}

TEST(FossenDynamicsTest, DampingPicksForwardOrBackwardByTheSignOfEachRowsVelocity) {
  VehicleModel model;
  model.D_L_forward.diagonal() << 1, 2, 3, 4, 5, 6;
  model.D_L_backward.diagonal() << 10, 20, 30, 40, 50, 60;
  // A coupling in row 0 read from the sway velocity: still row 0's (surge's) sense.
  model.D_L_forward(0, 1) = 0.5;
  model.D_L_backward(0, 1) = 7.0;
  model.D_Q_forward.diagonal() << 0.1, 0.2, 0.3, 0.4, 0.5, 0.6;
  model.D_Q_backward.diagonal() << 1, 2, 3, 4, 5, 6;
  Vector6d nu;
  nu << 2.0, -1.0, 0.5, -0.5, 0.0, -2.0;
  Vector6d expected;
  expected << 1 * 2.0 + 0.5 * -1.0 + 0.1 * 4.0,
              20 * -1.0 + 2 * -1.0,
              3 * 0.5 + 0.3 * 0.25,
              40 * -0.5 + 4 * -0.25,
              0.0,
              60 * -2.0 + 6 * -4.0;
  EXPECT_TRUE(Damping(model, nu).isApprox(expected, 1e-15)) << Damping(model, nu);

  nu(0) = -2.0;  // Surge reversed: row 0 now uses the backward matrices.
  EXPECT_DOUBLE_EQ(Damping(model, nu)(0), 10 * -2.0 + 7.0 * -1.0 + 1 * -4.0);
}

TEST(FossenDynamicsTest, QuadraticDampingCouplesThroughAbsoluteVelocity) {
  VehicleModel model;
  model.D_Q_forward(2, 0) = 3.0;  // heave drag from surge |u| u
  model.D_Q_backward = model.D_Q_forward;
  Vector6d nu = Vector6d::Zero();
  nu(0) = -2.0;
  EXPECT_DOUBLE_EQ(Damping(model, nu)(2), 3.0 * -4.0);
}

TEST(FossenDynamicsTest, NeutralVehicleWithCgAtCbHasNoRestoringAtAnyAttitude) {
  const Eigen::Vector3d r_m(0.01, -0.02, 0.03);
  const VehicleModel model = DiagonalModel(300.0, 300.0, r_m, r_m);
  EXPECT_EQ(Restoring(model, Eigen::Matrix3d::Identity()), Vector6d::Zero());
  std::mt19937 rng(5);
  for (int trial = 0; trial < 20; ++trial) {
    EXPECT_LT(Restoring(model, RandomRotation(&rng)).norm(), 1e-12);
  }
}

// Fossen (2011) eq. 4.6 in Euler angles, written out independently.
TEST(FossenDynamicsTest, RestoringMatchesFossenEq46AtAnyAttitude) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> angle(-3.0, 3.0), half(-1.5, 1.5);
  const double W = 290.0, B = 310.0;
  const Eigen::Vector3d r_g(0.01, -0.02, 0.03), r_b(-0.015, 0.005, -0.02);
  const VehicleModel model = DiagonalModel(W, B, r_g, r_b);
  for (int trial = 0; trial < 50; ++trial) {
    const double phi = angle(rng), theta = half(rng), psi = angle(rng);
    const Eigen::Matrix3d R_WB = QuaternionFromRollPitchYaw({phi, theta, psi}).toRotationMatrix();
    const double sph = std::sin(phi), cph = std::cos(phi);
    const double sth = std::sin(theta), cth = std::cos(theta);
    const double xg = r_g.x(), yg = r_g.y(), zg = r_g.z();
    const double xb = r_b.x(), yb = r_b.y(), zb = r_b.z();
    Vector6d g;
    g << (W - B) * sth,
         -(W - B) * cth * sph,
         -(W - B) * cth * cph,
         -(yg * W - yb * B) * cth * cph + (zg * W - zb * B) * cth * sph,
         (zg * W - zb * B) * sth + (xg * W - xb * B) * cth * cph,
         -(xg * W - xb * B) * cth * sph - (yg * W - yb * B) * sth;
    EXPECT_TRUE(Restoring(model, R_WB).isApprox(g, 1e-12)) << "trial " << trial;
  }
}

TEST(FossenDynamicsTest, HeavyVehicleSinksAndLightVehicleRises) {
  const VehicleModel heavy = DiagonalModel(310.0, 300.0, Eigen::Vector3d::Zero(),
                                           Eigen::Vector3d::Zero());
  const Vector6d a_heavy = BodyAcceleration(heavy, VehicleState{}, Vector6d::Zero());
  EXPECT_NEAR(a_heavy(2), 10.0 / heavy.M(2, 2), 1e-15);  // +w: down in NED
  EXPECT_NEAR(a_heavy.norm(), a_heavy(2), 1e-15);

  const VehicleModel light = DiagonalModel(290.0, 300.0, Eigen::Vector3d::Zero(),
                                           Eigen::Vector3d::Zero());
  EXPECT_NEAR(BodyAcceleration(light, VehicleState{}, Vector6d::Zero())(2),
              -10.0 / light.M(2, 2), 1e-15);
}

TEST(FossenDynamicsTest, CbAboveCgGivesRightingMomentsInRollAndPitch) {
  const double B = 300.0, zb = 0.0118;
  const VehicleModel model =
      DiagonalModel(B, B, Eigen::Vector3d::Zero(), Eigen::Vector3d(0.0, 0.0, -zb));
  for (double angle_rad : {0.2, -0.2, 1.0}) {
    VehicleState rolled;
    rolled.q_WB = QuaternionFromRollPitchYaw({angle_rad, 0.0, 0.0});
    const Vector6d a_roll = BodyAcceleration(model, rolled, Vector6d::Zero());
    EXPECT_NEAR(a_roll(3), -B * zb * std::sin(angle_rad) / model.M(3, 3), 1e-14);
    EXPECT_LT(a_roll(3) * angle_rad, 0.0) << "roll moment must oppose the roll";

    VehicleState pitched;
    pitched.q_WB = QuaternionFromRollPitchYaw({0.0, angle_rad, 0.0});
    const Vector6d a_pitch = BodyAcceleration(model, pitched, Vector6d::Zero());
    EXPECT_NEAR(a_pitch(4), -B * zb * std::sin(angle_rad) / model.M(4, 4), 1e-14);
    EXPECT_LT(a_pitch(4) * angle_rad, 0.0) << "pitch moment must oppose the pitch";
    EXPECT_NEAR(a_pitch.head<3>().norm() + a_roll.head<3>().norm(), 0.0, 1e-15);
  }
}

TEST(FossenDynamicsTest, CgBelowCentreAlsoRights) {
  const VehicleModel model = DiagonalModel(300.0, 300.0, Eigen::Vector3d(0.0, 0.0, 0.02),
                                           Eigen::Vector3d::Zero());
  VehicleState rolled;
  rolled.q_WB = QuaternionFromRollPitchYaw({0.3, 0.0, 0.0});
  EXPECT_LT(BodyAcceleration(model, rolled, Vector6d::Zero())(3), 0.0);
}

// The acceleration satisfies the equation of motion term by term.
TEST(FossenDynamicsTest, BodyAccelerationSatisfiesTheEquationOfMotion) {
  std::mt19937 rng(13);
  for (int trial = 0; trial < 50; ++trial) {
    VehicleModel model = CoupledModel(&rng);
    model.D_L_forward = RandomSpd(&rng, 1.0);
    model.D_L_backward = RandomSpd(&rng, 1.0);
    model.D_Q_forward = RandomSpd(&rng, 0.5);
    model.D_Q_backward = RandomSpd(&rng, 0.5);
    VehicleState state;
    state.q_WB = Eigen::Quaterniond(RandomRotation(&rng));
    state.nu_B = RandomVector6(&rng, 1.5);
    const Vector6d tau = RandomVector6(&rng, 50.0);
    const Vector6d nu_dot = BodyAcceleration(model, state, tau);
    const Vector6d lhs = model.M * nu_dot + CoriolisRigidBody(model, state.nu_B) +
                         CoriolisAddedMass(model, state.nu_B) + Damping(model, state.nu_B) +
                         Restoring(model, state.q_WB.toRotationMatrix());
    EXPECT_TRUE(lhs.isApprox(tau, 1e-10)) << "trial " << trial;
  }
}

TEST(FossenDynamicsTest, HullLinearDampingDecaysWithSpeedExceptAConstantYawTerm) {
  // Only the hull's linear damping, no mass coupling: HydrodynamicForce is d .* nu_r.
  VehicleModel model;
  model.has_hull = true;
  model.hull.linear_damping_diagonal << 1.0, 2.0, 3.0, 4.0, 5.0, 6.0;
  model.hull.speed_decay_s_per_m = 3.0;
  Vector6d nu = Vector6d::Zero();
  nu << 0.6, 0.0, 0.8, 0.0, 0.0, 0.5;  // |v_r| = 1 m/s
  const double decay = std::exp(-3.0);
  const Vector6d decaying = HydrodynamicForce(model, nu, 1026.0);
  EXPECT_NEAR(decaying(0), 1.0 * decay * 0.6, 1e-12);
  EXPECT_NEAR(decaying(2), 3.0 * 0.8, 1e-12);
  EXPECT_NEAR(decaying(5), 6.0 * decay * 0.5, 1e-12);
  model.hull.constant_yaw_damping = true;
  const Vector6d constant_yaw = HydrodynamicForce(model, nu, 1026.0);
  EXPECT_NEAR(constant_yaw(0), 1.0 * decay * 0.6, 1e-12);
  EXPECT_NEAR(constant_yaw(5), 6.0 * 0.5, 1e-12);
}

}  // namespace
}  // namespace bathyray
