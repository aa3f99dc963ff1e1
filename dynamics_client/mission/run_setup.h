// Everything one run needs, read and validated from files before anything flies:
// the scenario, its vehicles (each with its vehicle file, start pose, commands and
// sensors), and its scene (file contents included).
#pragma once

#include <array>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "bathyray/v1/scenario.pb.h"
#include "bathyray/v1/scene.pb.h"
#include "bathyray/v1/vehicle.pb.h"
#include "dynamics_client/mission/fault_schedule.h"

namespace bathyray {

struct VehicleSetup {
  // Unique in the run: VehicleRun.name, or the vehicle file's name for a
  // single-vehicle scenario.
  std::string name;
  // Output folder of this vehicle relative to the run's: "" when the scenario flies
  // one vehicle (outputs at the top, as before), "vehicles/NAME" when several.
  std::string out_subdir;
  v1::VehicleSpec vehicle;
  v1::Pose initial_pose_ned;
  std::vector<v1::CommandSegment> commands;
  // The vehicle's sensors followed by the scenario's.
  std::vector<v1::SensorConfig> sensors;
  // Closed-loop guidance, when the scenario gives one.
  std::optional<v1::MissionSpec> mission;
  // Body velocity nu_B = [u v w p q r] at t = 0 (scenario files start at rest; the
  // dataset tool starts its vehicles at survey speed).
  std::array<double, 6> initial_nu_B{};
  // Rendered sensors request their first frame at this time (frames at
  // sensors_start_s + k / rate_hz); 0 for scenario files.
  double sensors_start_s = 0.0;
};

struct RunSetup {
  v1::Scenario scenario;
  v1::SceneDescription scene;
  std::vector<VehicleSetup> vehicles;
};

// Default start of an open-loop run: 20 m north and 100 m east of the sample
// terrain's origin, 5 m deep, level, heading north, at rest.
v1::Pose DefaultStartPose();
// The sample terrain flown when no scenario names one.
std::string DefaultScenePath();

// Reads a scenario file and the vehicle and scene files it names (relative to it).
// Throws std::runtime_error naming the file and field.
RunSetup LoadScenarioRun(const std::string& scenario_path);

// An open-loop run without a scenario file: constant thruster commands and fin angles
// (degrees) from t = 0.
RunSetup MakeOpenLoopRun(const std::string& vehicle_path, double duration_s,
                         const std::map<std::string, double>& thrust_rpm,
                         const std::string& scene_path,
                         const std::map<std::string, double>& fin_deg = {});

// Checks the scenario against its vehicles: durations, step, actuator names in
// commands, sensor names and rates. Throws std::runtime_error naming `source` and the
// field.
void ValidateRunSetup(const RunSetup& setup, const std::string& source);

// The names the scenario's fault schedule may target: per vehicle, its thrusters and
// every sensor it carries in this run, in the run's order.
std::vector<FaultTargetNames> FaultTargets(const RunSetup& setup);

// Parses "NAME=VALUE[,NAME=VALUE...]" for `flag` (e.g. "--thrust", unit "rpm");
// throws std::invalid_argument naming the flag and the bad item.
std::map<std::string, double> ParseNamedValues(const std::string& list, const std::string& flag,
                                               const std::string& unit);
// ParseNamedValues(list, "--thrust", "rpm").
std::map<std::string, double> ParseThrustList(const std::string& list);

}  // namespace bathyray
