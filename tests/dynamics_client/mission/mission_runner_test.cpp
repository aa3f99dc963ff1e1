#include "dynamics_client/mission/mission_runner.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "proto/message_file.h"

namespace bathyray {
namespace {

const std::string kSource = BATHYRAY_SOURCE_DIR;
// URIS's four thrusters, one command column each.
constexpr size_t kUrisActuatorColumns = 4;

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
  setup.scenario.mutable_initial_pose_ned()->mutable_position_m()->set_x(100.0);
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
  RunMission(SurgeOverFlatSeabed(), *connection, a);
  RunMission(SurgeOverFlatSeabed(), *connection, b);
  for (const char* file : {"/trajectory.csv", "/sensors/downward.csv", "/sensors/downward.jsonl"}) {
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
    EXPECT_NE(std::string(e.what()).find("LoadScene on render server(s) 127.0.0.1:1 failed"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace bathyray
