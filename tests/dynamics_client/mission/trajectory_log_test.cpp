#include "dynamics_client/mission/trajectory_log.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <span>
#include <sstream>
#include <string>
#include <vector>

#include "dynamics_client/dynamics/vehicle_model.h"
#include "dynamics_client/dynamics/vehicle_plant.h"
#include "dynamics_client/environment/environment_model.h"
#include "dynamics_client/guidance/mission_controller.h"
#include "proto/geodesy.h"
#include "proto/message_file.h"
#include "proto/number_text.h"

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

TEST(TrajectoryLogTest, AGeoreferencedSceneEndsEachRowWithTheLatLonOfItsPosition) {
  const Uris uris;
  const VehiclePlant plant = uris.MakePlant(5.0);  // at north 10, east 20, depth 5
  v1::GeoPoint origin;
  origin.set_lat_deg(43.3);
  origin.set_lon_deg(5.35);
  const LocalTangentFrame frame(origin);
  const std::string path = ::testing::TempDir() + "trajectory_log_geo.csv";
  TrajectoryLog log(path, plant, /*has_mission=*/false, &frame);
  log.WriteRow(0.0, plant, nullptr);
  log.Close();
  const std::vector<std::string> lines = Lines(path);
  ASSERT_EQ(lines.size(), 2u);
  const std::vector<std::string> header = Cells(lines[0]);
  ASSERT_EQ(header.size(), 13 + plant.actuator_column_names().size() + 2);
  EXPECT_EQ(header[header.size() - 2], "lat_deg");
  EXPECT_EQ(header[header.size() - 1], "lon_deg");
  EXPECT_EQ(header[header.size() - 3], plant.actuator_column_names().back());
  const std::vector<std::string> row = Cells(lines[1]);
  ASSERT_EQ(row.size(), header.size());
  Eigen::Vector3d p(10.0, 20.0, 5.0);
  frame.GeodeticFromNed(std::span<Eigen::Vector3d>(&p, 1));
  EXPECT_EQ(row[row.size() - 2], ExactNumber(p.x()));
  EXPECT_EQ(row[row.size() - 1], ExactNumber(p.y()));
  // 10 m north and 20 m east of the origin: 9.0e-5 deg of latitude, 2.5e-4 of longitude.
  EXPECT_NEAR(std::stod(row[row.size() - 2]), 43.3 + 10.0 / 111100.0, 2e-6);
  EXPECT_NEAR(std::stod(row[row.size() - 1]), 5.35 + 20.0 / (111400.0 * std::cos(43.3 * std::numbers::pi / 180.0)),
              2e-6);
}

}  // namespace
}  // namespace bathyray
