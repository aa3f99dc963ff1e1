#include "render_server/acoustic/echo_sounder.h"

#include <gtest/gtest.h>

#include <cmath>
#include <span>

#include "proto/proto_conversions.h"
#include "proto/geodesy.h"
#include "render_server/scene/scene_builder.h"
#include "tests/render_server/scene/synthetic_raster.h"
#include "tests/render_server/test_scenes.h"

namespace bathyray {
namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr double kDepthM = 30.0;
constexpr double kVehicleDepthM = 5.0;
const Eigen::Vector3d kVehicleNed(200.0, 200.0, kVehicleDepthM);  // centre of the grid

EchoSounderParams DownLooking(double half_angle_rad, double resolution_m = 0.05) {
  EchoSounderParams p;
  // Pitch -90 deg: the sensor's +x boresight along body +z (down).
  p.X_BS = MakeTransform(Eigen::Vector3d::Zero(), QuaternionFromRollPitchYaw({0, -M_PI / 2, 0}));
  p.cone_half_angle_rad = half_angle_rad;
  p.max_range_m = 100.0;
  p.range_resolution_m = resolution_m;
  p.ray_count = 1024;
  return p;
}

v1::EchoSounderResult Ping(const Scene& scene, const RigidTransform& X_WB,
                           const EchoSounderParams& params, uint64_t seed = 1) {
  EchoSounderScratch scratch;
  v1::EchoSounderResult result;
  RenderEchoSounder(scene, X_WB, params, seed, 0.0, &scratch, &result);
  return result;
}

class EchoSounderFlatSeabedTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { scene_ = BuildScene(testing::FlatScene(kDepthM)); }
  static void TearDownTestSuite() { scene_.reset(); }
  static std::shared_ptr<const Scene> scene_;
};
std::shared_ptr<const Scene> EchoSounderFlatSeabedTest::scene_;

// Flat seabed at depth d below the transducer, beam tilted by theta: range d / cos(theta).
// The first return comes from the cone's near edge, d / cos(theta - alpha), which is
// within a bin of d / cos(theta) while alpha < bin / (d sec(theta) tan(theta)): 0.16 deg
// at 45 deg tilt here.
TEST_F(EchoSounderFlatSeabedTest, NarrowConeRangeIsDepthOverCosTilt) {
  const double d = kDepthM - kVehicleDepthM;
  const EchoSounderParams params = DownLooking(0.1 * kDeg, 0.1);
  for (double tilt_deg : {0.0, 10.0, 20.0, 30.0, 45.0}) {
    for (bool roll : {true, false}) {
      const RollPitchYaw rpy = roll ? RollPitchYaw{tilt_deg * kDeg, 0, 0.7}
                                    : RollPitchYaw{0, tilt_deg * kDeg, -1.2};
      const RigidTransform X_WB = MakeTransform(kVehicleNed, QuaternionFromRollPitchYaw(rpy));
      const v1::EchoSounderResult r = Ping(*scene_, X_WB, params);
      ASSERT_TRUE(r.has_return());
      const double expected = d / std::cos(tilt_deg * kDeg);
      EXPECT_NEAR(r.range_m(), expected, params.range_resolution_m)
          << "tilt " << tilt_deg << " deg, " << (roll ? "roll" : "pitch");
      EXPECT_NEAR(r.hit_ned_m(2), kDepthM, 1e-3);
      EXPECT_EQ(r.object_id(), 0u);
      EXPECT_NEAR(r.two_way_travel_time_s(), 2.0 * r.range_m() / 1500.0, 1e-12);
    }
  }
}

// A wide cone that contains the vertical returns first from the nadir.
TEST_F(EchoSounderFlatSeabedTest, WideConeFirstReturnIsAtNadir) {
  const double d = kDepthM - kVehicleDepthM;
  const EchoSounderParams params = DownLooking(30.0 * kDeg, 0.05);
  for (double tilt_deg : {0.0, 12.0, 25.0}) {
    const RigidTransform X_WB =
        MakeTransform(kVehicleNed, QuaternionFromRollPitchYaw({tilt_deg * kDeg, 0, 0}));
    const v1::EchoSounderResult r = Ping(*scene_, X_WB, params);
    ASSERT_TRUE(r.has_return());
    EXPECT_NEAR(r.range_m(), d, params.range_resolution_m) << "tilt " << tilt_deg;
    EXPECT_GE(r.range_m(), d - 1e-3);
    // The nearest point of a plane is the foot of the perpendicular.
    EXPECT_NEAR(r.hit_ned_m(0), kVehicleNed.x(), 0.1 * d);
    EXPECT_NEAR(r.hit_ned_m(1), kVehicleNed.y(), 0.1 * d);
  }
}

TEST_F(EchoSounderFlatSeabedTest, EnvelopeStartsAtTheFirstReturnAndIsNormalised) {
  const EchoSounderParams params = DownLooking(20.0 * kDeg, 0.1);
  const v1::EchoSounderResult r = Ping(*scene_, MakeTransform(kVehicleNed, {1, 0, 0, 0}), params);
  ASSERT_EQ(r.envelope_size(), static_cast<int>(params.bin_count()));
  const int first_bin = static_cast<int>(r.range_m() / params.range_resolution_m);
  float peak = 0.0f;
  for (int k = 0; k < r.envelope_size(); ++k) {
    if (k < first_bin) {
      EXPECT_EQ(r.envelope(k), 0.0f) << "energy before the first return, bin " << k;
    }
    // Slant ranges over a flat seabed end at d / cos(alpha).
    if (k * params.range_resolution_m > (kDepthM - kVehicleDepthM) / std::cos(20.0 * kDeg) + 0.2) {
      EXPECT_EQ(r.envelope(k), 0.0f) << "energy beyond the cone edge, bin " << k;
    }
    peak = std::max(peak, r.envelope(k));
  }
  EXPECT_FLOAT_EQ(peak, 1.0f);
  EXPECT_EQ(r.rays_hit(), r.rays_traced());
}

TEST_F(EchoSounderFlatSeabedTest, NoReturnBeyondMaxRange) {
  EchoSounderParams params = DownLooking(5.0 * kDeg);
  params.max_range_m = 10.0;
  const v1::EchoSounderResult r = Ping(*scene_, MakeTransform(kVehicleNed, {1, 0, 0, 0}), params);
  EXPECT_FALSE(r.has_return());
  EXPECT_EQ(r.range_m(), 10.0);
  EXPECT_EQ(r.hit_ned_m_size(), 0);
  EXPECT_EQ(r.rays_hit(), 0u);
}

TEST_F(EchoSounderFlatSeabedTest, SameSeedSameBytes) {
  EchoSounderParams params = DownLooking(10.0 * kDeg);
  params.range_noise_stddev_m = 0.2;
  const RigidTransform X_WB = MakeTransform(kVehicleNed, QuaternionFromRollPitchYaw({0.1, 0.05, 1}));
  const std::string a = Ping(*scene_, X_WB, params, 99).SerializeAsString();
  const std::string b = Ping(*scene_, X_WB, params, 99).SerializeAsString();
  const std::string c = Ping(*scene_, X_WB, params, 100).SerializeAsString();
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

// Seeded Gaussian range noise: the sample mean and variance over many seeds must
// agree with N(true range, sigma^2) (z test on the mean, chi-square on the variance).
TEST_F(EchoSounderFlatSeabedTest, RangeNoiseHasTheRequestedStatistics) {
  EchoSounderParams params = DownLooking(0.1 * kDeg);
  params.ray_count = 1;
  params.range_noise_stddev_m = 0.25;
  const RigidTransform X_WB = MakeTransform(kVehicleNed, {1, 0, 0, 0});
  const double truth = kDepthM - kVehicleDepthM;
  const int n = 4000;
  double sum = 0.0, sum_sq = 0.0;
  for (int i = 0; i < n; ++i) {
    const double e = Ping(*scene_, X_WB, params, 1000 + i).range_m() - truth;
    sum += e;
    sum_sq += e * e;
  }
  const double mean = sum / n;
  const double variance = (sum_sq - n * mean * mean) / (n - 1);
  const double sigma = params.range_noise_stddev_m;
  EXPECT_LT(std::abs(mean), 4.0 * sigma / std::sqrt(n));
  // (n-1) s^2 / sigma^2 ~ chi2(n-1), approximately N(n-1, 2(n-1)) for large n.
  const double chi2 = (n - 1) * variance / (sigma * sigma);
  EXPECT_LT(std::abs(chi2 - (n - 1)), 4.0 * std::sqrt(2.0 * (n - 1)));
}

TEST(EchoSounderObjectTest, BoxUnderTheBeamShortensRangeToItsTop) {
  const double box_height_m = 1.5;
  const auto scene = BuildScene(testing::FlatSceneWithBox(kDepthM, 200.0, 200.0, 2.0, 2.0, box_height_m));
  const EchoSounderParams params = DownLooking(1.0 * kDeg, 0.05);
  const v1::EchoSounderResult over_box = Ping(*scene, MakeTransform(kVehicleNed, {1, 0, 0, 0}), params);
  ASSERT_TRUE(over_box.has_return());
  EXPECT_NEAR(over_box.range_m(), kDepthM - box_height_m - kVehicleDepthM, params.range_resolution_m);
  EXPECT_EQ(over_box.object_id(), 1u);
  EXPECT_NEAR(over_box.hit_ned_m(2), kDepthM - box_height_m, 1e-3);

  // 20 m away the beam misses the box and sees the seabed.
  const v1::EchoSounderResult beside =
      Ping(*scene, MakeTransform(kVehicleNed + Eigen::Vector3d(20, 0, 0), {1, 0, 0, 0}), params);
  EXPECT_NEAR(beside.range_m(), kDepthM - kVehicleDepthM, params.range_resolution_m);
  EXPECT_EQ(beside.object_id(), 0u);
}

TEST(EchoSounderParamsTest, DefaultsApply) {
  v1::EchoSounderSpec spec;
  *spec.mutable_mount_body() = MakePoseProto({0.1, 0.2, 0.3}, RollPitchYaw{});
  spec.set_cone_half_angle_rad(0.1);
  spec.set_max_range_m(10.0);
  spec.set_range_resolution_m(0.3);
  const EchoSounderParams p = MakeEchoSounderParams(spec);
  EXPECT_EQ(p.ray_count, kDefaultEchoRayCount);
  EXPECT_EQ(p.sound_speed_mps, kDefaultSoundSpeedMps);
  EXPECT_EQ(p.bin_count(), 34u);  // ceil(10 / 0.3)
  EXPECT_TRUE(p.X_BS.translation().isApprox(Eigen::Vector3d(0.1, 0.2, 0.3)));
}

// The same sloping plane in UTM zone 31N as the multibeam test: hit_geo's depth is the
// raster's value at that lat/lon (GDAL, bilinear) within 2 cm; no hit_geo in local metres.
TEST(EchoSounderGeoTest, HitGeoDepthIsTheRastersValueAtThatLatLon) {
  const scene_test::RasterSpec spec = scene_test::UtmPlane(100, -40.0, 0.02, 0.01);
  const v1::SceneDescription description = scene_test::SceneOfRaster("plane.tif", spec);
  const auto scene = BuildScene(description);
  const CrsToWgs84 utm(spec.crs);
  for (const Eigen::Vector3d& p_WB : {Eigen::Vector3d(0, 0, 5), Eigen::Vector3d(120, -80, 10),
                                      Eigen::Vector3d(-150, 170, 2)}) {
    const v1::EchoSounderResult r =
        Ping(*scene, MakeTransform(p_WB, Eigen::Quaterniond::Identity()), DownLooking(0.5 * kDeg));
    ASSERT_TRUE(r.has_return());
    ASSERT_TRUE(r.has_hit_geo());
    Eigen::Vector3d p(r.hit_geo().lat_deg(), r.hit_geo().lon_deg(), 0.0);
    utm.Invert(std::span(&p, 1));
    EXPECT_NEAR(r.hit_geo().depth_m(),
                -scene_test::GdalValueAt(description.terrain().file().content(), p.x(), p.y()), 0.02);
  }
  const auto local = BuildScene(testing::FlatScene(kDepthM));
  EXPECT_FALSE(Ping(*local, MakeTransform(kVehicleNed, Eigen::Quaterniond::Identity()), DownLooking(0.5 * kDeg))
                   .has_hit_geo());
}

}  // namespace
}  // namespace bathyray
