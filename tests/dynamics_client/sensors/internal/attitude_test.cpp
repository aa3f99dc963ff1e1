#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <tuple>

#include "dynamics_client/sensors/internal/ahrs.h"
#include "dynamics_client/sensors/internal/compass.h"
#include "dynamics_client/sensors/internal/inclinometer.h"
#include "proto/proto_conversions.h"
#include "tests/dynamics_client/sensors/internal/test_motion.h"

namespace bathyray {
namespace {

using testing_internal::kDeg;
using testing_internal::MotionAt;

TEST(InclinometerTest, ReadsRollAndPitchOfTheBody) {
  for (const auto& [roll, pitch, yaw] :
       {std::tuple{0.0, 0.0, 0.0}, std::tuple{12.0, -7.0, 100.0}, std::tuple{-45.0, 30.0, -170.0}}) {
    InclinometerSensor sensor(v1::InclinometerSpec(), 1);
    InclinometerReading reading;
    ASSERT_TRUE(sensor.Sample(MotionAt(0.0, {0, 0, 5}, roll * kDeg, pitch * kDeg, yaw * kDeg),
                              &reading));
    EXPECT_NEAR(reading.roll_rad, roll * kDeg, 1e-12);
    EXPECT_NEAR(reading.pitch_rad, pitch * kDeg, 1e-12);
  }
}

TEST(InclinometerTest, MountTiltAddsToTheBodyAttitude) {
  v1::InclinometerSpec spec;
  ToProto(MakeTransform({0.2, 0, 0}, QuaternionFromRollPitchYaw({0, 10 * kDeg, 0})),
          spec.mutable_mount_body());
  InclinometerSensor sensor(spec, 1);
  InclinometerReading reading;
  ASSERT_TRUE(sensor.Sample(MotionAt(0.0, {0, 0, 5}, 0, 5 * kDeg, 30 * kDeg), &reading));
  EXPECT_NEAR(reading.roll_rad, 0.0, 1e-12);
  EXPECT_NEAR(reading.pitch_rad, 15 * kDeg, 1e-12);
}

TEST(CompassTest, HeadingWrapsToPlusMinusPi) {
  EXPECT_EQ(WrapAngleRad(-std::numbers::pi), std::numbers::pi);
  EXPECT_NEAR(WrapAngleRad(3.0 * std::numbers::pi), std::numbers::pi, 1e-12);
  EXPECT_NEAR(WrapAngleRad(-190 * kDeg), 170 * kDeg, 1e-12);
  v1::CompassSpec spec;
  spec.mutable_error()->set_bias(20 * kDeg);
  CompassSensor sensor(spec, 1);
  CompassReading reading;
  ASSERT_TRUE(sensor.Sample(MotionAt(0.0, {0, 0, 5}, 0, 0, 170 * kDeg), &reading));
  EXPECT_NEAR(reading.yaw_rad, -170 * kDeg, 1e-12);
  for (double yaw = -179.0; yaw <= 180.0; yaw += 7.0) {
    ASSERT_TRUE(sensor.Sample(MotionAt(1.0, {0, 0, 5}, 3 * kDeg, -4 * kDeg, yaw * kDeg), &reading));
    EXPECT_GT(reading.yaw_rad, -std::numbers::pi);
    EXPECT_LE(reading.yaw_rad, std::numbers::pi);
    EXPECT_NEAR(WrapAngleRad(reading.yaw_rad - (yaw + 20.0) * kDeg), 0.0, 1e-12) << yaw;
  }
}

TEST(AhrsTest, ReportsRollPitchYawWithSeparateErrorModels) {
  v1::AhrsSpec spec;
  spec.mutable_roll_pitch()->set_bias(1 * kDeg);
  spec.mutable_yaw()->set_bias(-2 * kDeg);
  AhrsSensor ahrs(spec, 3);
  AhrsReading reading;
  ASSERT_TRUE(ahrs.Sample(MotionAt(0.0, {0, 0, 5}, 10 * kDeg, 20 * kDeg, 30 * kDeg), &reading));
  EXPECT_NEAR(reading.roll_rad, 11 * kDeg, 1e-12);
  EXPECT_NEAR(reading.pitch_rad, 21 * kDeg, 1e-12);
  EXPECT_NEAR(reading.yaw_rad, 28 * kDeg, 1e-12);
  spec.mutable_yaw()->set_dropout_probability(1.0);
  AhrsSensor no_heading(spec, 3);
  EXPECT_FALSE(no_heading.Sample(MotionAt(0.0, {0, 0, 5}), &reading));
  EXPECT_TRUE(reading.attitude_valid);
  EXPECT_FALSE(reading.heading_valid);
}

TEST(AhrsTest, InvalidPartSpecIsNamed) {
  v1::AhrsSpec spec;
  spec.mutable_yaw()->set_white_noise_stddev(-1.0);
  try {
    AhrsSensor ahrs(spec, 3);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "ahrs.yaw.white_noise_stddev = -1: must be finite and >= 0");
  }
}

}  // namespace
}  // namespace bathyray
