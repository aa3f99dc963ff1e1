#include "dynamics_client/sensors/internal/imu.h"

#include <gtest/gtest.h>

#include <cmath>

#include "proto/proto_conversions.h"
#include "tests/dynamics_client/sensors/internal/test_motion.h"

namespace bathyray {
namespace {

using testing_internal::kDeg;
using testing_internal::MotionAt;

void ExpectVectorNear(const Eigen::Vector3d& actual, const Eigen::Vector3d& expected, double tol) {
  EXPECT_NEAR(actual.x(), expected.x(), tol);
  EXPECT_NEAR(actual.y(), expected.y(), tol);
  EXPECT_NEAR(actual.z(), expected.z(), tol);
}

TEST(ImuTest, LevelAtRestReadsMinusGravityInFrdAndNoRotation) {
  ImuSensor imu(v1::ImuSpec(), 1);
  ImuReading reading;
  ASSERT_TRUE(imu.Sample(MotionAt(0.0, {0, 0, 10}), &reading));
  ExpectVectorNear(reading.f_S_mps2, Eigen::Vector3d(0, 0, -9.81), 1e-12);
  ExpectVectorNear(reading.w_S_radps, Eigen::Vector3d::Zero(), 0.0);
}

TEST(ImuTest, TiltedAtRestReadsTheRotatedGravityReaction) {
  // f_B = -R_WB^T (0, 0, g) = g (sin(theta), -sin(phi) cos(theta), -cos(phi) cos(theta)).
  const double g = 9.81;
  for (const auto& [roll, pitch, yaw] :
       {std::tuple{90.0, 0.0, 0.0}, std::tuple{0.0, 30.0, 45.0}, std::tuple{-20.0, -10.0, 170.0}}) {
    ImuSensor imu(v1::ImuSpec(), 1);
    ImuReading reading;
    ASSERT_TRUE(imu.Sample(MotionAt(0.0, {0, 0, 10}, roll * kDeg, pitch * kDeg, yaw * kDeg),
                           &reading));
    const double phi = roll * kDeg, theta = pitch * kDeg;
    ExpectVectorNear(reading.f_S_mps2,
                     g * Eigen::Vector3d(std::sin(theta), -std::sin(phi) * std::cos(theta),
                                         -std::cos(phi) * std::cos(theta)),
                     1e-12);
  }
}

TEST(ImuTest, FreeFallReadsZeroSpecificForce) {
  TrueMotion motion = MotionAt(0.0, {0, 0, 10});
  motion.nu_dot_B << 0, 0, 9.81, 0, 0, 0;
  ImuSensor imu(v1::ImuSpec(), 1);
  ImuReading reading;
  ASSERT_TRUE(imu.Sample(motion, &reading));
  ExpectVectorNear(reading.f_S_mps2, Eigen::Vector3d::Zero(), 1e-12);
}

TEST(ImuTest, SteadyTurnReadsCentripetalAccelerationAndYawRate) {
  // Surge u, yaw rate r (turning to starboard): a_B = w x v = (0, r u, 0), towards the
  // centre of the circle on the starboard side.
  const double u = 1.5, r = 0.2;
  TrueMotion motion = MotionAt(3.0, {0, 0, 10});
  motion.nu_B << u, 0, 0, 0, 0, r;
  ImuSensor imu(v1::ImuSpec(), 1);
  ImuReading reading;
  ASSERT_TRUE(imu.Sample(motion, &reading));
  ExpectVectorNear(reading.f_S_mps2, Eigen::Vector3d(0, r * u, -9.81), 1e-12);
  ExpectVectorNear(reading.w_S_radps, Eigen::Vector3d(0, 0, r), 1e-15);
}

TEST(ImuTest, LeverArmAddsCentripetalAndTangentialTerms) {
  // Spinning about z at rate r with angular acceleration a, sensor 1 m forward:
  // w x (w x r) = (-r^2, 0, 0), w' x r = (0, a, 0).
  const double rate = 0.5, accel = 0.1;
  TrueMotion motion = MotionAt(0.0, {0, 0, 10});
  motion.nu_B << 0, 0, 0, 0, 0, rate;
  motion.nu_dot_B << 0, 0, 0, 0, 0, accel;
  v1::ImuSpec spec;
  ToProto(MakeTransform({1, 0, 0}, Eigen::Quaterniond::Identity()), spec.mutable_mount_body());
  ImuReading reading;
  ImuSensor without(spec, 1);
  ASSERT_TRUE(without.Sample(motion, &reading));
  ExpectVectorNear(reading.f_S_mps2, Eigen::Vector3d(0, 0, -9.81), 1e-12);
  spec.set_lever_arm_acceleration(true);
  ImuSensor with(spec, 1);
  ASSERT_TRUE(with.Sample(motion, &reading));
  ExpectVectorNear(reading.f_S_mps2, Eigen::Vector3d(-rate * rate, accel, -9.81), 1e-12);
}

TEST(ImuTest, MountRotationExpressesReadingsInTheSensorFrame) {
  // S yawed +90 deg in B: S's x is B's y, S's y is B's -x.
  v1::ImuSpec spec;
  ToProto(MakeTransform({0, 0, 0}, QuaternionFromRollPitchYaw({0, 0, 90 * kDeg})),
          spec.mutable_mount_body());
  TrueMotion motion = MotionAt(0.0, {0, 0, 10});
  motion.nu_B << 0, 0, 0, 0.1, 0.2, 0.3;
  motion.nu_dot_B << 1.0, 2.0, 0, 0, 0, 0;
  ImuSensor imu(spec, 1);
  ImuReading reading;
  ASSERT_TRUE(imu.Sample(motion, &reading));
  ExpectVectorNear(reading.w_S_radps, Eigen::Vector3d(0.2, -0.1, 0.3), 1e-12);
  ExpectVectorNear(reading.f_S_mps2, Eigen::Vector3d(2.0, -1.0, -9.81), 1e-12);
}

TEST(ImuTest, AccelerometerAndGyroscopeHaveTheirOwnErrorModels) {
  v1::ImuSpec spec;
  spec.mutable_accelerometer()->set_bias(0.05);
  spec.mutable_gyroscope()->set_dropout_probability(1.0);
  ImuSensor imu(spec, 1);
  ImuReading reading;
  EXPECT_FALSE(imu.Sample(MotionAt(0.0, {0, 0, 10}), &reading));
  EXPECT_TRUE(reading.accelerometer_valid);
  EXPECT_FALSE(reading.gyroscope_valid);
  ExpectVectorNear(reading.f_S_mps2, Eigen::Vector3d(0.05, 0.05, -9.76), 1e-12);
}

}  // namespace
}  // namespace bathyray
