// Thruster models against their equations (NEPTUNE eqs. 3-10, SubSim's DC motor and
// lookup table): values at chosen points computed here independently, exact step
// responses of the dynamic models, and steady-state inverses that round-trip.
#include "dynamics_client/actuators/thruster.h"

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "dynamics_client/actuators/axial_flow_thruster.h"
#include "dynamics_client/actuators/bilinear_thruster.h"
#include "dynamics_client/actuators/dc_motor.h"
#include "dynamics_client/actuators/thrust_lookup_table.h"

namespace bathyray {
namespace {

constexpr double kRho = 1026.0;
constexpr double kPi = std::numbers::pi;

ThrusterModel Affine() {
  ThrusterModel t;
  t.name = std::string("affine");
  t.thrust_coeff_forward_n_per_rpm2 = 2e-5;
  t.thrust_coeff_backward_n_per_rpm2 = 1e-5;
  t.torque_coeff_forward_nm_per_rpm2 = 1e-7;
  t.torque_coeff_backward_nm_per_rpm2 = 1e-7;
  t.torque_axis_body = Eigen::Vector3d::UnitX();
  return t;
}

ThrusterModel Bilinear() {
  ThrusterModel t = Affine();
  t.kind = ThrusterKind::kBilinear;
  t.bilinear.speed_coeff_forward_n_per_rpm_mps = 0.01;
  t.bilinear.speed_coeff_backward_n_per_rpm_mps = 0.004;
  return t;
}

ThrusterModel AxialFlow(bool model3) {
  ThrusterModel t;
  t.name = std::string("axial");
  t.kind = ThrusterKind::kAxialFlow;
  AxialFlowParams& p = t.axial_flow;
  p.speed_commanded = model3;
  p.k1_per_s = -2.0;
  p.k2_radps2_per_v = 8.0;
  p.ka_per_kgm2 = 50.0;
  p.gamma_per_kg = 0.5;
  p.delta_kg_per_m = 3.0;
  p.blade_radius_m = 0.05;
  p.pitch_angle_rad = 0.5;
  p.duct_area_m2 = 0.004;
  p.lift_coeff_max = 1.0;
  p.drag_coeff_max = 0.3;
  return t;
}

// Integrates a thruster's own states under a constant command with classical RK4.
std::vector<double> Integrate(const ThrusterModel& t, double command, double axial_speed_mps,
                              double duration_s, double dt_s) {
  const int n = ThrusterStateSize(t);
  std::vector<double> x(static_cast<std::size_t>(n), 0.0);
  std::vector<double> k1(x.size()), k2(x.size()), k3(x.size()), k4(x.size()), s(x.size());
  const int steps = static_cast<int>(std::lround(duration_s / dt_s));
  for (int step = 0; step < steps; ++step) {
    EvaluateThruster(t, x.data(), command, axial_speed_mps, kRho, k1.data());
    for (std::size_t i = 0; i < x.size(); ++i) s[i] = x[i] + 0.5 * dt_s * k1[i];
    EvaluateThruster(t, s.data(), command, axial_speed_mps, kRho, k2.data());
    for (std::size_t i = 0; i < x.size(); ++i) s[i] = x[i] + 0.5 * dt_s * k2[i];
    EvaluateThruster(t, s.data(), command, axial_speed_mps, kRho, k3.data());
    for (std::size_t i = 0; i < x.size(); ++i) s[i] = x[i] + dt_s * k3[i];
    EvaluateThruster(t, s.data(), command, axial_speed_mps, kRho, k4.data());
    for (std::size_t i = 0; i < x.size(); ++i) {
      x[i] += dt_s / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    }
  }
  return x;
}

TEST(ThrusterTest, AffineHasNoStatesAndFollowsEquation4) {
  const ThrusterModel t = Affine();
  EXPECT_EQ(ThrusterStateSize(t), 0);
  EXPECT_EQ(ThrusterCommandUnit(t), "rpm");
  const ThrusterOutput fwd = EvaluateThruster(t, nullptr, 1000.0, 0.0, kRho, nullptr);
  EXPECT_DOUBLE_EQ(fwd.thrust_n, 2e-5 * 1000.0 * 1000.0);
  EXPECT_DOUBLE_EQ(fwd.torque_nm, 1e-7 * 1e6);
  const ThrusterOutput back = EvaluateThruster(t, nullptr, -1000.0, 0.0, kRho, nullptr);
  EXPECT_DOUBLE_EQ(back.thrust_n, -1e-5 * 1e6);
}

TEST(ThrusterTest, BilinearFollowsEquation3BothWays) {
  const ThrusterModel t = Bilinear();
  // T = C_T |n| n - C_Tv |n| v.
  EXPECT_DOUBLE_EQ(BilinearThrust(t, 1200.0, 1.5), 2e-5 * 1200.0 * 1200.0 - 0.01 * 1200.0 * 1.5);
  EXPECT_DOUBLE_EQ(BilinearThrust(t, -800.0, 0.5), -1e-5 * 800.0 * 800.0 - 0.004 * 800.0 * 0.5);
  EXPECT_DOUBLE_EQ(BilinearThrust(t, 1200.0, 0.0), 2e-5 * 1200.0 * 1200.0);
  for (const double thrust : {-5.0, 0.0, 3.0, 20.0}) {
    for (const double v : {0.0, 0.7, 2.0}) {
      const double n = BilinearRpmForThrust(t, thrust, v);
      EXPECT_NEAR(BilinearThrust(t, n, v), thrust, 1e-9) << "T " << thrust << " v " << v;
      EXPECT_NEAR(ThrusterCommandForThrust(t, thrust, v, kRho), n, 1e-9);
    }
  }
}

TEST(ThrusterTest, SaturationClampsTheCommand) {
  ThrusterModel t = Bilinear();
  t.max_rpm = 1500.0;
  EXPECT_DOUBLE_EQ(SaturateThrusterCommand(t, 2000.0), 1500.0);
  EXPECT_DOUBLE_EQ(SaturateThrusterCommand(t, -2000.0), -1500.0);
  // An unreachable thrust maps to the limit.
  EXPECT_DOUBLE_EQ(ThrusterCommandForThrust(t, 1e4, 0.0, kRho), 1500.0);
}

TEST(ThrusterTest, SpeedLagIsFirstOrder) {
  ThrusterModel t = Affine();
  t.speed_time_constant_s = 0.8;
  ASSERT_EQ(ThrusterStateSize(t), 1);
  const double n_c = 1200.0;
  for (const double time_s : {0.4, 0.8, 2.0}) {
    const auto x = Integrate(t, n_c, 0.0, time_s, 1e-3);
    EXPECT_NEAR(x[0], n_c * (1.0 - std::exp(-time_s / 0.8)), 1e-6) << time_s;
  }
}

TEST(ThrusterTest, Model1StepResponseIsTanh) {
  ThrusterModel t = Affine();
  t.kind = ThrusterKind::kDynamicModel1;
  t.model1.alpha_per_rad = 0.02;
  t.model1.beta_per_kgm2 = 40.0;
  ASSERT_EQ(ThrusterStateSize(t), 1);
  EXPECT_EQ(ThrusterCommandUnit(t), "N m");
  const double q = 0.5;
  // omega' = beta Q - alpha omega^2 from rest: omega = w_ss tanh(t sqrt(alpha beta Q)).
  const double w_ss = std::sqrt(40.0 * q / 0.02);
  const double rate = std::sqrt(0.02 * 40.0 * q);
  for (const double time_s : {0.2, 1.0, 5.0}) {
    const auto x = Integrate(t, q, 0.0, time_s, 1e-4);
    EXPECT_NEAR(x[0], w_ss * std::tanh(rate * time_s), 1e-6 * w_ss) << time_s;
  }
  const double n_ss_rpm = w_ss * 30.0 / kPi;
  EXPECT_NEAR(SteadyStateThrust(t, q, 0.0, kRho), 2e-5 * n_ss_rpm * n_ss_rpm, 1e-9);
  EXPECT_NEAR(ThrusterCommandForThrust(t, SteadyStateThrust(t, q, 0.0, kRho), 0.0, kRho), q,
              1e-12);
}

TEST(ThrusterTest, AxialFlowBladeForcesFollowEquations8To10) {
  const AxialFlowParams p = AxialFlow(false).axial_flow;
  const double omega = 150.0;
  const double v_p = 1.2;
  const double v_t = 0.7 * 0.05 * omega;
  const double theta = std::atan2(v_p, v_t);
  const double alpha = 0.5 - theta;
  const double v2 = v_p * v_p + v_t * v_t;
  const double lift = 0.5 * kRho * 0.004 * v2 * 1.0 * std::sin(2.0 * alpha);
  const double drag = 0.5 * kRho * 0.004 * v2 * 0.3 * (1.0 - std::cos(2.0 * alpha));
  const BladeForces f = AxialFlowBladeForces(p, omega, v_p, kRho);
  EXPECT_NEAR(f.thrust_n, lift * std::cos(theta) - drag * std::sin(theta), 1e-12);
  EXPECT_NEAR(f.torque_nm, 0.7 * 0.05 * (lift * std::sin(theta) + drag * std::cos(theta)), 1e-12);
  // Reversed propeller: odd symmetry.
  const BladeForces r = AxialFlowBladeForces(p, -omega, -v_p, kRho);
  EXPECT_DOUBLE_EQ(r.thrust_n, -f.thrust_n);
  EXPECT_DOUBLE_EQ(r.torque_nm, -f.torque_nm);
  // Eq. 7.
  EXPECT_DOUBLE_EQ(AxialFlowDot(p, 10.0, 1.2), 0.5 * 10.0 - 0.5 * 3.0 * 1.2 * 1.2);
  // Eq. 6.
  EXPECT_DOUBLE_EQ(AxialFlowOmegaDot(p, 100.0, 12.0, 0.2), -2.0 * 100.0 + 8.0 * 12.0 - 50.0 * 0.2);
}

TEST(ThrusterTest, AxialFlowModel2And3SettleOnTheirSteadyStateAndInvert) {
  for (const bool model3 : {false, true}) {
    const ThrusterModel t = AxialFlow(model3);
    ASSERT_EQ(ThrusterStateSize(t), model3 ? 1 : 2);
    EXPECT_EQ(ThrusterCommandUnit(t), model3 ? "rpm" : "V");
    const double command = model3 ? 1400.0 : 12.0;
    const auto x = Integrate(t, command, 0.0, 60.0, 1e-3);
    const ThrusterOutput out = EvaluateThruster(t, x.data(), command, 0.0, kRho, nullptr);
    const double steady = SteadyStateThrust(t, command, 0.0, kRho);
    EXPECT_GT(steady, 0.0);
    EXPECT_NEAR(out.thrust_n, steady, 1e-6 * steady) << (model3 ? "model 3" : "model 2");
    // At rest, eq. 7: T = delta v_p |v_p|.
    EXPECT_NEAR(out.thrust_n, 3.0 * out.axial_flow_mps * out.axial_flow_mps, 1e-6 * steady);
    const double back = ThrusterCommandForThrust(t, steady, 0.0, kRho);
    EXPECT_NEAR(back, command, 1e-6 * command);
  }
}

DcMotorParams Motor() {
  // Overdamped: JL s^2 + (JR + bL) s + (bR + K^2) has two real roots.
  DcMotorParams m;
  m.inertia_kgm2 = 0.01;
  m.damping_nms_per_rad = 0.1;
  m.inductance_h = 0.5;
  m.resistance_ohm = 1.0;
  m.emf_constant_vs_per_rad = 0.01;
  return m;
}

TEST(ThrusterTest, DcMotorStepResponseMatchesItsTransferFunction) {
  ThrusterModel t = Affine();
  t.has_dc_motor = true;
  t.dc_motor = Motor();
  ASSERT_EQ(ThrusterStateSize(t), 2);
  EXPECT_EQ(ThrusterCommandUnit(t), "V");
  const double J = 0.01, b = 0.1, L = 0.5, R = 1.0, K = 0.01, V = 12.0;
  // omega(s) = K / (a2 s^2 + a1 s + a0) * V / s.
  const double a2 = J * L, a1 = J * R + b * L, a0 = b * R + K * K;
  const double disc = std::sqrt(a1 * a1 - 4.0 * a2 * a0);
  const double s1 = (-a1 + disc) / (2.0 * a2);
  const double s2 = (-a1 - disc) / (2.0 * a2);
  const double w_ss = K * V / a0;
  EXPECT_NEAR(DcMotorNoLoadSpeed(t.dc_motor, V), w_ss, 1e-12);
  for (const double time_s : {0.02, 0.1, 0.5, 2.0}) {
    const double expected =
        w_ss * (1.0 + (s2 * std::exp(s1 * time_s) - s1 * std::exp(s2 * time_s)) / (s1 - s2));
    const auto x = Integrate(t, V, 0.0, time_s, 1e-5);
    EXPECT_NEAR(x[1], expected, 1e-7 * w_ss) << time_s;
  }
}

TEST(ThrusterTest, DcMotorDrivenThrusterInvertsThroughTheMotor) {
  ThrusterModel t = Affine();
  t.has_dc_motor = true;
  t.dc_motor = Motor();
  t.dc_motor.emf_constant_vs_per_rad = 0.5;
  t.dc_motor.load_torque_coeff_nm_per_rpm2 = 1e-7;
  const double thrust = 8.0;
  const double volts = ThrusterCommandForThrust(t, thrust, 0.0, kRho);
  EXPECT_NEAR(SteadyStateThrust(t, volts, 0.0, kRho), thrust, 1e-8);
  const auto x = Integrate(t, volts, 0.0, 30.0, 1e-4);
  const ThrusterOutput out = EvaluateThruster(t, x.data(), volts, 0.0, kRho, nullptr);
  EXPECT_NEAR(out.thrust_n, thrust, 1e-6);
  // i = (b omega + c |n| n) / K.
  const double omega = out.rpm * kPi / 30.0;
  EXPECT_NEAR(out.motor_current_a, (0.1 * omega + 1e-7 * out.rpm * out.rpm) / 0.5, 1e-6);
}

TEST(ThrusterTest, LookupTableInterpolatesAndClamps) {
  const std::vector<double> xs = {-1000.0, 0.0, 500.0, 1500.0};
  const std::vector<double> ys = {-8.0, 0.0, 2.0, 20.0};
  EXPECT_DOUBLE_EQ(InterpolateClamped(xs, ys, 250.0), 1.0);
  EXPECT_DOUBLE_EQ(InterpolateClamped(xs, ys, 1000.0), 11.0);
  EXPECT_DOUBLE_EQ(InterpolateClamped(xs, ys, -500.0), -4.0);
  EXPECT_DOUBLE_EQ(InterpolateClamped(xs, ys, 500.0), 2.0);
  EXPECT_DOUBLE_EQ(InterpolateClamped(xs, ys, 5000.0), 20.0);
  EXPECT_DOUBLE_EQ(InterpolateClamped(xs, ys, -5000.0), -8.0);
  EXPECT_DOUBLE_EQ(InverseInterpolateClamped(xs, ys, 11.0), 1000.0);
  EXPECT_DOUBLE_EQ(InverseInterpolateClamped(xs, ys, 99.0), 1500.0);
  EXPECT_DOUBLE_EQ(InverseInterpolateClamped(xs, ys, -99.0), -1000.0);

  ThrusterModel t;
  t.kind = ThrusterKind::kLookupTable;
  t.lookup_table.command = xs;
  t.lookup_table.thrust_n = ys;
  EXPECT_DOUBLE_EQ(EvaluateThruster(t, nullptr, 1000.0, 0.0, kRho, nullptr).thrust_n, 11.0);
  EXPECT_DOUBLE_EQ(ThrusterCommandForThrust(t, -4.0, 0.0, kRho), -500.0);
}

}  // namespace
}  // namespace bathyray
