#include "dynamics_client/mission/run_summary.h"

#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "dynamics_client/mission/run_seeds.h"

namespace bathyray {
namespace {

nlohmann::json ReadJson(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

TEST(RunSummaryTest, TheFirstErrorIsTheEarliestRequestsWhateverOrderFailuresArriveIn) {
  RunSummary run;
  CountFailedFrame(7, "sidescan: ", "late server", &run);
  CountFailedFrame(3, "dvl ray: ", "render server lost", &run);
  CountFailedFrame(5, "echo: ", "bad spec", &run);
  EXPECT_EQ(run.frames_failed, 3u);
  EXPECT_EQ(run.first_error_sequence, 3u);
  EXPECT_EQ(run.first_error, "dvl ray: render server lost");
}

TEST(RunSummaryTest, SummaryJsonWritesOptionalFieldsOnlyWhenTheyApply) {
  RunSummary run;
  run.scenario_name = "s";
  run.steps = 10;
  VehicleSummary plain;
  plain.name = "a";
  VehicleSummary flown;
  flown.name = "b";
  flown.out_subdir = "vehicles/b";
  flown.has_mission = true;
  flown.mission_finished = true;
  flown.collisions = 2;
  flown.first_collision_t_s = 1.5;
  flown.end_ned_m = {1.0, 2.0, 3.0};
  SensorSummary sensor;
  sensor.name = "echo";
  sensor.kind = "echo_sounder";
  sensor.frames = 4;
  flown.sensors.push_back(sensor);
  run.vehicles = {plain, flown};
  run.faults.push_back({2.0, "", "render server lost", false});
  const std::string path = ::testing::TempDir() + "run_summary_test.json";
  WriteSummaryJson(run, path);

  const nlohmann::json json = ReadJson(path);
  EXPECT_FALSE(json.contains("first_error"));
  EXPECT_EQ(json["steps"], 10);
  const nlohmann::json& a = json["vehicles"][0];
  EXPECT_EQ(a["outputs"], ".");
  EXPECT_FALSE(a.contains("mission_finished"));
  EXPECT_FALSE(a.contains("first_collision_t_s"));
  const nlohmann::json& b = json["vehicles"][1];
  EXPECT_EQ(b["outputs"], "vehicles/b");
  EXPECT_EQ(b["mission_finished"], true);
  EXPECT_EQ(b["first_collision_t_s"], 1.5);
  EXPECT_EQ(b["end_ned_m"], nlohmann::json::array({1.0, 2.0, 3.0}));
  EXPECT_EQ(b["sensors"][0]["kind"], "echo_sounder");
  EXPECT_EQ(b["sensors"][0]["frames"], 4);
  EXPECT_EQ(json["faults"][0]["event"], "end");
  EXPECT_EQ(json["faults"][0]["fault"], "render server lost");

  CountFailedFrame(1, "echo: ", "bad", &run);
  WriteSummaryJson(run, path);
  EXPECT_EQ(ReadJson(path)["first_error"], "echo: bad");
}

TEST(RunSummaryTest, RunJsonEchoesTheScenarioAndListsEverySeed) {
  RunSetup setup;
  setup.scenario.set_name("two");
  setup.scenario.set_seed(7);
  setup.vehicles.resize(2);
  setup.vehicles[0].name = "remus";
  setup.vehicles[1].name = "uris";
  setup.vehicles[1].sensors.resize(2);
  setup.vehicles[1].sensors[0].set_name("downward");
  setup.vehicles[1].sensors[1].set_name("imu");
  const std::string path = ::testing::TempDir() + "run_summary_test_run.json";
  WriteRunJson(setup, RunSummary{}, path);

  const nlohmann::json json = ReadJson(path);
  EXPECT_EQ(json["scenario"]["name"], "two");
  EXPECT_EQ(json["seeds"]["scenario"], 7);
  EXPECT_EQ(json["seeds"]["vehicles"][0]["vehicle"], VehicleSeed(7, 0));
  EXPECT_EQ(json["seeds"]["vehicles"][1]["name"], "uris");
  EXPECT_EQ(json["seeds"]["vehicles"][1]["sensors"]["imu"], SensorSeed(7, 1, 1));
  EXPECT_TRUE(json["summary"].contains("vehicles"));
}

}  // namespace
}  // namespace bathyray
