#include "dynamics_client/sensors/internal/contact.h"

#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <vector>

#include "tests/dynamics_client/sensors/internal/test_motion.h"

namespace bathyray {
namespace {

using testing_internal::kDeg;
using testing_internal::MotionAt;

v1::ContactSpec Spec(double radius_m) {
  v1::ContactSpec spec;
  spec.set_hull_radius_m(radius_m);
  spec.set_ray_half_angle_rad(1 * kDeg);
  return spec;
}

// Ranges of the rays to a flat seabed at seabed_z_m within their max range.
std::vector<std::optional<double>> FlatSeabed(const std::vector<Ray_W>& rays, double seabed_z_m) {
  std::vector<std::optional<double>> ranges(rays.size());
  for (size_t i = 0; i < rays.size(); ++i) {
    const double dz = rays[i].direction_W.z();
    if (dz <= 1e-12) continue;
    const double r = (seabed_z_m - rays[i].origin_W_m.z()) / dz;
    if (r <= rays[i].max_range_m) ranges[i] = r;
  }
  return ranges;
}

TEST(ContactTest, DefaultRaysAreTheSixAxes) {
  ContactSensor contact(Spec(0.35), 1);
  std::vector<Ray_W> rays;
  contact.Rays(MotionAt(0.0, {1, 2, 3}, 0, 0, 90 * kDeg), &rays);
  ASSERT_EQ(rays.size(), 6u);
  EXPECT_NEAR((rays[0].direction_W - Eigen::Vector3d(0, 1, 0)).norm(), 0.0, 1e-12);  // +x_B -> east
  EXPECT_NEAR((rays[4].direction_W - Eigen::Vector3d(0, 0, 1)).norm(), 0.0, 1e-12);  // +z_B down
  for (const Ray_W& ray : rays) {
    EXPECT_EQ(ray.origin_W_m, Eigen::Vector3d(1, 2, 3));
    EXPECT_EQ(ray.max_range_m, 0.7);
  }
}

TEST(ContactTest, CollisionWhenTerrainIsInsideTheHullRadius) {
  ContactSensor contact(Spec(0.35), 1);
  std::vector<Ray_W> rays;
  ContactReading reading;
  for (const double altitude_m : {1.0, 0.5, 0.36, 0.34, 0.1}) {
    const TrueMotion motion = MotionAt(0.0, {0, 0, 20.0 - altitude_m});
    contact.Rays(motion, &rays);
    ASSERT_TRUE(contact.Sample(motion, FlatSeabed(rays, 20.0), &reading));
    EXPECT_EQ(reading.collision, altitude_m < 0.35) << altitude_m;
    if (altitude_m <= 0.7) {
      EXPECT_NEAR(reading.clearance_m, altitude_m, 1e-12);
      EXPECT_EQ(reading.nearest_ray, 4);
    } else {
      EXPECT_TRUE(std::isinf(reading.clearance_m));
      EXPECT_EQ(reading.nearest_ray, -1);
    }
  }
}

TEST(ContactTest, CustomDirectionsAreNormalisedAndSizesChecked) {
  v1::ContactSpec spec = Spec(0.5);
  v1::Vector3* d = spec.add_directions();
  d->set_x(0.0);
  d->set_y(0.0);
  d->set_z(2.0);
  ContactSensor contact(spec, 1);
  std::vector<Ray_W> rays;
  contact.Rays(MotionAt(0.0, {0, 0, 0}), &rays);
  ASSERT_EQ(rays.size(), 1u);
  EXPECT_NEAR(rays[0].direction_W.norm(), 1.0, 1e-15);
  ContactReading reading;
  const std::vector<std::optional<double>> two = {1.0, 1.0};
  EXPECT_THROW(contact.Sample(MotionAt(0.0, {0, 0, 0}), two, &reading), std::invalid_argument);
  d->set_z(0.0);
  EXPECT_THROW(ContactSensor(spec, 1), std::invalid_argument);
  EXPECT_THROW(ContactSensor(Spec(0.0), 1), std::invalid_argument);
}

}  // namespace
}  // namespace bathyray
