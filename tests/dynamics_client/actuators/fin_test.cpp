// Fin lift (SubSim / Fossen): linear in the effective angle below stall, held beyond
// it, moment r x F, the flow's incidence (or Fossen's angle alone), and the angle's lag
// and limits.
#include "dynamics_client/actuators/fin.h"

#include <cmath>

#include <gtest/gtest.h>

namespace bathyray {
namespace {

constexpr double kRho = 1026.0;

FinModel Rudder() {
  FinModel f;
  f.name = "rudder";
  f.position_body_m = {-0.8, 0.0, 0.0};
  f.lift_direction_body = {0.0, -1.0, 0.0};
  f.area_m2 = 0.005;
  f.lift_slope_per_rad = 0.5;
  f.stall_angle_rad = 0.3;
  f.max_angle_rad = 0.5;
  f.max_rate_radps = 0.2;
  f.time_constant_s = 1.0;
  return f;
}

Vector6d Surge(double u) {
  Vector6d nu = Vector6d::Zero();
  nu(0) = u;
  return nu;
}

TEST(FinTest, LiftIsHalfRhoACLV2BelowStall) {
  const FinModel f = Rudder();
  const double delta = 0.1;
  const double u = 2.0;
  const Vector6d w = FinWrench(f, delta, Surge(u), kRho);
  const double q_a = 0.5 * kRho * 0.005 * u * u;
  EXPECT_NEAR(w(1), -q_a * 0.5 * delta, 1e-12);           // lift along (0, -1, 0)
  EXPECT_NEAR(w(0), -q_a * 0.5 * delta * delta, 1e-12);   // Fossen's fin drag
  EXPECT_NEAR(w(2), 0.0, 1e-15);
  // N = x F_y: a positive rudder yaws to starboard.
  EXPECT_NEAR(w(5), -0.8 * w(1), 1e-12);
  EXPECT_GT(w(5), 0.0);
}

TEST(FinTest, LiftHoldsBeyondStall) {
  const FinModel f = Rudder();
  EXPECT_DOUBLE_EQ(FinLiftCoefficient(f, 0.2), 0.1);
  EXPECT_DOUBLE_EQ(FinLiftCoefficient(f, 0.45), 0.5 * 0.3);
  EXPECT_DOUBLE_EQ(FinLiftCoefficient(f, -0.45), -0.5 * 0.3);
  const Vector6d at_stall = FinWrench(f, 0.3, Surge(1.5), kRho);
  const Vector6d beyond = FinWrench(f, 0.45, Surge(1.5), kRho);
  EXPECT_DOUBLE_EQ(beyond(1), at_stall(1));
}

TEST(FinTest, IncidenceFromYawRateOpposesTheTurn) {
  const FinModel f = Rudder();
  Vector6d nu = Surge(2.0);
  nu(5) = 0.2;  // turning to starboard: the tail swings to port
  const Vector6d w = FinWrench(f, 0.0, nu, kRho);
  // The fin sees alpha_e = -atan2(0.8 r, u) and pushes the tail back to starboard.
  const double alpha = -std::atan2(0.8 * 0.2, 2.0);
  const double u_e2 = 4.0 + 0.16 * 0.16;
  EXPECT_NEAR(w(1), -0.5 * kRho * 0.005 * u_e2 * 0.5 * alpha, 1e-12);
  EXPECT_LT(w(5), 0.0);
}

TEST(FinTest, IgnoringTheIncidenceLiftsWithTheFinAngleAlone) {
  FinModel f = Rudder();
  f.ignore_flow_incidence = true;
  Vector6d nu = Surge(2.0);
  nu(5) = 0.2;
  // Fossen's Y_r = -1/2 rho U^2 A C_L' delta, U the flow speed at the fin.
  const double u_e2 = 4.0 + 0.16 * 0.16;
  const Vector6d turning = FinWrench(f, 0.1, nu, kRho);
  EXPECT_NEAR(turning(1), -0.5 * kRho * 0.005 * u_e2 * 0.5 * 0.1, 1e-12);
  EXPECT_NEAR(turning(0), -0.5 * kRho * 0.005 * u_e2 * 0.5 * 0.1 * 0.1, 1e-12);
  // At zero angle the yaw rate gives no force: the fin does not damp the turn.
  EXPECT_EQ(FinWrench(f, 0.0, nu, kRho)(1), 0.0);
}

TEST(FinTest, AngleRateIsLaggedAndLimited) {
  const FinModel f = Rudder();
  EXPECT_DOUBLE_EQ(SaturateFinAngle(f, 0.9), 0.5);
  EXPECT_DOUBLE_EQ(SaturateFinAngle(f, -0.9), -0.5);
  EXPECT_DOUBLE_EQ(FinAngleRate(f, 0.0, 0.1), 0.1);   // (0.1 - 0) / 1 s
  EXPECT_DOUBLE_EQ(FinAngleRate(f, 0.0, 0.5), 0.2);   // rate limit
  EXPECT_DOUBLE_EQ(FinAngleRate(f, 0.4, -0.5), -0.2);
}

}  // namespace
}  // namespace bathyray
