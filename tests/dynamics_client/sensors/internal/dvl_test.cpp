#include "dynamics_client/sensors/internal/dvl.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <optional>
#include <vector>

#include "dynamics_client/sensors/internal/mount_kinematics.h"
#include "proto/proto_conversions.h"
#include "tests/dynamics_client/sensors/internal/test_motion.h"

namespace bathyray {
namespace {

using testing_internal::kDeg;
using testing_internal::MotionAt;

// Azimuth of beam i from S's x: 45 deg + i * 90 deg, wrapped to (-pi, pi].
double WrapAzimuth(size_t i) {
  const double a = (45.0 + 90.0 * static_cast<double>(i)) * kDeg;
  return std::atan2(std::sin(a), std::cos(a));
}

v1::DvlSpec Spec30() {
  v1::DvlSpec spec;
  spec.set_beam_angle_rad(30 * kDeg);
  spec.set_min_altitude_m(0.5);
  spec.set_max_altitude_m(80.0);
  spec.set_beam_half_angle_rad(2 * kDeg);
  return spec;
}

// Exact ranges of the beams to a flat seabed at depth seabed_z_m (ray-plane
// intersection); nullopt when a beam does not reach it within its max range.
std::array<std::optional<double>, 4> FlatSeabedRanges(const DvlSensor& dvl,
                                                      const TrueMotion& motion,
                                                      double seabed_z_m) {
  std::array<Ray_W, 4> beams;
  dvl.Beams(motion, &beams);
  std::array<std::optional<double>, 4> ranges;
  for (size_t i = 0; i < 4; ++i) {
    const double dz = beams[i].direction_W.z();
    if (dz <= 0.0) continue;
    const double r = (seabed_z_m - beams[i].origin_W_m.z()) / dz;
    if (r > 0.0 && r <= beams[i].max_range_m) ranges[i] = r;
  }
  return ranges;
}

TEST(DvlTest, JanusBeamGeometry) {
  DvlSensor dvl(Spec30(), 1);
  for (size_t i = 0; i < 4; ++i) {
    const Eigen::Vector3d& b = dvl.beam_directions_S()[i];
    EXPECT_NEAR(b.norm(), 1.0, 1e-15);
    EXPECT_NEAR(std::acos(b.z()), 30 * kDeg, 1e-12);
    EXPECT_NEAR(std::atan2(b.y(), b.x()), WrapAzimuth(i), 1e-12);
  }
}

TEST(DvlTest, FlatSeabedRangesAreAltitudeOverCosAndVelocityIsRecovered) {
  const double h = 12.0;
  DvlSensor dvl(Spec30(), 1);
  TrueMotion motion = MotionAt(0.0, {10, 20, 30.0 - h});
  motion.nu_B << 1.3, -0.2, 0.1, 0.0, 0.0, 0.05;
  motion.current_W_mps = {0.4, 0.1, 0.0};
  const auto ranges = FlatSeabedRanges(dvl, motion, 30.0);
  for (const auto& r : ranges) {
    ASSERT_TRUE(r.has_value());
    EXPECT_NEAR(*r, h / std::cos(30 * kDeg), 1e-12);
  }
  DvlReading reading;
  ASSERT_TRUE(dvl.Sample(motion, ranges, &reading));
  EXPECT_TRUE(reading.bottom_lock);
  EXPECT_EQ(reading.beams_locked, 4);
  EXPECT_NEAR(reading.altitude_m, h, 1e-12);
  EXPECT_NEAR((reading.v_S_mps - Eigen::Vector3d(1.3, -0.2, 0.1)).norm(), 0.0, 1e-12);
}

TEST(DvlTest, TiltedAndOffsetMountStillRecoversTruthAndAltitude) {
  v1::DvlSpec spec = Spec30();
  ToProto(MakeTransform({0.4, 0.1, 0.2}, QuaternionFromRollPitchYaw({0, 0, 45 * kDeg})),
          spec.mutable_mount_body());
  DvlSensor dvl(spec, 1);
  TrueMotion motion = MotionAt(0.0, {0, 0, 40.0}, 8 * kDeg, -5 * kDeg, 60 * kDeg);
  motion.nu_B << 1.0, 0.2, -0.1, 0.02, -0.03, 0.1;
  const auto ranges = FlatSeabedRanges(dvl, motion, 55.0);
  DvlReading reading;
  ASSERT_TRUE(dvl.Sample(motion, ranges, &reading));
  ASSERT_TRUE(reading.bottom_lock);
  const MountedMotion truth =
      ComputeMountedMotion(motion, MakeTransform({0.4, 0.1, 0.2},
                                                 QuaternionFromRollPitchYaw({0, 0, 45 * kDeg})));
  EXPECT_NEAR((reading.v_S_mps - truth.v_WS_S_mps).norm(), 0.0, 1e-12);
  EXPECT_NEAR(reading.altitude_m, 55.0 - truth.p_WS_W_m.z(), 1e-12);
}

TEST(DvlTest, ThreeBeamsKeepLockTwoFallBackToWaterTrack) {
  v1::DvlSpec spec = Spec30();
  spec.set_water_track(true);
  DvlSensor dvl(spec, 1);
  TrueMotion motion = MotionAt(0.0, {0, 0, 20.0}, 0, 0, 30 * kDeg);
  motion.nu_B << 1.0, 0.3, 0.0, 0, 0, 0;
  motion.current_W_mps = {0.5, -0.2, 0.0};
  auto ranges = FlatSeabedRanges(dvl, motion, 30.0);
  ranges[2].reset();
  DvlReading reading;
  ASSERT_TRUE(dvl.Sample(motion, ranges, &reading));
  EXPECT_TRUE(reading.bottom_lock);
  EXPECT_EQ(reading.beams_locked, 3);
  EXPECT_NEAR((reading.v_S_mps - Eigen::Vector3d(1.0, 0.3, 0.0)).norm(), 0.0, 1e-12);
  EXPECT_TRUE(std::isnan(reading.range_m[2]));

  ranges[0].reset();
  ASSERT_TRUE(dvl.Sample(motion, ranges, &reading));
  EXPECT_FALSE(reading.bottom_lock);
  EXPECT_TRUE(std::isnan(reading.altitude_m));
  const Eigen::Vector3d v_rel_B =
      Eigen::Vector3d(1.0, 0.3, 0.0) - motion.q_WB.conjugate() * motion.current_W_mps;
  EXPECT_NEAR((reading.v_S_mps - v_rel_B).norm(), 0.0, 1e-12);

  spec.set_water_track(false);
  DvlSensor bottom_only(spec, 1);
  EXPECT_FALSE(bottom_only.Sample(motion, ranges, &reading));
}

TEST(DvlTest, OutOfAltitudeRangeLosesLock) {
  v1::DvlSpec spec = Spec30();
  spec.set_water_track(true);
  DvlSensor dvl(spec, 1);
  const std::array<std::optional<double>, 4> high = {100.0, 100.0, 100.0, 100.0};  // 86.6 m
  const std::array<std::optional<double>, 4> low = {0.4, 0.4, 0.4, 0.4};            // 0.35 m
  DvlReading reading;
  ASSERT_TRUE(dvl.Sample(MotionAt(0.0, {0, 0, 5}), high, &reading));
  EXPECT_FALSE(reading.bottom_lock);
  EXPECT_EQ(reading.beams_locked, 0);
  ASSERT_TRUE(dvl.Sample(MotionAt(1.0, {0, 0, 5}), low, &reading));
  EXPECT_FALSE(reading.bottom_lock);
}

TEST(DvlTest, BeamNoisePropagatesAsSigmaSquaredTimesInverseGram) {
  // X layout: sum b b^T = diag(2 sin^2 t, 2 sin^2 t, 4 cos^2 t), so the least-squares
  // velocity has variances sigma^2 / (2 sin^2 t) (x, y) and sigma^2 / (4 cos^2 t) (z).
  const double sigma = 0.01, t = 30 * kDeg;
  v1::DvlSpec spec = Spec30();
  spec.mutable_beam_velocity()->set_white_noise_stddev(sigma);
  DvlSensor dvl(spec, 77);
  TrueMotion motion = MotionAt(0.0, {0, 0, 20.0});
  motion.nu_B << 1.0, 0.0, 0.0, 0, 0, 0;
  const auto ranges = FlatSeabedRanges(dvl, motion, 30.0);
  const int n = 10000;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero(), sum_sq = Eigen::Vector3d::Zero();
  for (int i = 0; i < n; ++i) {
    motion.t_s = 0.1 * i;
    DvlReading reading;
    ASSERT_TRUE(dvl.Sample(motion, ranges, &reading));
    const Eigen::Vector3d e = reading.v_S_mps - Eigen::Vector3d(1.0, 0.0, 0.0);
    sum += e;
    sum_sq += e.cwiseProduct(e);
  }
  const Eigen::Vector3d var(sigma * sigma / (2 * std::sin(t) * std::sin(t)),
                            sigma * sigma / (2 * std::sin(t) * std::sin(t)),
                            sigma * sigma / (4 * std::cos(t) * std::cos(t)));
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(sum[k] / n, 0.0, 5.0 * std::sqrt(var[k] / n)) << k;
    EXPECT_NEAR(sum_sq[k] / n, var[k], 5.0 * var[k] * std::sqrt(2.0 / n)) << k;
  }
}

TEST(DvlTest, RangeNoiseAndBadInput) {
  v1::DvlSpec spec = Spec30();
  spec.mutable_beam_range()->set_bias(0.1);
  DvlSensor dvl(spec, 1);
  const std::array<std::optional<double>, 4> ranges = {10.0, 10.0, 10.0, 10.0};
  DvlReading reading;
  ASSERT_TRUE(dvl.Sample(MotionAt(0.0, {0, 0, 5}), ranges, &reading));
  EXPECT_NEAR(reading.range_m[1], 10.1, 1e-12);
  EXPECT_NEAR(reading.altitude_m, 10.1 * std::cos(30 * kDeg), 1e-12);
  const std::vector<std::optional<double>> three(3, 10.0);
  EXPECT_THROW(dvl.Sample(MotionAt(1.0, {0, 0, 5}), three, &reading), std::invalid_argument);

  v1::DvlSpec bad = Spec30();
  bad.set_beam_angle_rad(2.0);
  try {
    DvlSensor d(bad, 1);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "dvl.beam_angle_rad = 2: must be in (0, pi/2)");
  }
  bad = Spec30();
  bad.set_max_altitude_m(0.2);
  EXPECT_THROW(DvlSensor(bad, 1), std::invalid_argument);
  bad = Spec30();
  bad.mutable_beam_range()->set_max_value(5.0);
  EXPECT_THROW(DvlSensor(bad, 1), std::invalid_argument);
}

}  // namespace
}  // namespace bathyray
