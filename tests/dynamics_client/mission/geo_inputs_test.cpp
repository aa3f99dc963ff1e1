#include "dynamics_client/mission/geo_inputs.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <span>
#include <sstream>

#include "dynamics_client/mission/mission_runner.h"
#include "proto/frames.h"
#include "proto/message_file.h"
#include "proto/number_text.h"
#include "proto/proto_conversions.h"
#include "proto/units.h"
#include "tests/render_server/scene/synthetic_raster.h"

namespace bathyray {
namespace {

const std::string kSource = BATHYRAY_SOURCE_DIR;

// W at 43.3 N 5.35 E, terrain +-150 m around it.
std::optional<SceneGeo> TestScene() {
  v1::GeoPoint origin;
  origin.set_lat_deg(43.3);
  origin.set_lon_deg(5.35);
  return SceneGeo{LocalTangentFrame(origin), Eigen::Vector2d(-150.0, -150.0), Eigen::Vector2d(150.0, 150.0)};
}

// (lat, lon) of p_W in TestScene's frame at depth 0 of the ellipsoid.
v1::GeoPoint GeoOf(double north_m, double east_m) {
  Eigen::Vector3d p(north_m, east_m, 0.0);
  TestScene()->frame.GeodeticFromNed(std::span<Eigen::Vector3d>(&p, 1));
  v1::GeoPoint g;
  g.set_lat_deg(p.x());
  g.set_lon_deg(p.y());
  return g;
}

// A URIS run over the sample bay whose scenario is `yaml` on top of the vehicle file.
RunSetup SetupOf(const std::string& yaml) {
  RunSetup setup = MakeOpenLoopRun(kSource + "/dynamics_client/vehicles/uris.yaml", 10.0,
                                   {{"motor0", 1000}}, kSource + "/terrains/flat_30m.asc");
  setup.vehicles[0].commands.clear();
  setup.scenario.clear_commands();
  setup.scenario.clear_initial_pose_ned();
  v1::Scenario extra;
  ParseMessageText(yaml, "test.yaml", &extra);
  setup.scenario.MergeFrom(extra);
  if (setup.scenario.has_mission()) setup.vehicles[0].mission = setup.scenario.mission();
  return setup;
}

std::string GeoText(const v1::GeoPoint& g) {
  return "{lat_deg: " + ExactNumber(g.lat_deg()) + ", lon_deg: " + ExactNumber(g.lon_deg()) + "}";
}

TEST(GeoInputsTest, StartPoseWaypointsAndAreasResolveToTheirNedPositions) {
  const v1::GeoPoint start = GeoOf(-40.0, 20.0), wp = GeoOf(60.0, -30.0);
  const v1::GeoPoint a = GeoOf(-100, -100), b = GeoOf(-100, 100), c = GeoOf(100, 0);
  RunSetup setup = SetupOf(
      "initial_pose_geo: {lat_deg: " + ExactNumber(start.lat_deg()) + ", lon_deg: " + ExactNumber(start.lon_deg()) +
      ", depth_m: 5, yaw_deg: 30}\n"
      "mission: {waypoints: {speed_mps: 0.5, waypoints: [{position_geo: " + GeoText(wp) + ", depth_m: 6}]}}\n"
      "areas: [{name: site, vertices: [{position_geo: " + GeoText(a) + "}, {position_geo: " + GeoText(b) +
      "}, {position_geo: " + GeoText(c) + "}]}]\n");
  ASSERT_TRUE(HasGeoInputs(setup));
  ResolveGeoInputs(TestScene(), "test.yaml", &setup);
  EXPECT_FALSE(HasGeoInputs(setup));

  // The lat/lon were taken at the ellipsoid; 5 m below it along the normal there, which
  // leans from W's z by s / R = 7e-6 rad at s = 45 m: 0.04 mm off, horizontally.
  const Eigen::Vector3d p_W = ToEigen(setup.vehicles[0].initial_pose_ned).translation();
  EXPECT_NEAR(p_W.x(), -40.0, 1e-4);
  EXPECT_NEAR(p_W.y(), 20.0, 1e-4);
  // 5 m below the ellipsoid, which lies 45 m from the origin s^2 / 2R = 0.16 mm below z = 0.
  EXPECT_NEAR(p_W.z(), 5.0 + 45.0 * 45.0 / (2 * 6.37e6), 1e-4);
  EXPECT_NEAR(RollPitchYawFromQuaternion(ToEigen(setup.vehicles[0].initial_pose_ned.orientation())).yaw_rad,
              30.0 * kDegToRad, 1e-4);  // W's north is within 0.0002 rad of the local north here
  EXPECT_FALSE(setup.scenario.has_initial_pose_geo());

  const v1::Waypoint& w = setup.vehicles[0].mission->waypoints().waypoints(0);
  EXPECT_NEAR(w.north_m(), 60.0, 1e-4);  // 6 m deep, 67 m out: as above
  EXPECT_NEAR(w.east_m(), -30.0, 1e-4);
  EXPECT_NEAR(w.depth_m(), 6.0, 1e-3);
  EXPECT_FALSE(w.has_position_geo());
  EXPECT_EQ(setup.scenario.mission().waypoints().waypoints(0).north_m(), w.north_m());

  const v1::OperatingArea& area = setup.scenario.areas(0);
  EXPECT_NEAR(area.vertices(1).north_m(), -100.0, 1e-6);
  EXPECT_NEAR(area.vertices(1).east_m(), 100.0, 1e-6);
  EXPECT_NEAR(area.vertices(2).north_m(), 100.0, 1e-6);
}

TEST(GeoInputsTest, SurveyCornerAndPolygonResolveAndThenValidate) {
  const v1::GeoPoint corner = GeoOf(-50.0, -40.0);
  RunSetup rectangle = SetupOf("mission: {survey: {rectangle: {origin_geo: " + GeoText(corner) +
                               ", length_m: 80, width_m: 60}, line_spacing_m: 20, depth_m: 5, speed_mps: 0.5}}\n");
  ResolveGeoInputs(TestScene(), "test.yaml", &rectangle);
  EXPECT_NEAR(rectangle.vehicles[0].mission->survey().rectangle().origin_north_m(), -50.0, 1e-6);
  EXPECT_NEAR(rectangle.vehicles[0].mission->survey().rectangle().origin_east_m(), -40.0, 1e-6);

  // A polygon whose lat/lon make a non-convex shape fails once resolved, naming it.
  RunSetup polygon = SetupOf(
      "mission: {survey: {polygon: {vertices: [{position_geo: " + GeoText(GeoOf(-50, -50)) +
      "}, {position_geo: " + GeoText(GeoOf(-50, 50)) + "}, {position_geo: " + GeoText(GeoOf(0, 0)) +
      "}, {position_geo: " + GeoText(GeoOf(50, 50)) + "}, {position_geo: " + GeoText(GeoOf(50, -50)) +
      "}]}, line_spacing_m: 20, depth_m: 5, speed_mps: 0.5}}\n");
  ValidateRunSetup(polygon, "test.yaml");  // deferred: no positions yet
  try {
    ResolveGeoInputs(TestScene(), "test.yaml", &polygon);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("mission.survey.polygon"), std::string::npos) << e.what();
  }
}

void ExpectRefused(RunSetup setup, const std::optional<SceneGeo>& scene, const std::string& words) {
  try {
    ResolveGeoInputs(scene, "test.yaml", &setup);
    FAIL() << "no error, expected " << words;
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
  }
}

TEST(GeoInputsTest, BadGeographicInputsAreRefusedNamingTheField) {
  const std::string start = GeoText(GeoOf(0, 0));
  ExpectRefused(SetupOf("initial_pose_geo: " + start + "\n"), std::nullopt,
                "initial_pose_geo: the scene is not georeferenced");
  ExpectRefused(SetupOf("initial_pose_geo: " + start + "\ninitial_pose_ned: {position_m: {z: 5}, orientation: {w: 1}}\n"),
                TestScene(), "initial_pose_geo and initial_pose_ned exclude each other");
  ExpectRefused(SetupOf("initial_pose_geo: {lat_deg: 95, lon_deg: 5.35}\n"), TestScene(),
                "initial_pose_geo (95, 5.35) must lie in [-90, 90]");
  ExpectRefused(SetupOf("initial_pose_geo: {lat_deg: 43.31, lon_deg: 5.35}\n"), TestScene(),
                "initial_pose_geo (43.31, 5.35) lies off the terrain");
  ExpectRefused(SetupOf("mission: {waypoints: {speed_mps: 0.5, waypoints: [{north_m: 3, position_geo: " + start +
                        ", depth_m: 6}]}}\n"),
                TestScene(), "mission.waypoints.waypoints[0].position_geo and north_m/east_m exclude each other");
}

TEST(GeoInputsTest, ARunStartsWhereItsLatLonSaysOnAUtmRaster) {
  const v1::SceneDescription scene =
      scene_test::SceneOfRaster("plane.tif", scene_test::UtmPlane(60, -30.0, 0.0, 0.0));
  RunSetup setup = SetupOf("initial_pose_geo: {lat_deg: 43.3012, lon_deg: 5.3451, depth_m: 5}\n");
  setup.scene = scene;
  setup.vehicles[0].commands.push_back(v1::CommandSegment());
  setup.scenario.set_duration_s(1.0);
  setup.scenario.set_trajectory_rate_hz(1.0);
  const std::string out = ::testing::TempDir() + "geo_inputs_run";
  std::filesystem::remove_all(out);
  auto connection = RenderConnection::Open("");
  (void)RunMission(setup, *connection, out);
  std::ifstream in(out + "/trajectory.csv");
  std::string header, first;
  std::getline(in, header);
  std::getline(in, first);
  // The first row's lat/lon, through the scene's own frame, are the ones given.
  const std::string lat_lon = first.substr(first.rfind(',', first.rfind(',') - 1) + 1);
  std::istringstream cells(lat_lon);
  double lat = 0, lon = 0;
  char comma = 0;
  cells >> lat >> comma >> lon;
  EXPECT_NEAR(lat, 43.3012, 1e-10);
  EXPECT_NEAR(lon, 5.3451, 1e-10);
}

// The shipped example (README): loads with its lat/lon kept for later, then starts a run
// where its initial_pose_geo says, its survey corner resolved into NED metres.
TEST(GeoInputsTest, TheShippedGeoSurveyStartsAtItsLatLon) {
  RunSetup setup = LoadScenarioRun(kSource + "/dynamics_client/scenarios/remus_geo_survey.yaml");
  ASSERT_TRUE(HasGeoInputs(setup));
  const v1::GeoPose start = setup.scenario.initial_pose_geo();
  setup.scenario.set_duration_s(2.0);
  auto connection = RenderConnection::Open("");
  ResolveRunGeoInputs(&setup, *connection);
  EXPECT_FALSE(HasGeoInputs(setup));
  // The corner (UTM 686740 E, 4790038 N) lies 60 m south and 61 m west of the raster's
  // centre (686801 E, 4790099 N), turned by UTM's 1.6 deg grid convergence: within 3 m.
  const v1::RectangleArea& corner = setup.vehicles[0].mission->survey().rectangle();
  EXPECT_NEAR(corner.origin_north_m(), -61.0, 3.0);
  EXPECT_NEAR(corner.origin_east_m(), -61.0, 3.0);
  const std::string out = ::testing::TempDir() + "geo_survey_run";
  std::filesystem::remove_all(out);
  (void)RunMission(setup, *connection, out);
  std::ifstream in(out + "/trajectory.csv");
  std::string header, first;
  std::getline(in, header);
  std::getline(in, first);
  const size_t lon_comma = first.rfind(',');
  const size_t lat_comma = first.rfind(',', lon_comma - 1);
  EXPECT_NEAR(std::stod(first.substr(lat_comma + 1)), start.lat_deg(), 1e-10);
  EXPECT_NEAR(std::stod(first.substr(lon_comma + 1)), start.lon_deg(), 1e-10);
}

}  // namespace
}  // namespace bathyray
