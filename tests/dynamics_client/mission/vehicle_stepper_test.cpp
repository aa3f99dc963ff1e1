#include "dynamics_client/mission/vehicle_stepper.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <numbers>
#include <string>
#include <vector>

#include "proto/message_file.h"
#include "proto/proto_conversions.h"

namespace bathyray {
namespace {

VehicleSetup MakeSetup(const std::string& vehicle_file) {
  VehicleSetup setup;
  setup.name = "v";
  std::string path = BATHYRAY_SOURCE_DIR;
  path.append("/dynamics_client/vehicles/").append(vehicle_file);
  LoadMessageFile(path, &setup.vehicle);
  setup.initial_pose_ned = MakePoseProto({10.0, 20.0, 5.0}, RollPitchYaw{});
  return setup;
}

v1::CommandSegment Segment(double start_s, const std::string& thruster, double rpm) {
  v1::CommandSegment segment;
  segment.set_start_s(start_s);
  (*segment.mutable_thruster_rpm())[thruster] = rpm;
  return segment;
}

// The command the plant held over its last step, from its actuator columns.
double HeldCommand(const VehiclePlant& plant, const std::string& thruster) {
  const std::vector<std::string>& names = plant.actuator_column_names();
  const auto it = std::find(names.begin(), names.end(), thruster + "_command");
  EXPECT_NE(it, names.end());
  std::vector<double> values;
  plant.ActuatorColumnValues(&values);
  return values[static_cast<size_t>(it - names.begin())];
}

TEST(VehicleStepperTest, CommandSegmentsApplyFromTheirStartLessANanosecond) {
  VehicleSetup setup = MakeSetup("uris.yaml");
  setup.commands = {Segment(0.0, "motor0", 500.0), Segment(0.05, "motor0", 800.0)};
  const EnvironmentModel environment;
  VehicleStepper stepper(setup, environment, 1, nullptr);
  const double nan = std::numeric_limits<double>::quiet_NaN();

  stepper.UpdateCommands(0.05 - 2e-9, 0.01, nan);
  stepper.Step(0.01);
  EXPECT_EQ(HeldCommand(stepper.plant(), "motor0"), 500.0);
  stepper.UpdateCommands(0.05 - 0.5e-9, 0.01, nan);
  stepper.Step(0.01);
  EXPECT_EQ(HeldCommand(stepper.plant(), "motor0"), 800.0);
  EXPECT_EQ(HeldCommand(stepper.plant(), "motor1"), 0.0);  // never commanded
}

TEST(VehicleStepperTest, FinCommandsAreDegreesConvertedToRadians) {
  VehicleSetup setup = MakeSetup("remus100.yaml");
  for (v1::FinSpec& fin : *setup.vehicle.mutable_fins()) fin.set_time_constant_s(0.0);
  v1::CommandSegment segment;
  (*segment.mutable_fin_deg())["rudder"] = 10.0;
  (*segment.mutable_fin_deg())["stern"] = -4.5;
  setup.commands = {segment};
  const EnvironmentModel environment;
  VehicleStepper stepper(setup, environment, 1, nullptr);
  stepper.UpdateCommands(0.0, 0.01, std::numeric_limits<double>::quiet_NaN());
  stepper.Step(0.01);
  // A fin without a time constant takes its command at once.
  EXPECT_DOUBLE_EQ(stepper.plant().fin_angle_rad(0), 10.0 * std::numbers::pi / 180.0);
  EXPECT_DOUBLE_EQ(stepper.plant().fin_angle_rad(1), -4.5 * std::numbers::pi / 180.0);
}

TEST(VehicleStepperTest, AFailedThrusterGivesNoThrustAndTheOthersStillPush) {
  VehicleSetup setup = MakeSetup("uris.yaml");
  v1::CommandSegment segment = Segment(0.0, "motor0", 1000.0);
  (*segment.mutable_thruster_rpm())["motor1"] = 1000.0;
  setup.commands = {segment};
  google::protobuf::RepeatedPtrField<v1::FaultEvent> events;
  v1::FaultEvent* event = events.Add();
  event->set_start_s(1.0);
  event->mutable_thruster_fault()->set_thruster("motor0");
  event->mutable_thruster_fault()->set_efficiency(0.0);
  FaultTargetNames targets;
  targets.vehicle = "v";
  for (const v1::ThrusterSpec& thruster : setup.vehicle.thrusters()) {
    targets.thrusters.push_back(thruster.name());
  }
  const FaultSchedule schedule(events, {targets});
  const EnvironmentModel environment;
  VehicleStepper stepper(setup, environment, 1, nullptr);

  stepper.ApplyThrusterFaults(schedule, 0, 0.5);  // not yet
  stepper.UpdateCommands(0.0, 0.01, std::numeric_limits<double>::quiet_NaN());
  for (int i = 0; i < 50; ++i) stepper.Step(0.01);
  EXPECT_GT(std::abs(stepper.plant().thruster_thrust_n(0)), 1.0);
  stepper.ApplyThrusterFaults(schedule, 0, 1.0);
  stepper.Step(0.01);
  EXPECT_EQ(stepper.plant().thruster_thrust_n(0), 0.0);
  EXPECT_GT(std::abs(stepper.plant().thruster_thrust_n(1)), 1.0);
}

TEST(VehicleStepperTest, DistanceAndTopSpeedFollowTheFlight) {
  VehicleSetup setup = MakeSetup("uris.yaml");
  v1::CommandSegment segment = Segment(0.0, "motor0", 1000.0);
  (*segment.mutable_thruster_rpm())["motor1"] = 1000.0;
  setup.commands = {segment};
  EnvironmentModel environment;
  environment.water_density_kgpm3 = 1000.0;
  VehicleStepper stepper(setup, environment, 1, nullptr);
  EXPECT_EQ(stepper.mission(), nullptr);
  stepper.UpdateCommands(0.0, 0.01, std::numeric_limits<double>::quiet_NaN());
  const Eigen::Vector3d start = stepper.state().p_WB_W_m;
  double top_speed_mps = 0.0;
  for (int i = 0; i < 300; ++i) {
    stepper.Step(0.01);
    top_speed_mps = std::max(top_speed_mps, stepper.state().nu_B.head<3>().norm());
  }
  // Symmetric thrust: a straight line, so the path is the displacement.
  EXPECT_GT(stepper.distance_m(), 0.5);
  EXPECT_NEAR(stepper.distance_m(), (stepper.state().p_WB_W_m - start).norm(), 1e-6);
  EXPECT_EQ(stepper.max_speed_mps(), top_speed_mps);

  const TrueMotion truth = stepper.Truth(3.0);
  EXPECT_EQ(truth.t_s, 3.0);
  EXPECT_EQ(truth.p_WB_W_m, stepper.state().p_WB_W_m);
  EXPECT_EQ(truth.nu_B, stepper.state().nu_B);
  EXPECT_EQ(truth.water_density_kgpm3, 1000.0);
  EXPECT_GT(truth.nu_dot_B(0), 0.0);  // still accelerating
}

}  // namespace
}  // namespace bathyray
