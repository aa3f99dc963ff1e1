#include "dynamics_client/mission/mission_runner.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <span>
#include <sstream>

#include "dynamics_client/mission/scene_file.h"
#include "dynamics_client/sensors/default_specs.h"
#include "dynamics_client/transport/scene_calls.h"
#include "proto/frames.h"
#include "proto/geodesy.h"
#include "proto/message_file.h"
#include "proto/number_text.h"
#include "proto/proto_conversions.h"
#include "proto/scene_upload.h"
#include "tests/render_server/scene/synthetic_raster.h"

namespace bathyray {
namespace {

const std::string kSource = BATHYRAY_SOURCE_DIR;
// URIS's four thrusters (command, rpm, thrust each), then the current's north and
// east components and the submerged fraction.
constexpr size_t kUrisActuatorColumns = 4 * 3 + 3;

std::vector<std::vector<std::string>> ReadCsv(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::vector<std::string>> rows;
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    rows.push_back(cells);
  }
  return rows;
}

// URIS surging at 1000 rpm over the flat 30 m seabed, echo-sounder at 10 Hz.
RunSetup SurgeOverFlatSeabed() {
  RunSetup setup = MakeOpenLoopRun(kSource + "/dynamics_client/vehicles/uris.yaml", 10.0,
                                   {{"motor0", 1000}, {"motor1", 1000}},
                                   kSource + "/terrains/flat_30m.asc");
  setup.vehicles[0].initial_pose_ned.mutable_position_m()->set_x(100.0);
  setup.scenario.set_trajectory_rate_hz(10.0);
  setup.vehicles[0].sensors[0].set_rate_hz(10.0);
  return setup;
}

TEST(MissionRunnerTest, WritesTrajectoryAndSensorLogsThatMatchTheAnalyticRun) {
  const std::string out = ::testing::TempDir() + "mission_runner_surge";
  std::filesystem::remove_all(out);
  auto connection = RenderConnection::Open("");
  const RunSummary summary = RunMission(SurgeOverFlatSeabed(), *connection, out);
  EXPECT_EQ(summary.steps, 1000u);
  EXPECT_EQ(summary.frames_requested, 101u);
  EXPECT_EQ(summary.frames_ok, 101u);
  EXPECT_EQ(summary.frames_failed, 0u);

  const auto trajectory = ReadCsv(out + "/trajectory.csv");
  ASSERT_EQ(trajectory.size(), 102u);  // header + 0, 0.1, ..., 10 s
  EXPECT_EQ(trajectory[0].size(), 13u + kUrisActuatorColumns);
  EXPECT_EQ(trajectory[0][0], "t_s");
  EXPECT_EQ(trajectory[0][7], "u_mps");
  const auto& last = trajectory.back();
  EXPECT_EQ(last[0], "10");
  const double u_ss = 2.0 * 0.00001434760 * 1000.0 * 1000.0 / 17.51;
  const double tau_s = 59.4462 / 17.51;
  EXPECT_NEAR(std::stod(last[7]), u_ss * (1.0 - std::exp(-10.0 / tau_s)), 1e-4 * u_ss);
  EXPECT_NEAR(std::stod(last[1]), 100.0 + u_ss * (10.0 - tau_s * (1.0 - std::exp(-10.0 / tau_s))),
              1e-3);
  EXPECT_EQ(last[3], "5");  // pure surge keeps the depth

  // The transducer is 0.175 m below the CG at 5 m: 24.825 m to the 30 m seabed.
  const auto echo = ReadCsv(out + "/sensors/downward.csv");
  ASSERT_EQ(echo.size(), 102u);
  for (size_t i = 1; i < echo.size(); ++i) {
    EXPECT_EQ(echo[i][2], "0") << "status of frame " << i;
    EXPECT_EQ(echo[i][3], "1");
    EXPECT_NEAR(std::stod(echo[i][4]), 24.825, 0.1) << "frame " << i;
    EXPECT_NEAR(std::stod(echo[i][8]), 30.0, 1e-3);
  }
  std::ifstream jsonl(out + "/sensors/downward.jsonl");
  int lines = 0;
  for (std::string line; std::getline(jsonl, line);) ++lines;
  EXPECT_EQ(lines, 101);
  ASSERT_EQ(summary.vehicles.size(), 1u);
  ASSERT_EQ(summary.vehicles[0].sensors.size(), 1u);
  EXPECT_EQ(summary.vehicles[0].sensors[0].returns, 101u);
}

TEST(MissionRunnerTest, SameRunSameBytes) {
  auto connection = RenderConnection::Open("");
  const std::string a = ::testing::TempDir() + "mission_runner_a";
  const std::string b = ::testing::TempDir() + "mission_runner_b";
  // Several thruster commands: protobuf's map order must not reach run.json.
  RunSetup setup = SurgeOverFlatSeabed();
  for (const char* name : {"motor2", "motor3"}) {
    (*setup.scenario.mutable_commands(0)->mutable_thruster_rpm())[name] = 10.0;
  }
  WriteRunJson(setup, RunMission(SurgeOverFlatSeabed(), *connection, a), a + "/run.json");
  RunSetup copy;
  copy.scenario.CopyFrom(setup.scenario);  // a new map, filled afresh
  copy.vehicles = setup.vehicles;
  WriteRunJson(copy, RunMission(SurgeOverFlatSeabed(), *connection, b), b + "/run.json");
  for (const char* file : {"/trajectory.csv", "/sensors/downward.csv", "/sensors/downward.jsonl",
                           "/run.json"}) {
    EXPECT_EQ(ReadFileBytes(a + file), ReadFileBytes(b + file)) << file;
  }
}

TEST(MissionRunnerTest, UnreachableServerFailsClearly) {
  auto connection = RenderConnection::Open("127.0.0.1:1");
  const std::string out = ::testing::TempDir() + "mission_runner_unreachable";
  try {
    RunMission(SurgeOverFlatSeabed(), *connection, out);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no render server of render server(s) 127.0.0.1:1 is reachable"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace bathyray

namespace bathyray {
namespace {

std::string ReadAll(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The status column (2) of the echo-sounder rows whose t_s (column 0) is in [from, to).
std::vector<std::string> EchoStatuses(const std::vector<std::vector<std::string>>& rows,
                                      double from_s, double to_s) {
  std::vector<std::string> statuses;
  for (size_t i = 1; i < rows.size(); ++i) {
    const double t_s = std::stod(rows[i][0]);
    if (t_s >= from_s - 1e-9 && t_s < to_s - 1e-9) statuses.push_back(rows[i][2]);
  }
  return statuses;
}

TEST(MissionRunnerFaultsTest, ScheduledFaultsFireAtTheirTimesAndTheRunCompletes) {
  RunSetup setup = MakeOpenLoopRun(kSource + "/dynamics_client/vehicles/uris.yaml", 6.0,
                                   {{"motor0", 1000}, {"motor1", 1000}},
                                   kSource + "/terrains/flat_30m.asc");
  setup.scenario.set_trajectory_rate_hz(10.0);
  setup.vehicles[0].sensors[0].set_rate_hz(10.0);
  auto add = [&](double start_s, double end_s) {
    v1::FaultEvent* event = setup.scenario.add_faults();
    event->set_start_s(start_s);
    event->set_end_s(end_s);
    return event;
  };
  v1::FaultEvent* thruster = add(2.0, 0.0);
  thruster->mutable_thruster_fault()->set_thruster("motor0");
  thruster->mutable_thruster_fault()->set_efficiency(0.0);
  v1::FaultEvent* dropout = add(1.0, 2.0);
  dropout->mutable_sensor_fault()->set_sensor("downward");
  dropout->mutable_sensor_fault()->set_kind(v1::SENSOR_FAULT_DROPOUT);
  add(3.0, 4.0)->mutable_render_server_loss();
  ValidateRunSetup(setup, "test");

  const std::string out = ::testing::TempDir() + "mission_runner_faults";
  std::filesystem::remove_all(out);
  auto connection = RenderConnection::Open("");
  const RunSummary summary = RunMission(setup, *connection, out);
  WriteRunJson(setup, summary, out + "/run.json");

  // Three starts, two ends (the thruster failure lasts to the end), at their times.
  ASSERT_EQ(summary.faults.size(), 5u);
  EXPECT_EQ(summary.faults[0].t_s, 1.0);
  EXPECT_TRUE(summary.faults[0].started);
  EXPECT_EQ(summary.faults[1].t_s, 2.0);
  EXPECT_FALSE(summary.faults[1].started);  // dropout ends before the thruster starts
  EXPECT_EQ(summary.faults[2].t_s, 2.0);
  EXPECT_TRUE(summary.faults[2].started);
  EXPECT_EQ(summary.faults[3].t_s, 3.0);
  EXPECT_EQ(summary.faults[4].t_s, 4.0);
  EXPECT_EQ(summary.steps, 600u);

  const auto echo = ReadCsv(out + "/sensors/downward.csv");
  ASSERT_EQ(echo.size(), 62u);
  for (const std::string& status : EchoStatuses(echo, 0.0, 1.0)) EXPECT_EQ(status, "0");
  for (const std::string& status : EchoStatuses(echo, 1.0, 2.0)) EXPECT_EQ(status, "14");
  for (const std::string& status : EchoStatuses(echo, 2.0, 3.0)) EXPECT_EQ(status, "0");
  for (const std::string& status : EchoStatuses(echo, 3.0, 4.0)) EXPECT_EQ(status, "14");
  for (const std::string& status : EchoStatuses(echo, 4.0, 6.1)) EXPECT_EQ(status, "0");
  EXPECT_EQ(summary.frames_failed, 20u);
  EXPECT_EQ(summary.frames_failed_by_faults, 20u);  // all of them on purpose
  EXPECT_EQ(summary.frames_ok, 41u);

  // Symmetric thrust: no yaw rate until motor0 fails at 2 s, then URIS turns.
  const auto trajectory = ReadCsv(out + "/trajectory.csv");
  for (size_t i = 1; i < trajectory.size(); ++i) {
    const double t_s = std::stod(trajectory[i][0]);
    const double r_radps = std::stod(trajectory[i][12]);
    if (t_s <= 2.0) {
      EXPECT_EQ(r_radps, 0.0) << "t = " << t_s;
    } else if (t_s >= 3.0) {
      EXPECT_GT(std::abs(r_radps), 1e-3) << "t = " << t_s;
    }
  }
  const std::string run_json = ReadAll(out + "/run.json");
  EXPECT_NE(run_json.find("\"render_server_loss\""), std::string::npos);
  EXPECT_NE(run_json.find("\"faults\""), std::string::npos);
  EXPECT_NE(run_json.find("\"seeds\""), std::string::npos);
}

TEST(MissionRunnerSensorsTest, InternalSensorsSampleAtTheirRatesAndTheDvlLocksOnTheSeabed) {
  RunSetup setup = MakeOpenLoopRun(kSource + "/dynamics_client/vehicles/uris.yaml", 2.0,
                                   {{"motor0", 600}, {"motor1", 600}},
                                   kSource + "/terrains/flat_30m.asc");
  setup.scenario.set_seed(7);
  auto& sensors = setup.vehicles[0].sensors;
  v1::SensorConfig dvl;
  dvl.set_name("dvl");
  dvl.set_rate_hz(5.0);
  dvl.mutable_dvl()->set_beam_angle_rad(0.5235987755982988);  // 30 deg Janus beams
  dvl.mutable_dvl()->set_max_altitude_m(60.0);
  dvl.mutable_dvl()->set_beam_half_angle_rad(0.01);
  *dvl.mutable_dvl()->mutable_mount_body() = MakePoseProto({0.0, 0.0, 0.0}, RollPitchYaw{});
  sensors.push_back(dvl);
  v1::SensorConfig depth;
  depth.set_name("depth");
  depth.set_rate_hz(10.0);
  *depth.mutable_pressure_depth()->mutable_mount_body() =
      MakePoseProto({0.0, 0.0, 0.0}, RollPitchYaw{});
  sensors.push_back(depth);
  ValidateRunSetup(setup, "test");

  const std::string out = ::testing::TempDir() + "mission_runner_internal";
  std::filesystem::remove_all(out);
  auto connection = RenderConnection::Open("");
  const RunSummary summary = RunMission(setup, *connection, out);
  EXPECT_EQ(summary.frames_failed, 0u) << summary.first_error;

  const auto dvl_rows = ReadCsv(out + "/sensors/dvl.csv");
  ASSERT_EQ(dvl_rows.size(), 12u);  // header + 0, 0.2, ..., 2 s
  ASSERT_EQ(dvl_rows[0][6], "altitude_m");
  for (size_t i = 1; i < dvl_rows.size(); ++i) {
    EXPECT_EQ(dvl_rows[i][1], "1") << "row " << i;  // valid
    EXPECT_EQ(dvl_rows[i][2], "1") << "row " << i;  // bottom lock
    // 5 m deep over the 30 m seabed (the beams' cones and range bins cost a little).
    EXPECT_NEAR(std::stod(dvl_rows[i][6]), 25.0, 0.3) << "row " << i;
  }
  const auto depth_rows = ReadCsv(out + "/sensors/depth.csv");
  ASSERT_EQ(depth_rows.size(), 22u);
  for (size_t i = 1; i < depth_rows.size(); ++i) {
    EXPECT_NEAR(std::stod(depth_rows[i][2]), 5.0, 0.05) << "row " << i;
  }
  ASSERT_EQ(summary.vehicles[0].sensors.size(), 3u);
  EXPECT_EQ(summary.vehicles[0].sensors[1].kind, "dvl");
  EXPECT_EQ(summary.vehicles[0].sensors[1].frames, 11u);
  EXPECT_EQ(summary.vehicles[0].sensors[1].returns, 11u);

  // Same scenario, same seed: the same bytes, internal sensors included.
  const std::string again = ::testing::TempDir() + "mission_runner_internal_again";
  std::filesystem::remove_all(again);
  RunMission(setup, *connection, again);
  for (const char* file : {"/trajectory.csv", "/sensors/dvl.csv", "/sensors/depth.csv"}) {
    EXPECT_EQ(ReadFileBytes(out + file), ReadFileBytes(again + file)) << file;
  }
}

TEST(MissionRunnerDemoTest, RemusSurveyScenarioFliesItsLinesThroughItsFaults) {
  RunSetup setup = LoadScenarioRun(kSource + "/dynamics_client/scenarios/remus_survey.yaml");
  setup.scenario.set_duration_s(140.0);  // past both faults
  const std::string out = ::testing::TempDir() + "mission_runner_remus";
  std::filesystem::remove_all(out);
  auto connection = RenderConnection::Open("");
  const RunSummary summary = RunMission(setup, *connection, out);
  EXPECT_EQ(summary.faults.size(), 4u);
  EXPECT_GT(summary.frames_failed, 0u);
  EXPECT_EQ(summary.frames_failed, summary.frames_failed_by_faults) << summary.first_error;
  // Survey progress: the mission has moved past its first waypoints and the DVL held
  // bottom lock near the commanded 10 m altitude on the line.
  const auto trajectory = ReadCsv(out + "/trajectory.csv");
  ASSERT_GT(trajectory.size(), 2u);
  size_t waypoint_column = 0;
  for (size_t c = 0; c < trajectory[0].size(); ++c) {
    if (trajectory[0][c] == "mission_waypoint") waypoint_column = c;
  }
  ASSERT_GT(waypoint_column, 0u);
  EXPECT_GE(std::stod(trajectory.back()[waypoint_column]), 2.0);
  const auto dvl = ReadCsv(out + "/sensors/dvl.csv");
  int locked_near_10_m = 0;
  for (size_t i = 1; i < dvl.size(); ++i) {
    const double t_s = std::stod(dvl[i][0]);
    if (t_s > 60.0 && t_s < 110.0 && dvl[i][2] == "1" && std::abs(std::stod(dvl[i][6]) - 10.0) < 2.5) {
      ++locked_near_10_m;
    }
  }
  // Of the 250 samples over those 50 s, crossing the 6 m mound at N 140, E 60.
  EXPECT_GT(locked_near_10_m, 225);
  // During the server loss the DVL has no bottom lock (water track).
  for (size_t i = 1; i < dvl.size(); ++i) {
    const double t_s = std::stod(dvl[i][0]);
    if (t_s >= 120.0 && t_s < 130.0) {
      EXPECT_EQ(dvl[i][2], "0") << "t = " << t_s;
    }
  }
}

TEST(MissionRunnerCameraTest, ScenarioCameraFramesAreNumberedWithTheirTimesAndPoses) {
  RunSetup setup = MakeOpenLoopRun(kSource + "/dynamics_client/vehicles/uris.yaml", 1.0,
                                   {{"motor0", 800}, {"motor1", 800}},
                                   kSource + "/terrains/flat_30m.asc");
  v1::SensorConfig camera;
  camera.set_name("cam");
  camera.set_rate_hz(4.0);
  *camera.mutable_camera() = DefaultCameraSpec();
  camera.mutable_camera()->set_width_px(160);
  camera.mutable_camera()->set_height_px(120);
  camera.mutable_camera()->set_want_depth(true);
  setup.vehicles[0].sensors.push_back(camera);
  ValidateRunSetup(setup, "test");
  const std::string out = ::testing::TempDir() + "mission_runner_camera";
  std::filesystem::remove_all(out);
  auto connection = RenderConnection::Open("");
  const RunSummary summary = RunMission(setup, *connection, out);
  EXPECT_EQ(summary.frames_failed, 0u) << summary.first_error;
  const auto rows = ReadCsv(out + "/sensors/cam.csv");
  ASSERT_EQ(rows.size(), 6u);  // header + t = 0, 0.25, 0.5, 0.75, 1
  EXPECT_EQ(rows[0][0], "frame");
  for (size_t i = 1; i < rows.size(); ++i) {
    EXPECT_EQ(std::stod(rows[i][1]), 0.25 * static_cast<double>(i - 1));
    EXPECT_EQ(rows[i][2], "0");
    const std::string file = rows[i][10];
    EXPECT_TRUE(std::filesystem::exists(out + "/sensors/cam/" + file)) << file;
  }
  EXPECT_TRUE(std::filesystem::exists(out + "/sensors/cam/000004_depth.tiff"));
  // The camera rides with the vehicle: its north coordinate grows as URIS surges.
  EXPECT_GT(std::stod(rows[5][3]), std::stod(rows[1][3]));
}

TEST(MissionRunnerVehiclesTest, TwoVehiclesFlyTheirOwnCommandsIntoTheirOwnFolders) {
  const std::string path = ::testing::TempDir() + "two_uris.yaml";
  std::ofstream(path) << "duration_s: 3\nscene_file: " << kSource << "/terrains/flat_30m.asc\n"
                      << "vehicles:\n"
                      << "  - name: left\n    vehicle_file: " << kSource
                      << "/dynamics_client/vehicles/uris.yaml\n"
                      << "    commands: [{start_s: 0, thruster_rpm: {motor0: 800, motor1: 800}}]\n"
                      << "  - name: right\n    vehicle_file: " << kSource
                      << "/dynamics_client/vehicles/uris.yaml\n"
                      << "    initial_pose_ned: {position_m: {x: 50, y: 100, z: 8}, orientation: {w: 1}}\n";
  const RunSetup setup = LoadScenarioRun(path);
  const std::string out = ::testing::TempDir() + "mission_runner_two";
  std::filesystem::remove_all(out);
  auto connection = RenderConnection::Open("");
  const RunSummary summary = RunMission(setup, *connection, out);
  ASSERT_EQ(summary.vehicles.size(), 2u);
  EXPECT_GT(summary.vehicles[0].distance_m, 0.5);   // surging
  EXPECT_LT(summary.vehicles[1].distance_m, 0.05);  // no command: it stays put
  const auto left = ReadCsv(out + "/vehicles/left/trajectory.csv");
  const auto right = ReadCsv(out + "/vehicles/right/trajectory.csv");
  ASSERT_GT(left.size(), 2u);
  ASSERT_GT(right.size(), 2u);
  EXPECT_EQ(right[1][3], "8");
  // Each vehicle's echo-sounder sees the seabed from its own depth.
  const auto right_echo = ReadCsv(out + "/vehicles/right/sensors/downward.csv");
  ASSERT_GT(right_echo.size(), 1u);
  EXPECT_NEAR(std::stod(right_echo[1][4]), 30.0 - 8.0 - 0.175, 0.1);
}

// URIS surging for 2 s, trajectory at 10 Hz, over scene.
RunSetup ShortSurgeOver(const v1::SceneDescription& scene) {
  RunSetup setup = MakeOpenLoopRun(kSource + "/dynamics_client/vehicles/uris.yaml", 2.0,
                                   {{"motor0", 1000}, {"motor1", 1000}},
                                   kSource + "/terrains/flat_30m.asc");
  setup.scene = scene;
  setup.scenario.set_trajectory_rate_hz(10.0);
  setup.vehicles[0].initial_pose_ned = MakePoseProto({-50.0, 10.0, 5.0}, RollPitchYaw{});
  return setup;
}

TEST(MissionRunnerGeoTest, TrajectoryOfAGeoreferencedSceneEndsWithLatLonOfEachRowsPosition) {
  // A flat seabed 30 m deep, 300 m x 300 m in UTM zone 31N (43.3 N 5.35 E).
  const v1::SceneDescription scene = scene_test::SceneOfRaster("plane.tif", scene_test::UtmPlane(60, -30.0, 0.0, 0.0));
  const std::string out = ::testing::TempDir() + "mission_runner_geo";
  std::filesystem::remove_all(out);
  auto connection = RenderConnection::Open("");
  const RunSummary summary = RunMission(ShortSurgeOver(scene), *connection, out);
  EXPECT_EQ(summary.frames_failed, 0u);

  // The frame the server placed the terrain in (its default geo_origin).
  v1::SceneInfo info;
  ASSERT_TRUE(UploadSceneBundle(*connection, ChunkSceneBundle(scene, ComputeSceneId(scene)), &info).ok());
  ASSERT_TRUE(info.has_geo_origin());
  const LocalTangentFrame frame(info.geo_origin());

  const auto trajectory = ReadCsv(out + "/trajectory.csv");
  ASSERT_EQ(trajectory.size(), 22u);  // header + 0, 0.1, ..., 2 s
  const std::vector<std::string>& header = trajectory[0];
  ASSERT_EQ(header.size(), 13u + kUrisActuatorColumns + 2u);
  EXPECT_EQ(header[header.size() - 2], "lat_deg");
  EXPECT_EQ(header[header.size() - 1], "lon_deg");
  const CrsToWgs84 utm("EPSG:32631");
  for (size_t i = 1; i < trajectory.size(); ++i) {
    const std::vector<std::string>& row = trajectory[i];
    ASSERT_EQ(row.size(), header.size()) << "row " << i;
    Eigen::Vector3d p(std::stod(row[1]), std::stod(row[2]), std::stod(row[3]));
    frame.GeodeticFromNed(std::span<Eigen::Vector3d>(&p, 1));
    EXPECT_EQ(row[row.size() - 2], ExactNumber(p.x())) << "row " << i;
    EXPECT_EQ(row[row.size() - 1], ExactNumber(p.y())) << "row " << i;
    // And on the raster, about 50 m south and 10 m east of its centre (690150 E,
    // 4796850 N) at t = 0, surging north; UTM's grid north is 1.6 deg off true north
    // here, hence metres of slack.
    utm.Invert(std::span<Eigen::Vector3d>(&p, 1));
    EXPECT_NEAR(p.x(), 690150.0 + 10.0, 3.0) << "row " << i;
    EXPECT_GT(p.y(), 4796850.0 - 50.0 - 3.0) << "row " << i;
    EXPECT_LT(p.y(), 4796850.0 - 40.0) << "row " << i;
  }
  EXPECT_NEAR(std::stod(trajectory[1][trajectory[1].size() - 2]), 43.3, 0.05);
  EXPECT_NEAR(std::stod(trajectory[1][trajectory[1].size() - 1]), 5.35, 0.05);
}

TEST(MissionRunnerGeoTest, TrajectoryOfTheSampleBayHasNoLatLon) {
  const std::string out = ::testing::TempDir() + "mission_runner_bay";
  std::filesystem::remove_all(out);
  auto connection = RenderConnection::Open("");
  RunMission(ShortSurgeOver(LoadSceneFile(kSource + "/terrains/sample_bay.asc")), *connection, out);
  const auto trajectory = ReadCsv(out + "/trajectory.csv");
  ASSERT_EQ(trajectory.size(), 22u);
  EXPECT_EQ(trajectory[0].size(), 13u + kUrisActuatorColumns);
  EXPECT_EQ(trajectory[0].back(), "submerged_fraction");  // the last actuator column
  EXPECT_EQ(trajectory[1].size(), trajectory[0].size());
}

}  // namespace
}  // namespace bathyray
