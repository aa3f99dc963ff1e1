#include "dynamics_client/actuators/affine_thruster.h"
#include "dynamics_client/dynamics/thruster_allocation.h"

#include <array>
#include <limits>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

namespace bathyray {
namespace {

ThrusterModel SurgeThruster(double y_m, double torque_sign) {
  ThrusterModel t;
  t.name = y_m < 0 ? "port" : "starboard";
  t.position_body_m = Eigen::Vector3d(-0.4, y_m, 0.0);
  t.direction_body = Eigen::Vector3d::UnitX();
  t.torque_axis_body = Eigen::Vector3d::UnitX();
  t.thrust_coeff_forward_n_per_rpm2 = 1e-5;
  t.thrust_coeff_backward_n_per_rpm2 = 2e-5;
  t.torque_coeff_forward_nm_per_rpm2 = torque_sign * 1e-7;
  t.torque_coeff_backward_nm_per_rpm2 = torque_sign * 3e-7;
  return t;
}

TEST(AffineThrusterTest, ForwardThrustUsesForwardCoefficients) {
  ThrusterModel t = SurgeThruster(0.0, 0.0);
  t.position_body_m.setZero();
  const Vector6d wrench = ThrusterWrench(t, 1000.0);
  Vector6d expected = Vector6d::Zero();
  expected(0) = 1e-5 * 1000.0 * 1000.0;  // 10 N
  EXPECT_TRUE(wrench.isApprox(expected, 1e-15)) << wrench.transpose();
}

TEST(AffineThrusterTest, BackwardThrustUsesBackwardCoefficientsAndReverses) {
  ThrusterModel t = SurgeThruster(0.0, 1.0);
  t.position_body_m.setZero();
  const Vector6d wrench = ThrusterWrench(t, -1000.0);
  EXPECT_DOUBLE_EQ(wrench(0), -2e-5 * 1e6);  // -20 N
  EXPECT_DOUBLE_EQ(wrench(3), -3e-7 * 1e6);  // C_Q |n| n with the backward C_Q
  EXPECT_DOUBLE_EQ(ThrusterWrench(t, 1000.0)(3), 1e-7 * 1e6);
  EXPECT_EQ(ThrusterWrench(t, 0.0), Vector6d::Zero());
}

TEST(AffineThrusterTest, ThrustIsQuadraticInRpm) {
  const ThrusterModel t = SurgeThruster(0.0, 0.0);
  EXPECT_DOUBLE_EQ(ThrusterWrench(t, 400.0)(0), 4.0 * ThrusterWrench(t, 200.0)(0));
  EXPECT_DOUBLE_EQ(ThrusterWrench(t, -400.0)(0), 4.0 * ThrusterWrench(t, -200.0)(0));
}

TEST(AffineThrusterTest, RpmIsSaturatedToMaxRpm) {
  ThrusterModel t = SurgeThruster(0.0, 1.0);
  t.max_rpm = 500.0;
  EXPECT_EQ(ThrusterWrench(t, 1000.0), ThrusterWrench(t, 500.0));
  EXPECT_EQ(ThrusterWrench(t, -1e9), ThrusterWrench(t, -500.0));
  EXPECT_DOUBLE_EQ(ThrusterWrench(t, 1000.0)(0), 1e-5 * 500.0 * 500.0);
  EXPECT_NE(ThrusterWrench(t, 499.0), ThrusterWrench(t, 500.0));
  t.max_rpm = 0.0;  // unlimited
  EXPECT_DOUBLE_EQ(ThrusterWrench(t, 1000.0)(0), 1e-5 * 1e6);
}

TEST(AffineThrusterTest, OffsetThrusterAddsTheMomentOfItsForce) {
  ThrusterModel t;
  t.name = "offset";
  t.position_body_m = Eigen::Vector3d(0.1, 0.2, 0.3);
  t.direction_body = Eigen::Vector3d(0.0, 0.6, 0.8);
  t.thrust_coeff_forward_n_per_rpm2 = 1e-6;
  t.thrust_coeff_backward_n_per_rpm2 = 1e-6;
  const double T_n = 1e-6 * 2000.0 * 2000.0;  // 4 N
  const Vector6d wrench = ThrusterWrench(t, 2000.0);
  const double Fy = 0.6 * T_n, Fz = 0.8 * T_n;
  // r x F with r = (0.1, 0.2, 0.3), F = (0, Fy, Fz), by hand.
  Vector6d expected;
  expected << 0.0, Fy, Fz, 0.2 * Fz - 0.3 * Fy, -0.1 * Fz, 0.1 * Fy;
  EXPECT_TRUE(wrench.isApprox(expected, 1e-14)) << wrench.transpose();
}

TEST(AffineThrusterTest, PortThrusterAheadYawsToStarboard) {
  // Thrust forward from the port side (y < 0) turns the bow to starboard: +r in FRD.
  const ThrusterModel port = SurgeThruster(-0.25, 0.0);
  EXPECT_GT(ThrusterWrench(port, 800.0)(5), 0.0);
  EXPECT_DOUBLE_EQ(ThrusterWrench(port, 800.0)(5), 0.25 * 1e-5 * 800.0 * 800.0);
}

TEST(AffineThrusterTest, SymmetricCounterRotatingSurgePairGivesNoMoment) {
  VehicleModel model;
  model.name = "pair";
  model.thrusters = {SurgeThruster(-0.25, 1.0), SurgeThruster(0.25, -1.0)};
  for (double n : {300.0, 1000.0, -700.0}) {
    const std::array<double, 2> rpm{n, n};
    const Vector6d wrench = TotalThrusterWrench(model, rpm);
    EXPECT_NEAR(wrench.tail<3>().norm(), 0.0, 1e-15) << "n = " << n;
    EXPECT_DOUBLE_EQ(wrench(0), 2.0 * ThrusterWrench(model.thrusters[0], n)(0));
    EXPECT_NE(wrench(0), 0.0);
  }
}

TEST(AffineThrusterTest, TotalWrenchFollowsModelOrder) {
  VehicleModel model;
  model.name = "three";
  ThrusterModel vertical = SurgeThruster(0.0, 0.0);
  vertical.name = "vertical";
  vertical.direction_body = Eigen::Vector3d::UnitZ();
  vertical.position_body_m = Eigen::Vector3d(0.3, 0.0, 0.0);
  model.thrusters = {SurgeThruster(-0.25, 1.0), SurgeThruster(0.25, -1.0), vertical};
  const std::vector<double> rpm{100.0, -400.0, 900.0};
  const Vector6d expected = ThrusterWrench(model.thrusters[0], 100.0) +
                            ThrusterWrench(model.thrusters[1], -400.0) +
                            ThrusterWrench(model.thrusters[2], 900.0);
  EXPECT_TRUE(TotalThrusterWrench(model, rpm).isApprox(expected, 1e-15));
  const std::vector<double> only_vertical{0.0, 0.0, 900.0};
  EXPECT_EQ(TotalThrusterWrench(model, only_vertical), ThrusterWrench(vertical, 900.0));
  EXPECT_GT(TotalThrusterWrench(model, only_vertical)(2), 0.0);
  const std::vector<double> swapped{900.0, -400.0, 100.0};
  EXPECT_FALSE(TotalThrusterWrench(model, swapped).isApprox(expected, 1e-3));
}

TEST(AffineThrusterTest, RejectsWrongCountAndNonFiniteRpm) {
  VehicleModel model;
  model.name = "pair";
  model.thrusters = {SurgeThruster(-0.25, 1.0), SurgeThruster(0.25, -1.0)};
  const std::vector<double> one{100.0};
  EXPECT_THROW(TotalThrusterWrench(model, one), std::invalid_argument);
  const std::vector<double> nan_rpm{100.0, std::numeric_limits<double>::quiet_NaN()};
  EXPECT_THROW(TotalThrusterWrench(model, nan_rpm), std::invalid_argument);
}

}  // namespace
}  // namespace bathyray
