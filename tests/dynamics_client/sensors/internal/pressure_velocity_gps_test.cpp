#include <gtest/gtest.h>

#include <cmath>

#include "dynamics_client/sensors/internal/gps.h"
#include "dynamics_client/sensors/internal/pressure_depth.h"
#include "dynamics_client/sensors/internal/velocimeter.h"
#include "proto/proto_conversions.h"
#include "tests/dynamics_client/sensors/internal/test_motion.h"

namespace bathyray {
namespace {

using testing_internal::kDeg;
using testing_internal::MotionAt;

TEST(PressureDepthTest, PressureIsAtmosphereplusRhoGZ) {
  v1::PressureDepthSpec spec;
  spec.set_output(v1::PressureDepthSpec::PRESSURE_PA);
  PressureDepthSensor sensor(spec, 1);
  PressureDepthReading reading;
  for (const double z : {0.0, 1.0, 37.5, 300.0}) {
    TrueMotion motion = MotionAt(z, {3, 4, z});
    motion.water_density_kgpm3 = 1027.0;
    ASSERT_TRUE(sensor.Sample(motion, &reading));
    EXPECT_NEAR(reading.value, 101325.0 + 1027.0 * 9.81 * z, 1e-9 * reading.value);
  }
  ASSERT_TRUE(sensor.Sample(MotionAt(400.0, {0, 0, -2.0}), &reading));  // above the surface
  EXPECT_EQ(reading.value, 101325.0);
}

TEST(PressureDepthTest, DepthGaugeScalesByTheAssumedDensity) {
  v1::PressureDepthSpec spec;
  PressureDepthSensor exact(spec, 1);
  spec.set_water_density_kgpm3(1000.0);
  spec.set_atmospheric_pressure_pa(100000.0);
  PressureDepthSensor fresh_water(spec, 1);
  TrueMotion motion = MotionAt(0.0, {0, 0, 20.0});
  motion.water_density_kgpm3 = 1025.0;
  PressureDepthReading reading;
  ASSERT_TRUE(exact.Sample(motion, &reading));
  EXPECT_NEAR(reading.value, 20.0, 1e-12);
  ASSERT_TRUE(fresh_water.Sample(motion, &reading));
  EXPECT_NEAR(reading.value, 20.0 * 1.025, 1e-12);
}

TEST(PressureDepthTest, MountOffsetFollowsTheAttitude) {
  // Sensor 1 m forward, nose up 30 deg: 0.5 m shallower than the body origin.
  v1::PressureDepthSpec spec;
  ToProto(MakeTransform({1, 0, 0}, Eigen::Quaterniond::Identity()), spec.mutable_mount_body());
  spec.mutable_error()->set_resolution(0.01);
  PressureDepthSensor sensor(spec, 1);
  PressureDepthReading reading;
  ASSERT_TRUE(sensor.Sample(MotionAt(0.0, {0, 0, 10.0}, 0, 30 * kDeg, 0), &reading));
  EXPECT_NEAR(reading.value, 9.5, 1e-12);
}

TEST(PressureDepthTest, BadSpecIsNamed) {
  v1::PressureDepthSpec spec;
  spec.set_water_density_kgpm3(-1.0);
  EXPECT_THROW(PressureDepthSensor(spec, 1), std::invalid_argument);
}

TEST(VelocimeterTest, MeasuresWaterRelativeSpeedAlongItsAxis) {
  VelocimeterSensor sensor(v1::VelocimeterSpec(), 1);
  VelocimeterReading reading;
  TrueMotion motion = MotionAt(0.0, {0, 0, 5});
  motion.nu_B << 1.2, 0.3, 0, 0, 0, 0;
  ASSERT_TRUE(sensor.Sample(motion, &reading));
  EXPECT_NEAR(reading.speed_mps, 1.2, 1e-12);
  motion.current_W_mps = {0.5, 0, 0};  // heading north, current from astern
  ASSERT_TRUE(sensor.Sample(motion, &reading));
  EXPECT_NEAR(reading.speed_mps, 0.7, 1e-12);
  TrueMotion east = MotionAt(1.0, {0, 0, 5}, 0, 0, 90 * kDeg);  // current now on the beam
  east.nu_B << 1.2, 0, 0, 0, 0, 0;
  east.current_W_mps = {0.5, 0, 0};
  ASSERT_TRUE(sensor.Sample(east, &reading));
  EXPECT_NEAR(reading.speed_mps, 1.2, 1e-12);
}

TEST(VelocimeterTest, LeverArmAndMountDirection) {
  // Mount 1 m to starboard, yaw rate r: w x r = (0,0,r) x (0,1,0) = (-r, 0, 0).
  v1::VelocimeterSpec spec;
  ToProto(MakeTransform({0, 1, 0}, Eigen::Quaterniond::Identity()), spec.mutable_mount_body());
  VelocimeterSensor sensor(spec, 1);
  TrueMotion motion = MotionAt(0.0, {0, 0, 5});
  motion.nu_B << 1.0, 0, 0, 0, 0, 0.25;
  VelocimeterReading reading;
  ASSERT_TRUE(sensor.Sample(motion, &reading));
  EXPECT_NEAR(reading.speed_mps, 0.75, 1e-12);
  // Pointing to starboard (yawed 90 deg in B) it reads the sway.
  ToProto(MakeTransform({0, 0, 0}, QuaternionFromRollPitchYaw({0, 0, 90 * kDeg})),
          spec.mutable_mount_body());
  VelocimeterSensor sway(spec, 1);
  motion.nu_B << 1.0, -0.4, 0, 0, 0, 0;
  ASSERT_TRUE(sway.Sample(motion, &reading));
  EXPECT_NEAR(reading.speed_mps, -0.4, 1e-12);
}

TEST(GpsTest, FixOnlyAtTheSurface) {
  v1::GpsSpec spec;
  spec.set_max_fix_depth_m(0.2);
  GpsSensor gps(spec, 1);
  GpsReading reading;
  EXPECT_TRUE(gps.Sample(MotionAt(0.0, {12.5, -3.0, 0.1}), &reading));
  EXPECT_TRUE(reading.fix);
  EXPECT_EQ(reading.x_m, 12.5);
  EXPECT_EQ(reading.y_m, -3.0);
  EXPECT_FALSE(gps.Sample(MotionAt(1.0, {12.5, -3.0, 0.5}), &reading));
  EXPECT_FALSE(reading.fix);
  EXPECT_FALSE(gps.Sample(MotionAt(2.0, {12.5, -3.0, 30.0}), &reading));
}

TEST(GpsTest, AntennaAboveTheHullAndNoise) {
  // Antenna 0.5 m above the body origin (body z = -0.5): at body depth 0.3 the antenna
  // is out of the water.
  v1::GpsSpec spec;
  ToProto(MakeTransform({0, 0, -0.5}, Eigen::Quaterniond::Identity()), spec.mutable_mount_body());
  spec.mutable_error()->set_white_noise_stddev(2.0);
  GpsSensor gps(spec, 9);
  GpsReading reading;
  const int n = 10000;
  double sum_x = 0.0, sum_xx = 0.0;
  for (int i = 0; i < n; ++i) {
    ASSERT_TRUE(gps.Sample(MotionAt(i, {100.0, 50.0, 0.3}), &reading));
    sum_x += reading.x_m - 100.0;
    sum_xx += (reading.x_m - 100.0) * (reading.x_m - 100.0);
  }
  EXPECT_NEAR(sum_x / n, 0.0, 5.0 * 2.0 / std::sqrt(n));
  EXPECT_NEAR(sum_xx / n, 4.0, 5.0 * 4.0 * std::sqrt(2.0 / n));
  EXPECT_FALSE(gps.Sample(MotionAt(n, {100.0, 50.0, 0.6}), &reading));
}

}  // namespace
}  // namespace bathyray
