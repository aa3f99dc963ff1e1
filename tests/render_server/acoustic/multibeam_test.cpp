#include "render_server/acoustic/multibeam.h"

#include <gtest/gtest.h>

#include <numbers>

#include <cmath>
#include <optional>
#include <span>

#include "proto/proto_conversions.h"
#include "proto/geodesy.h"
#include "render_server/scene/scene_builder.h"
#include "tests/render_server/scene/synthetic_raster.h"
#include "tests/render_server/test_scenes.h"

namespace bathyray {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

MultibeamParams DownLooking(uint32_t beams, double swath_rad,
                            std::optional<v1::MultibeamSpec::Spacing> spacing = std::nullopt) {
  v1::MultibeamSpec spec;
  if (spacing) spec.set_spacing(*spacing);
  *spec.mutable_mount_body() = MakePoseProto(Eigen::Vector3d::Zero(), {0.0, -std::numbers::pi / 2, 0.0});
  spec.set_beam_count(beams);
  spec.set_swath_angle_rad(swath_rad);
  spec.mutable_along_track()->set_beamwidth_rad(1.0 * kDeg);
  spec.mutable_across_track()->set_beamwidth_rad(1.0 * kDeg);
  spec.set_rays_per_beam(16);
  spec.set_max_range_m(150.0);
  spec.set_range_resolution_m(0.05);
  spec.mutable_signal()->set_frequency_hz(300e3);
  spec.mutable_signal()->set_source_level_db(210.0);
  spec.mutable_signal()->set_noise_floor_db(40.0);
  spec.set_water_column(true);
  return MakeMultibeamParams(spec);
}

v1::MultibeamResult Ping(const Scene& scene, const MultibeamParams& params,
                         const Eigen::Vector3d& p_ned, uint64_t seed = 1) {
  MultibeamScratch scratch;
  v1::MultibeamResult result;
  RenderMultibeam(scene, MakeTransform(p_ned, Eigen::Quaterniond::Identity()), params, seed, 0.0,
                  &scratch, &result);
  return result;
}

// Flat seabed at depth d: every valid beam's detected depth within 0.2 % of d across a
// 120 deg swath, and the beams fan across track (body y = east when heading north).
TEST(MultibeamTest, FlatSeabedDepthAcrossA120DegreeSwath) {
  const double depth_m = 30.0;
  const auto scene = BuildScene(testing::FlatScene(depth_m));
  const MultibeamParams params = DownLooking(256, 120.0 * kDeg);
  const Eigen::Vector3d p_ned(200.0, 200.0, 5.0);
  const v1::MultibeamResult r = Ping(*scene, params, p_ned);
  ASSERT_EQ(r.beams_size(), 256);
  int valid = 0;
  for (const v1::MultibeamBeam& beam : r.beams()) {
    if (!beam.valid()) continue;
    ++valid;
    ASSERT_EQ(beam.point_ned_m_size(), 3);
    EXPECT_NEAR(beam.point_ned_m(2), depth_m, 0.002 * depth_m) << "beam at " << beam.angle_rad();
    const double altitude = depth_m - p_ned.z();
    EXPECT_NEAR(beam.range_m(), altitude / std::cos(beam.angle_rad()), 0.002 * beam.range_m());
    // Across track: east offset = altitude tan(psi); starboard for psi > 0.
    EXPECT_NEAR(beam.point_ned_m(1) - p_ned.y(), altitude * std::tan(beam.angle_rad()),
                0.01 * altitude + 1e-3);
    EXPECT_NEAR(beam.point_ned_m(0), p_ned.x(), 0.05);
    EXPECT_NEAR(beam.point_body_m(2), altitude, 0.002 * depth_m);
    EXPECT_EQ(beam.quality(), 3u);
  }
  EXPECT_EQ(valid, 256);
  EXPECT_NEAR(r.beams(0).angle_rad(), -60.0 * kDeg, 1e-12);
  EXPECT_NEAR(r.beams(255).angle_rad(), 60.0 * kDeg, 1e-12);
}

// A plane sloping 10 deg across track: the plane fitted to the detections has the slope.
TEST(MultibeamTest, SlopeOfTenDegreesIsRecovered) {
  const double slope = std::tan(10.0 * kDeg);
  const auto scene = BuildScene(testing::PlaneScene(30.0 - slope * 200.0, 0.0, slope));
  const v1::MultibeamResult r = Ping(*scene, DownLooking(128, 120.0 * kDeg), {200.0, 200.0, 5.0});
  // Least squares z = a + b y over the valid detections.
  double n = 0, sy = 0, sz = 0, syy = 0, syz = 0;
  for (const auto& beam : r.beams()) {
    if (!beam.valid()) continue;
    const double y = beam.point_ned_m(1), z = beam.point_ned_m(2);
    n += 1; sy += y; sz += z; syy += y * y; syz += y * z;
  }
  ASSERT_GT(n, 100);
  const double b = (n * syz - sy * sz) / (n * syy - sy * sy);
  EXPECT_NEAR(std::atan(b) / kDeg, 10.0, 0.3);
}

TEST(MultibeamTest, SpacingMapsEverySchemaValueAndRefusesOtherNumbers) {
  EXPECT_EQ(IsEquidistantSpacing(v1::MultibeamSpec::equiangular), false);
  EXPECT_EQ(IsEquidistantSpacing(v1::MultibeamSpec::equidistant), true);
  EXPECT_FALSE(IsEquidistantSpacing(static_cast<v1::MultibeamSpec::Spacing>(2)).has_value());
  EXPECT_FALSE(DownLooking(8, 1.0).equidistant);  // unset: equiangular
  EXPECT_FALSE(DownLooking(8, 1.0, v1::MultibeamSpec::equiangular).equidistant);
  EXPECT_TRUE(DownLooking(8, 1.0, v1::MultibeamSpec::equidistant).equidistant);
}

TEST(MultibeamTest, EquidistantBeamsAreEvenlySpacedOnAFlatSeabed) {
  const auto scene = BuildScene(testing::FlatScene(30.0));
  const MultibeamParams params = DownLooking(64, 120.0 * kDeg, v1::MultibeamSpec::equidistant);
  const v1::MultibeamResult r = Ping(*scene, params, {200.0, 200.0, 5.0});
  const double step = r.beams(1).point_ned_m(1) - r.beams(0).point_ned_m(1);
  for (int i = 1; i < r.beams_size(); ++i) {
    EXPECT_NEAR(r.beams(i).point_ned_m(1) - r.beams(i - 1).point_ned_m(1), step, 0.01 * step);
  }
  EXPECT_NEAR(step, 2.0 * 25.0 * std::tan(60.0 * kDeg) / 63.0, 0.01 * step);
}

TEST(MultibeamTest, WaterColumnIsDarkBeforeTheSeabedAndBrightAtIt) {
  const auto scene = BuildScene(testing::FlatScene(30.0));
  const MultibeamParams params = DownLooking(32, 90.0 * kDeg);
  const v1::MultibeamResult r = Ping(*scene, params, {200.0, 200.0, 5.0});
  ASSERT_EQ(r.water_column_db_size(), static_cast<int>(32 * params.bin_count()));
  const double extent_rad = RayExtentRad(params.across_track);
  for (int b = 0; b < 32; ++b) {
    const int bottom_bin = static_cast<int>(r.beams(b).range_m() / params.range_resolution_m);
    // The earliest echo comes from the beam's edge nearest to nadir.
    const double nearest_rad = std::max(0.0, std::abs(r.beams(b).angle_rad()) - extent_rad);
    const int first_bin =
        static_cast<int>(25.0 / std::cos(nearest_rad) / params.range_resolution_m);
    for (int k = 0; k + 1 < first_bin; ++k) {
      ASSERT_LT(r.water_column_db(b * params.bin_count() + k), 40.0 + 12.0) << b << " " << k;
    }
    EXPECT_GT(r.water_column_db(b * params.bin_count() + bottom_bin), 40.0 + 20.0) << b;
  }
}

TEST(MultibeamTest, ConstantSoundSpeedProfileEqualsStraightRays) {
  const auto scene = BuildScene(testing::FlatSceneWithBox(30.0, 200.0, 205.0, 3.0, 3.0, 2.0));
  MultibeamParams straight = DownLooking(64, 120.0 * kDeg);
  MultibeamParams profiled = straight;
  for (double depth : {0.0, 100.0}) {
    auto* p = profiled.signal_spec.mutable_water()->add_sound_speed_profile();
    p->set_depth_m(depth);
    p->set_speed_mps(1490.0);
  }
  const v1::MultibeamResult a = Ping(*scene, straight, {200.0, 200.0, 5.0});
  const v1::MultibeamResult b = Ping(*scene, profiled, {200.0, 200.0, 5.0});
  for (int i = 0; i < a.beams_size(); ++i) {
    EXPECT_EQ(a.beams(i).range_m(), b.beams(i).range_m());
    EXPECT_EQ(a.beams(i).object_id(), b.beams(i).object_id());
  }
  // Only the travel times differ, by the ratio of the sound speeds.
  EXPECT_NE(a.beams(10).two_way_travel_time_s(), b.beams(10).two_way_travel_time_s());
}

// A profile whose speed falls with depth bends rays down: the seabed detections stay
// on the seabed (the renderer follows the bent ray), and outer beams land closer to
// nadir than straight rays would.
TEST(MultibeamTest, RefractionBendsOuterBeamsTowardsNadir) {
  const auto scene = BuildScene(testing::FlatScene(30.0));
  MultibeamParams straight = DownLooking(33, 120.0 * kDeg);
  MultibeamParams bent = straight;
  auto* top = bent.signal_spec.mutable_water()->add_sound_speed_profile();
  top->set_depth_m(0.0);
  top->set_speed_mps(1540.0);
  auto* bottom = bent.signal_spec.mutable_water()->add_sound_speed_profile();
  bottom->set_depth_m(40.0);
  bottom->set_speed_mps(1440.0);
  const v1::MultibeamResult a = Ping(*scene, straight, {200.0, 200.0, 5.0});
  const v1::MultibeamResult b = Ping(*scene, bent, {200.0, 200.0, 5.0});
  ASSERT_TRUE(b.beams(0).valid());
  EXPECT_NEAR(b.beams(0).point_ned_m(2), 30.0, 0.01);
  EXPECT_LT(std::abs(b.beams(0).point_ned_m(1) - 200.0), std::abs(a.beams(0).point_ned_m(1) - 200.0) - 0.5);
  EXPECT_NEAR(b.beams(16).point_ned_m(1), a.beams(16).point_ned_m(1), 1e-3);  // nadir beam is straight
}

TEST(MultibeamTest, SameSeedSameBytes) {
  const auto scene = BuildScene(testing::FlatScene(30.0));
  MultibeamParams params = DownLooking(64, 120.0 * kDeg);
  params.signal_spec.set_speckle(true);
  EXPECT_EQ(Ping(*scene, params, {200, 200, 5}, 7).SerializeAsString(),
            Ping(*scene, params, {200, 200, 5}, 7).SerializeAsString());
  EXPECT_NE(Ping(*scene, params, {200, 200, 5}, 7).SerializeAsString(),
            Ping(*scene, params, {200, 200, 5}, 8).SerializeAsString());
}

// A sloping plane in UTM zone 31N (EPSG:32631), 40 m deep at the centre: every valid
// beam's point_geo depth equals the raster's elevation at that lat/lon as GDAL reads it
// (bilinear between cell centres, exact for a plane) within 5 cm, the detection's own
// range error (0.2 % of 30 to 60 m of slant range). Scenes in local metres get no
// point_geo.
TEST(MultibeamTest, PointGeoDepthIsTheRastersValueAtThatLatLon) {
  // Elevation -40 m at the centre, rising 2 % east and 1 % south.
  const scene_test::RasterSpec spec = scene_test::UtmPlane(160, -40.0, 0.02, 0.01);
  const v1::SceneDescription description = scene_test::SceneOfRaster("plane.tif", spec);
  const auto scene = BuildScene(description);
  ASSERT_TRUE(scene->georeferenced());
  const v1::MultibeamResult r = Ping(*scene, DownLooking(64, 90.0 * kDeg), Eigen::Vector3d(0.0, 0.0, 5.0));
  const CrsToWgs84 utm(spec.crs);
  int checked = 0;
  for (const v1::MultibeamBeam& beam : r.beams()) {
    if (!beam.valid()) continue;
    ASSERT_TRUE(beam.has_point_geo());
    Eigen::Vector3d p(beam.point_geo().lat_deg(), beam.point_geo().lon_deg(), 0.0);
    utm.Invert(std::span(&p, 1));
    const double elevation_m = scene_test::GdalValueAt(description.terrain().file().content(), p.x(), p.y());
    EXPECT_NEAR(beam.point_geo().depth_m(), -elevation_m, 0.05) << "beam " << beam.angle_rad();
    ++checked;
  }
  EXPECT_GT(checked, 50);

  const auto local = BuildScene(testing::FlatScene(30.0));
  const v1::MultibeamResult local_result = Ping(*local, DownLooking(8, 60.0 * kDeg), Eigen::Vector3d(200, 200, 5));
  for (const v1::MultibeamBeam& beam : local_result.beams()) {
    EXPECT_FALSE(beam.has_point_geo());
  }
}

}  // namespace
}  // namespace bathyray
