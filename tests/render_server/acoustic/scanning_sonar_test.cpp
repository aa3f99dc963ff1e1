#include "render_server/acoustic/scanning_sonar.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <set>
#include <sstream>

#include "proto/proto_conversions.h"
#include "render_server/scene/scene_builder.h"
#include "tests/render_server/test_scenes.h"

namespace bathyray {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// Flat seabed 30 m deep with a 20 m high wall of radius_m around (north, east).
v1::SceneDescription WallScene(double north_m, double east_m, double radius_m) {
  v1::SceneDescription scene = testing::FlatScene(30.0);
  v1::SceneObject* wall = scene.add_objects();
  wall->set_id(7);
  wall->set_name("wall");
  wall->mutable_mesh()->set_name("wall.off");
  wall->mutable_mesh()->set_content(testing::CylinderWallOff(radius_m, 20.0, 720));
  *wall->mutable_pose_ned() = MakePoseProto({north_m, east_m, 30.0}, RollPitchYaw{});
  return scene;
}

// A head turning about body z in 0.9 deg steps: 1.8 deg x 10 deg beam, level, 20 m in
// 0.05 m bins.
v1::ScanningSonarSpec Msis() {
  v1::ScanningSonarSpec spec;
  *spec.mutable_mount_body() = MakePoseProto(Eigen::Vector3d::Zero(), RollPitchYaw{});
  spec.set_step_angle_rad(0.9 * kDeg);
  spec.mutable_horizontal()->set_beamwidth_rad(1.8 * kDeg);
  spec.mutable_vertical()->set_beamwidth_rad(10.0 * kDeg);
  spec.set_elevation_rays(32);
  spec.set_max_range_m(20.0);
  spec.set_range_resolution_m(0.05);
  spec.mutable_signal()->set_frequency_hz(750e3);
  spec.mutable_signal()->set_source_level_db(200.0);
  spec.mutable_signal()->set_noise_floor_db(20.0);
  return spec;
}

v1::ScanningSonarResult Ping(const Scene& scene, const ScanningSonarParams& params,
                             const Eigen::Vector3d& p_ned, uint64_t ping) {
  ImagingScratch scratch;
  v1::ScanningSonarResult result;
  RenderScanningSonar(scene, MakeTransform(p_ned, Eigen::Quaterniond::Identity()), params, ping,
                      1, 0.0, &scratch, &result);
  return result;
}

TEST(ScanningSonarTest, HeadStepsContinuouslyOrSweepsTheSector) {
  v1::ScanningSonarSpec spec = Msis();
  ScanningSonarParams turning = MakeScanningSonarParams(spec);
  EXPECT_NEAR(ScanningHeadAngle(turning, 0), 0.0, 1e-12);
  EXPECT_NEAR(ScanningHeadAngle(turning, 10), 9.0 * kDeg, 1e-12);
  EXPECT_NEAR(ScanningHeadAngle(turning, 400), 0.0, 1e-9);  // one turn
  EXPECT_NEAR(ScanningHeadAngle(turning, 300), -90.0 * kDeg, 1e-9);
  spec.set_sector_start_rad(-45.0 * kDeg);
  spec.set_sector_width_rad(90.0 * kDeg);
  const ScanningSonarParams sweeping = MakeScanningSonarParams(spec);
  EXPECT_NEAR(ScanningHeadAngle(sweeping, 0), -45.0 * kDeg, 1e-12);
  EXPECT_NEAR(ScanningHeadAngle(sweeping, 100), 45.0 * kDeg, 1e-9);
  EXPECT_NEAR(ScanningHeadAngle(sweeping, 150), 0.0, 1e-9);  // on the way back
  EXPECT_NEAR(ScanningHeadAngle(sweeping, 200), -45.0 * kDeg, 1e-9);
}

// A wall around the vehicle at radius R: every ping of a full turn finds it at R within
// a bin, on the circle, at the ping's head angle.
TEST(ScanningSonarTest, WallAroundTheVehicleIsACircleOfItsRadius) {
  const double radius_m = 10.0;
  const Eigen::Vector3d p(200.0, 200.0, 20.0);
  const auto scene = BuildScene(WallScene(p.x(), p.y(), radius_m));
  const ScanningSonarParams params = MakeScanningSonarParams(Msis());
  std::set<long> angles;
  for (uint64_t ping = 0; ping < 400; ++ping) {
    const v1::ScanningSonarResult r = Ping(*scene, params, p, ping);
    ASSERT_TRUE(r.detected()) << ping;
    angles.insert(std::lround(r.head_angle_rad() / kDeg * 10.0));
    // The panels' chords sit up to R (1 - cos(0.25 deg)) inside the circle.
    EXPECT_NEAR(r.first_return_range_m(), radius_m, r.bin_size_m()) << ping;
    ASSERT_EQ(r.first_return_ned_m_size(), 3);
    const double north = r.first_return_ned_m(0) - p.x(), east = r.first_return_ned_m(1) - p.y();
    EXPECT_NEAR(std::hypot(north, east), radius_m, r.bin_size_m());
    EXPECT_NEAR(std::remainder(std::atan2(east, north) - r.head_angle_rad(), 2 * std::numbers::pi), 0.0,
                1e-6);
    // Nothing nearer than the wall but noise.
    for (int k = 0; k < static_cast<int>(0.8 * radius_m / r.bin_size_m()); ++k) {
      EXPECT_LT(r.echo_db(k), 45.0f) << ping << " " << k;
    }
  }
  EXPECT_EQ(angles.size(), 400u);
}

// A vehicle moving at v during one turn of T s: the same head angle seen at the start and
// the end of the turn is nearer by v T, the smear a scan image shows.
TEST(ScanningSonarTest, MovingVehicleSmearsTheWallByTheDistanceTravelled) {
  const double radius_m = 10.0, v_mps = 0.5, pings = 400.0, ping_rate_hz = 40.0;
  const double travelled_m = v_mps * pings / ping_rate_hz;  // 5 m in 10 s
  const Eigen::Vector3d p0(200.0, 200.0, 20.0);
  const auto scene = BuildScene(WallScene(p0.x(), p0.y(), radius_m));
  const ScanningSonarParams params = MakeScanningSonarParams(Msis());
  double smear_m = 0.0;
  for (uint64_t ping = 0; ping <= 400; ping += 100) {
    const Eigen::Vector3d p = p0 + Eigen::Vector3d(v_mps * ping / ping_rate_hz, 0.0, 0.0);
    const v1::ScanningSonarResult r = Ping(*scene, params, p, ping);
    ASSERT_TRUE(r.detected());
    // The wall seen from the moved vehicle at this head angle.
    const double a = r.head_angle_rad();
    const double along = (p - p0).x();
    const double expected =
        -along * std::cos(a) + std::sqrt(radius_m * radius_m - std::pow(along * std::sin(a), 2));
    EXPECT_NEAR(r.first_return_range_m(), expected, 2 * r.bin_size_m()) << ping;
    if (ping == 0) smear_m = r.first_return_range_m();
    if (ping == 400) smear_m -= r.first_return_range_m();
  }
  EXPECT_NEAR(smear_m, travelled_m, 2 * 0.05);
}

// The ping index takes part in the randomness: two pings of one seed differ in noise.
TEST(ScanningSonarTest, PingsOfOneSeedDifferInNoise) {
  const auto scene = BuildScene(testing::FlatScene(30.0));
  const ScanningSonarParams params = MakeScanningSonarParams(Msis());
  const Eigen::Vector3d p(200.0, 200.0, 20.0);
  const v1::ScanningSonarResult a = Ping(*scene, params, p, 0);
  const v1::ScanningSonarResult again = Ping(*scene, params, p, 0);
  const v1::ScanningSonarResult b = Ping(*scene, params, p, 400);  // the same head angle
  EXPECT_EQ(a.SerializeAsString(), again.SerializeAsString());
  ASSERT_EQ(a.echo_db_size(), b.echo_db_size());
  int differ = 0;
  for (int k = 0; k < a.echo_db_size(); ++k) differ += a.echo_db(k) != b.echo_db(k);
  EXPECT_GT(differ, a.echo_db_size() / 2);
}

// A pencil beam (the profiler) on a flat seabed: the first return of a head looking
// straight down is the altitude.
TEST(ScanningSonarTest, ProfilerPencilBeamFindsTheAltitude) {
  const auto scene = BuildScene(testing::FlatScene(30.0));
  v1::ScanningSonarSpec spec = Msis();
  // Head axis along body x (pitch 90 deg turns S z to body x), so the head turns in
  // the body's y-z plane; ping 0 looks straight down.
  *spec.mutable_mount_body() = MakePoseProto(Eigen::Vector3d::Zero(), {0.0, -90.0 * kDeg, 0.0});
  spec.mutable_horizontal()->set_beamwidth_rad(1.0 * kDeg);
  spec.mutable_vertical()->set_beamwidth_rad(1.0 * kDeg);
  spec.set_max_range_m(50.0);
  const v1::ScanningSonarResult r =
      Ping(*scene, MakeScanningSonarParams(spec), {200.0, 200.0, 18.0}, 0);
  ASSERT_TRUE(r.detected());
  EXPECT_NEAR(r.first_return_range_m(), 12.0, r.bin_size_m());
  EXPECT_NEAR(r.first_return_ned_m(2), 30.0, r.bin_size_m());
}

}  // namespace
}  // namespace bathyray
