#include "dynamics_client/mission/run_setup.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>

namespace bathyray {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

const std::string kSource = BATHYRAY_SOURCE_DIR;
const std::string kUris = kSource + "/dynamics_client/vehicles/uris.yaml";

TEST(RunSetupTest, DemoScenarioLoadsWithItsVehicleSceneAndSensors) {
  const RunSetup setup = LoadScenarioRun(kSource + "/dynamics_client/scenarios/uris_survey.yaml");
  ASSERT_EQ(setup.vehicles.size(), 1u);
  const VehicleSetup& v = setup.vehicles[0];
  EXPECT_EQ(v.vehicle.name(), "URIS");
  EXPECT_EQ(v.out_subdir, "");  // one vehicle: outputs at the top of the folder
  EXPECT_EQ(v.vehicle.thrusters_size(), 4);
  ASSERT_EQ(v.sensors.size(), 3u);  // the vehicle's echo-sounder, then the scenario's
  EXPECT_EQ(v.sensors[0].name(), "downward");
  EXPECT_TRUE(v.sensors[0].has_echo_sounder());
  EXPECT_TRUE(v.sensors[1].has_side_scan());
  EXPECT_TRUE(v.sensors[2].has_multibeam());
  EXPECT_EQ(v.initial_pose_ned.position_m().z(), 2.0);
  // The client reads the scene's files and sends their bytes.
  EXPECT_EQ(setup.scene.terrain().file().name(), "sample_bay.asc");
  EXPECT_FALSE(setup.scene.terrain().file().content().empty());
  ASSERT_EQ(setup.scene.objects_size(), 1);
  EXPECT_EQ(setup.scene.objects(0).mesh().name(), "box_2x2x1.off");
  EXPECT_THAT(setup.scene.objects(0).mesh().content(), HasSubstr("OFF"));
}

TEST(RunSetupTest, OpenLoopRunStartsAtTheDocumentedPose) {
  const RunSetup setup = MakeOpenLoopRun(kUris, 5.0, {{"motor0", 500}, {"motor1", 500}},
                                         DefaultScenePath());
  const auto& p = setup.scenario.initial_pose_ned().position_m();
  EXPECT_EQ(p.x(), 20.0);
  EXPECT_EQ(p.y(), 100.0);
  EXPECT_EQ(p.z(), 5.0);
  EXPECT_EQ(setup.scenario.initial_pose_ned().orientation().w(), 1.0);
  EXPECT_EQ(setup.scenario.duration_s(), 5.0);
  EXPECT_EQ(setup.scenario.commands(0).thruster_rpm().at("motor1"), 500.0);
}

TEST(RunSetupTest, UnknownThrusterIsNamedWithTheKnownOnes) {
  EXPECT_THAT([] { MakeOpenLoopRun(kUris, 5.0, {{"motor9", 500}}, DefaultScenePath()); },
              ThrowsMessage<std::runtime_error>(AllOf(
                  HasSubstr("no thruster 'motor9'"), HasSubstr("motor0, motor1, motor2, motor3"))));
}

TEST(RunSetupTest, BadDurationIsNamed) {
  EXPECT_THAT([] { MakeOpenLoopRun(kUris, -1.0, {{"motor0", 1}}, DefaultScenePath()); },
              ThrowsMessage<std::runtime_error>(HasSubstr("duration_s must be in (0, 1e7]")));
}

TEST(RunSetupTest, ScenarioErrorsNameTheFileAndField) {
  const std::string path = ::testing::TempDir() + "bad_scenario.yaml";
  std::ofstream(path) << "vehicle_file: " << kUris << "\nduration_s: 10\nsensors:\n"
                      << "  - {name: extra, rate_hz: 0, echo_sounder: {max_range_m: 5}}\n";
  EXPECT_THAT([&] { LoadScenarioRun(path); },
              ThrowsMessage<std::runtime_error>(
                  AllOf(HasSubstr("bad_scenario.yaml"), HasSubstr("sensors[1].rate_hz"))));
  std::ofstream(path) << "vehicle_file: " << kUris << "\nduration_s: 10\nstep_size: 3\n";
  EXPECT_THAT([&] { LoadScenarioRun(path); },
              ThrowsMessage<std::runtime_error>(
                  AllOf(HasSubstr("bad_scenario.yaml"), HasSubstr("line 3"), HasSubstr("step_size"))));
  std::ofstream(path) << "vehicle_file: no_such_vehicle.yaml\nduration_s: 10\n";
  EXPECT_THAT([&] { LoadScenarioRun(path); },
              ThrowsMessage<std::runtime_error>(HasSubstr("no_such_vehicle.yaml")));
}

TEST(RunSetupTest, SeveralVehiclesEachWithTheirOwnFolderAndSensors) {
  const std::string path = ::testing::TempDir() + "two_vehicles.yaml";
  std::ofstream(path) << "duration_s: 5\nvehicles:\n"
                      << "  - {name: alpha, vehicle_file: " << kUris << "}\n"
                      << "  - name: beta\n    vehicle_file: " << kUris << "\n"
                      << "    initial_pose_ned: {position_m: {x: 1, y: 2, z: 3}, orientation: {w: 1}}\n"
                      << "    sensors: [{name: extra, rate_hz: 2, echo_sounder: {max_range_m: 5}}]\n";
  const RunSetup setup = LoadScenarioRun(path);
  ASSERT_EQ(setup.vehicles.size(), 2u);
  EXPECT_EQ(setup.vehicles[0].name, "alpha");
  EXPECT_EQ(setup.vehicles[0].out_subdir, "vehicles/alpha");
  EXPECT_EQ(setup.vehicles[0].sensors.size(), 1u);
  EXPECT_EQ(setup.vehicles[1].out_subdir, "vehicles/beta");
  EXPECT_EQ(setup.vehicles[1].sensors.size(), 2u);
  EXPECT_EQ(setup.vehicles[1].initial_pose_ned.position_m().z(), 3.0);

  std::ofstream(path) << "duration_s: 5\nvehicles:\n"
                      << "  - {name: alpha, vehicle_file: " << kUris << "}\n"
                      << "  - {name: alpha, vehicle_file: " << kUris << "}\n";
  EXPECT_THAT([&] { LoadScenarioRun(path); },
              ThrowsMessage<std::runtime_error>(HasSubstr("vehicles[1].name 'alpha' is used twice")));
  std::ofstream(path) << "duration_s: 5\nvehicle_file: " << kUris << "\nvehicles:\n"
                      << "  - {name: alpha, vehicle_file: " << kUris << "}\n";
  EXPECT_THAT([&] { LoadScenarioRun(path); },
              ThrowsMessage<std::runtime_error>(HasSubstr("belong inside each vehicles[] entry")));
}

TEST(RunSetupTest, FinCommandsAreCheckedAgainstTheVehicle) {
  EXPECT_THAT([] { MakeOpenLoopRun(kUris, 5.0, {}, DefaultScenePath(), {{"rudder", 5}}); },
              ThrowsMessage<std::runtime_error>(
                  AllOf(HasSubstr("has no fin 'rudder'"), HasSubstr("it has: none"))));
  EXPECT_THROW(ParseNamedValues("rudder=ten", "--fin", "degrees"), std::invalid_argument);
  EXPECT_EQ(ParseNamedValues("rudder=5,stern=-3", "--fin", "degrees").at("stern"), -3.0);
}

TEST(RunSetupTest, ThrustListParsing) {
  const auto rpm = ParseThrustList("motor0=800,motor1=-750.5");
  EXPECT_EQ(rpm.at("motor0"), 800.0);
  EXPECT_EQ(rpm.at("motor1"), -750.5);
  for (const char* bad : {"motor0", "motor0=", "=5", "motor0=fast", "a=1,a=2", "", "m=inf"}) {
    EXPECT_THROW(ParseThrustList(bad), std::invalid_argument) << bad;
  }
}

}  // namespace
}  // namespace bathyray
