#include "dynamics_client/mission/trajectory_log.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "dynamics_client/dynamics/vehicle_model.h"
#include "dynamics_client/dynamics/vehicle_plant.h"
#include "dynamics_client/environment/environment_model.h"
#include "dynamics_client/guidance/mission_controller.h"
#include "proto/message_file.h"

namespace bathyray {
namespace {

std::vector<std::string> Lines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::vector<std::string> Cells(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream ss(line);
  for (std::string cell; std::getline(ss, cell, ',');) cells.push_back(cell);
  return cells;
}

struct Uris {
  Uris() {
    v1::VehicleSpec spec;
    LoadMessageFile(std::string(BATHYRAY_SOURCE_DIR) + "/dynamics_client/vehicles/uris.yaml",
                    &spec);
    model = MakeVehicleModel(spec);
  }
  VehiclePlant MakePlant(double depth_m) const {
    VehicleState initial;
    initial.p_WB_W_m = {10.0, 20.0, depth_m};
    return VehiclePlant(model, environment, 1, initial);
  }
  VehicleModel model;
  EnvironmentModel environment;
};

TEST(TrajectoryLogTest, HeaderIsTheLeadingColumnsThenTheActuatorsThenTheMission) {
  const Uris uris;
  const VehiclePlant plant = uris.MakePlant(5.0);
  const std::string path = ::testing::TempDir() + "trajectory_log_header.csv";
  {
    TrajectoryLog log(path, plant, /*has_mission=*/true);
    log.Close();
  }
  std::string expected = kTrajectoryCsvHeader;
  for (const std::string& column : plant.actuator_column_names()) {
    expected += ",";
    expected += column;
  }
  for (std::string_view column : MissionStatusColumnNames()) {
    expected += ",";
    expected += column;
  }
  const std::vector<std::string> lines = Lines(path);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0], expected);
  EXPECT_EQ(Cells(lines[0])[13], plant.actuator_column_names().front());
}

TEST(TrajectoryLogTest, EachRowIsTheStateAtItsTimeWithOneValuePerColumn) {
  const Uris uris;
  VehiclePlant plant = uris.MakePlant(5.0);
  v1::MissionSpec spec;
  v1::Waypoint* waypoint = spec.mutable_waypoints()->add_waypoints();
  waypoint->set_north_m(60.0);
  waypoint->set_east_m(20.0);
  waypoint->set_depth_m(5.0);
  spec.mutable_waypoints()->set_speed_mps(0.5);
  const MissionController mission(spec, uris.model);
  const std::string path = ::testing::TempDir() + "trajectory_log_rows.csv";
  TrajectoryLog log(path, plant, /*has_mission=*/true);
  log.WriteRow(0.0, plant, &mission);
  ActuatorCommands commands;
  commands.thruster.assign(uris.model.thrusters.size(), 800.0);
  plant.Step(commands, 0.01);
  log.WriteRow(0.01, plant, &mission);
  log.Close();

  const std::vector<std::string> lines = Lines(path);
  ASSERT_EQ(lines.size(), 3u);
  const size_t columns = Cells(lines[0]).size();
  EXPECT_EQ(columns, 13 + plant.actuator_column_names().size() + kMissionStatusColumnCount);
  const std::vector<std::string> first = Cells(lines[1]);
  ASSERT_EQ(first.size(), columns);
  EXPECT_EQ(first[0], "0");
  EXPECT_EQ(first[1], "10");
  EXPECT_EQ(first[2], "20");
  EXPECT_EQ(first[3], "5");
  EXPECT_EQ(first[7], "0");  // u at rest
  const std::vector<std::string> second = Cells(lines[2]);
  ASSERT_EQ(second.size(), columns);
  EXPECT_EQ(second[0], "0.01");
  EXPECT_EQ(std::stod(second[13]), 800.0);  // the first thruster's command
}

TEST(TrajectoryLogTest, WithoutAMissionNoMissionColumns) {
  const Uris uris;
  const VehiclePlant plant = uris.MakePlant(2.0);
  const std::string path = ::testing::TempDir() + "trajectory_log_plain.csv";
  TrajectoryLog log(path, plant, /*has_mission=*/false);
  log.WriteRow(0.5, plant, nullptr);
  log.Close();
  const std::vector<std::string> lines = Lines(path);
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(Cells(lines[0]).size(), 13 + plant.actuator_column_names().size());
  EXPECT_EQ(Cells(lines[1]).size(), Cells(lines[0]).size());
  EXPECT_EQ(Cells(lines[1])[0], "0.5");
}

}  // namespace
}  // namespace bathyray
