#include "dynamics_client/mission/vehicle_runner.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "dynamics_client/mission/run_clock.h"
#include "proto/message_file.h"
#include "proto/proto_conversions.h"
#include "tests/dynamics_client/mission/sensor_tracks_test_util.h"

namespace bathyray {
namespace {

size_t CountLines(const std::string& path) {
  std::ifstream in(path);
  size_t lines = 0;
  for (std::string line; std::getline(in, line);) ++lines;
  return lines;
}

// URIS 5 m deep over the flat seabed with its downward echo-sounder (5 Hz) and an IMU
// (10 Hz) after it, for 1 s; the IMU drops out from 0.5 s.
struct OneVehicleRun {
  OneVehicleRun() {
    setup.name = "uris";
    setup.out_subdir = "vehicles/uris";
    LoadMessageFile(std::string(BATHYRAY_SOURCE_DIR) + "/dynamics_client/vehicles/uris.yaml",
                    &setup.vehicle);
    setup.initial_pose_ned = MakePoseProto({100.0, 100.0, 5.0}, RollPitchYaw{});
    setup.sensors.assign(setup.vehicle.sensors().begin(), setup.vehicle.sensors().end());
    v1::SensorConfig imu;
    imu.set_name("imu");
    imu.set_rate_hz(10.0);
    imu.mutable_imu();
    setup.sensors.push_back(imu);
    scenario.set_duration_s(1.0);
    scenario.set_seed(4);
    v1::FaultEvent* dropout = scenario.add_faults();
    dropout->set_start_s(0.5);
    dropout->mutable_sensor_fault()->set_sensor("imu");
    dropout->mutable_sensor_fault()->set_kind(v1::SENSOR_FAULT_DROPOUT);
    FaultTargetNames targets;
    targets.vehicle = setup.name;
    for (const v1::ThrusterSpec& t : setup.vehicle.thrusters()) targets.thrusters.push_back(t.name());
    for (const v1::SensorConfig& s : setup.sensors) targets.sensors.push_back(s.name());
    faults = FaultSchedule(scenario.faults(), {targets});
    out = ::testing::TempDir() + "vehicle_runner_test";
    std::filesystem::remove_all(out);
  }
  VehicleSetup setup;
  v1::Scenario scenario;
  EnvironmentModel environment;
  FaultSchedule faults;
  std::string out;
};

TEST(VehicleRunnerTest, FliesItsSensorsIntoItsFolderAndRoutesFaultsToTheRightSensor) {
  FlatSeabedService service;
  OneVehicleRun run;
  ASSERT_EQ(run.setup.sensors.front().name(), "downward");
  RecordingControlHook hook;
  RunOptions options;
  options.control = &hook;
  VehicleRunner vehicle(run.setup, 0, run.scenario, run.environment, run.out, options);
  const ControlVehicleInfo info = vehicle.ControlInfo();
  EXPECT_EQ(info.vehicle, "URIS");
  EXPECT_EQ(info.sensors, (std::vector<std::string>{"imu", "downward"}));  // internal first

  const RunClock clock = MakeRunClock(run.scenario);
  const Pacer pacer(run.scenario.pacing());
  std::vector<FaultTransition> transitions;
  uint64_t sequence = 0;
  RunSummary summary;
  for (uint64_t step = 0; step <= clock.steps; ++step) {
    const double t_s = StepTime(clock, step);
    run.faults.Step(t_s, &transitions);
    if (!transitions.empty()) vehicle.ApplyFaults(run.faults, t_s);
    vehicle.RequestDueFrames(t_s, clock.duration_s, service.scene_id, false, &sequence,
                             service.stream.get());
    vehicle.DrainFrames(service.stream.get(), pacer, false, true, &summary);
    vehicle.UpdateCommands(t_s, clock.step_s);
    vehicle.WriteTrajectoryRow(t_s);
    if (step < clock.steps) vehicle.Step(clock.step_s);
  }
  vehicle.DrainFrames(service.stream.get(), pacer, true, true, &summary);
  const VehicleSummary result = vehicle.Finish();

  EXPECT_EQ(sequence, 6u);  // the echo-sounder's frames at 0, 0.2, ..., 1 s
  EXPECT_EQ(summary.frames_ok, 6u) << summary.first_error;
  EXPECT_EQ(result.out_subdir, "vehicles/uris");
  ASSERT_EQ(result.sensors.size(), 2u);  // in the vehicle's order
  EXPECT_EQ(result.sensors[0].name, "downward");
  EXPECT_EQ(result.sensors[0].frames, 6u);
  EXPECT_EQ(result.sensors[0].returns, 6u);  // untouched by the IMU's fault
  EXPECT_EQ(result.sensors[1].name, "imu");
  EXPECT_EQ(result.sensors[1].frames, 11u);
  EXPECT_EQ(result.sensors[1].returns, 5u);  // 0 to 0.4 s
  EXPECT_EQ(result.start_ned_m, Eigen::Vector3d(100.0, 100.0, 5.0));
  EXPECT_EQ(hook.readings.size(), 11u);
  EXPECT_EQ(hook.frames.size(), 6u);

  const std::string dir = run.out + "/vehicles/uris";
  EXPECT_EQ(CountLines(dir + "/trajectory.csv"), 1u + 101u);
  EXPECT_EQ(CountLines(dir + "/sensors/imu.csv"), 1u + 11u);
  EXPECT_EQ(CountLines(dir + "/sensors/downward.csv"), 1u + 6u);
}

}  // namespace
}  // namespace bathyray
