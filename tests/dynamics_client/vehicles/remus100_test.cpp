// REMUS 100 (remus100.yaml, Fossen 2021): spheroid mass properties from the hull's
// dimensions, the steady surge at full propeller speed against the steady-state
// balance thrust = drag computed here independently of the plant, and a constant
// rudder's steady turning circle.
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "dynamics_client/dynamics/vehicle_plant.h"
#include "proto/message_file.h"

namespace bathyray {
namespace {

constexpr double kPi = std::numbers::pi;

const VehicleModel& Remus() {
  static const VehicleModel model = [] {
    v1::VehicleSpec spec;
    LoadMessageFile(std::string(BATHYRAY_SOURCE_DIR) + "/dynamics_client/vehicles/remus100.yaml",
                    &spec);
    return MakeVehicleModel(spec);
  }();
  return model;
}

VehicleState AtDepth(double z_m) {
  VehicleState s;
  s.p_WB_W_m = {0.0, 0.0, z_m};
  return s;
}

ActuatorCommands Full(double rudder_rad) {
  ActuatorCommands c;
  c.thruster = {1525.0};
  c.fin_angle_rad = {rudder_rad, 0.0};
  return c;
}

TEST(Remus100Test, SpheroidMassPropertiesFromDimensions) {
  const VehicleModel& m = Remus();
  const double a = 0.8, b = 0.095;
  const double mass = 4.0 / 3.0 * kPi * 1026.0 * a * b * b;
  EXPECT_NEAR(m.mass_kg, mass, 1e-9);
  EXPECT_NEAR(m.mass_kg, 31.03, 0.01);
  EXPECT_NEAR(m.weight_n, mass * 9.81, 1e-9);
  EXPECT_EQ(m.weight_n, m.buoyancy_n);
  // I_x about the CG 2/5 m b^2; about O (CG 0.02 m below) + m z_g^2 in pitch and yaw.
  EXPECT_NEAR(m.inertia_kgm2(0, 0), 0.4 * mass * b * b + mass * 0.02 * 0.02, 1e-12);
  EXPECT_NEAR(m.inertia_kgm2(2, 2), 0.2 * mass * (a * a + b * b), 1e-12);
  // Lamb's k1 for b/a = 0.11875 is about 0.025 (Fossen's Table for a 8.4:1 spheroid).
  EXPECT_GT(m.M_A(0, 0) / mass, 0.02);
  EXPECT_LT(m.M_A(0, 0) / mass, 0.04);
  EXPECT_GT(m.M_A(1, 1) / mass, 0.9);
  EXPECT_EQ(m.thrusters[0].name, "propeller");
  EXPECT_EQ(m.fins[0].name, "rudder");
  EXPECT_EQ(m.fins[1].name, "stern");
}

TEST(Remus100Test, FullPropellerSpeedReachesTheBalanceSurge) {
  const VehicleModel& model = Remus();
  const EnvironmentModel env;
  VehiclePlant plant(model, env, 1, AtDepth(20.0));
  for (int i = 0; i < 6000; ++i) plant.Step(Full(0.0), 0.01);  // 60 s
  const double u = plant.state().nu_B(0);

  // Independently: Fossen's propeller X = (1 - t) rho D^4 (K_T0 n^2 + (K_Tmax - K_T0) /
  // J_amax (0.944 u / D) n), n in rps, against the hull drag 1/2 rho u^2 C_d pi b^2 and
  // the low-speed damping (m + A11) / T_surge exp(-3 u) u.
  const double rho = 1026.0, D = 0.14, n = 1525.0 / 60.0, t_d = 0.1;
  const double k_t0 = 0.4566, k_tmax = 0.1798, j_max = 0.6632;
  const double b = 0.095;
  auto net = [&](double speed) {
    const double thrust = (1.0 - t_d) * rho * std::pow(D, 4) *
                          (k_t0 * n * n + (k_tmax - k_t0) / j_max * (0.944 * speed / D) * n);
    const double drag = 0.5 * rho * speed * speed * 0.42 * kPi * b * b +
                        model.M(0, 0) / 20.0 * std::exp(-3.0 * speed) * speed;
    return thrust - drag;
  };
  double lo = 0.0, hi = 5.0;
  for (int i = 0; i < 100; ++i) (net(0.5 * (lo + hi)) > 0.0 ? lo : hi) = 0.5 * (lo + hi);
  const double u_balance = 0.5 * (lo + hi);
  EXPECT_NEAR(u, u_balance, 0.02 * u_balance) << "balance " << u_balance;
  // Fossen's quoted figure, "2.5 m/s at 1525 rpm" (remus100.py), is the rounded value
  // of this balance (2.554 m/s, 2.1 % above it).
  EXPECT_NEAR(u, 2.5, 0.025 * 2.5);
  EXPECT_NEAR(plant.state().nu_B(1), 0.0, 0.01);
  // The propeller's torque heels it ~10 deg (K_prop against W z_g); it holds its depth
  // within a few cm/s.
  const Eigen::Vector3d v_W = plant.state().q_WB * plant.state().nu_B.head<3>();
  EXPECT_LT(std::abs(v_W.z()), 0.05);
  const Eigen::Vector3d rpy = plant.state().q_WB.toRotationMatrix().eulerAngles(2, 1, 0);
  std::printf("surge %.5f m/s (balance %.5f), yaw %.4f pitch %.4f roll %.4f rad, z %.3f m\n", u,
              u_balance, rpy(0), rpy(1), rpy(2), plant.state().p_WB_W_m.z());
}

// Algebraic (Kasa) least-squares circle through points: returns centre and radius.
Eigen::Vector3d FitCircle(const std::vector<Eigen::Vector2d>& points) {
  Eigen::MatrixXd A(points.size(), 3);
  Eigen::VectorXd rhs(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Index k = static_cast<Eigen::Index>(i);
    A(k, 0) = 2.0 * points[i].x();
    A(k, 1) = 2.0 * points[i].y();
    A(k, 2) = 1.0;
    rhs(k) = points[i].squaredNorm();
  }
  const Eigen::Vector3d s = A.colPivHouseholderQr().solve(rhs);
  return {s(0), s(1), std::sqrt(s(2) + s(0) * s(0) + s(1) * s(1))};
}

TEST(Remus100Test, ConstantRudderGivesASteadyTurningCircle) {
  const VehicleModel& model = Remus();
  const EnvironmentModel env;
  VehiclePlant plant(model, env, 1, AtDepth(20.0));
  const double dt = 0.01;
  const ActuatorCommands c = Full(15.0 * kPi / 180.0);
  for (int i = 0; i < 10000; ++i) plant.Step(c, dt);  // 100 s of transient
  const double r = plant.state().nu_B(5);
  ASSERT_GT(r, 0.0) << "a positive rudder turns to starboard";
  const double period_s = 2.0 * kPi / r;
  std::vector<Eigen::Vector2d> first, second;
  const int per_turn = static_cast<int>(period_s / dt);
  for (int i = 0; i < 2 * per_turn; ++i) {
    plant.Step(c, dt);
    const Eigen::Vector2d p = plant.state().p_WB_W_m.head<2>();
    (i < per_turn ? first : second).push_back(p);
  }
  const Eigen::Vector3d c1 = FitCircle(first);
  const Eigen::Vector3d c2 = FitCircle(second);
  const double radius = c1(2);
  EXPECT_GT(radius, 2.0);
  EXPECT_LT(radius, 100.0);
  EXPECT_NEAR(c2(2), radius, 0.01 * radius);
  EXPECT_LT((c2.head<2>() - c1.head<2>()).norm(), 0.01 * radius);
  // Every point of a turn on the fitted circle.
  for (const auto& p : second) {
    ASSERT_NEAR((p - c2.head<2>()).norm(), c2(2), 0.01 * radius);
  }
  // Steady turn: R = U / r with U the speed over ground.
  const Eigen::Vector3d v_W = plant.state().q_WB * plant.state().nu_B.head<3>();
  const double yaw_rate = (plant.state().q_WB * plant.state().nu_B.tail<3>()).z();
  EXPECT_NEAR(v_W.head<2>().norm() / yaw_rate, radius, 0.01 * radius);
  std::printf("turning circle: radius %.3f m, period %.2f s, depth change %.3f m\n", radius,
              period_s, plant.state().p_WB_W_m.z() - 20.0);
}

}  // namespace
}  // namespace bathyray
