#include "dynamics_client/mission/run_setup.h"

#include <cmath>
#include <filesystem>
#include <set>
#include <sstream>
#include <stdexcept>

#include "dynamics_client/dynamics/vehicle_model.h"
#include "dynamics_client/environment/environment_model.h"
#include "dynamics_client/guidance/mission_controller.h"
#include "dynamics_client/mission/imported_run.h"
#include "dynamics_client/mission/fault_schedule.h"
#include "dynamics_client/mission/geo_inputs.h"
#include "dynamics_client/mission/operating_area.h"
#include "dynamics_client/mission/scene_file.h"
#include "dynamics_client/sensors/internal/internal_sensor.h"
#include "dynamics_client/sensors/sensor_presets.h"
#include "proto/checks.h"
#include "proto/message_file.h"
#include "proto/proto_conversions.h"

namespace bathyray {
namespace {

std::string Resolve(const std::filesystem::path& base, const std::string& name) {
  const std::filesystem::path p(name);
  return p.is_absolute() ? name : (base / p).lexically_normal().string();
}

[[noreturn]] void Fail(const std::string& source, const std::string& message) {
  Throw<std::runtime_error>(source, ": ", message);
}

// The sensors a vehicle carries, then those the scenario adds for this run.
// The vehicle's sensors and the scenario's, each with its preset merged under it.
std::vector<v1::SensorConfig> CollectSensors(
    const v1::VehicleSpec& vehicle,
    const google::protobuf::RepeatedPtrField<v1::SensorConfig>& extra, const std::string& source) {
  std::vector<v1::SensorConfig> sensors(vehicle.sensors().begin(), vehicle.sensors().end());
  sensors.insert(sensors.end(), extra.begin(), extra.end());
  for (v1::SensorConfig& sensor : sensors) {
    try {
      sensor = ApplyPreset(sensor);
    } catch (const std::invalid_argument& e) {
      Fail(source, e.what());
    }
  }
  return sensors;
}

bool SafeName(const std::string& name) {
  if (name.empty()) return false;
  for (char ch : name) {
    if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-')) return false;
  }
  return true;
}

std::string Known(const std::set<std::string>& names) {
  std::string known;
  for (const auto& n : names) known += (known.empty() ? "" : ", ") + n;
  return known.empty() ? "none" : known;
}

void ValidateVehicle(const VehicleSetup& v, const std::string& prefix, const std::string& source) {
  std::ostringstream os;
  VehicleModel model;
  try {
    model = MakeVehicleModel(v.vehicle);
  } catch (const std::invalid_argument& e) {
    Fail(source, prefix + "vehicle '" + v.vehicle.name() + "': " + e.what());
  }
  if (v.mission) {
    if (!v.commands.empty()) {
      Fail(source, prefix + "commands and " + prefix +
                       "mission exclude each other: the mission drives every actuator");
    }
    // Given in lat/lon, the mission is checked once it is resolved (geo_inputs.h).
    if (!HasGeoInputs(*v.mission)) {
      try {
        MissionController controller(*v.mission, model, prefix + "mission");
      } catch (const std::invalid_argument& e) {
        Fail(source, e.what());
      }
    }
  }
  {
    const std::string error = ValidatePose(v.initial_pose_ned, prefix + "initial_pose_ned");
    if (!error.empty()) Fail(source, error);
  }
  std::set<std::string> thrusters;
  for (const auto& t : v.vehicle.thrusters()) thrusters.insert(t.name());
  std::set<std::string> fins;
  for (const auto& f : v.vehicle.fins()) fins.insert(f.name());
  double previous_start_s = -1.0;
  for (size_t i = 0; i < v.commands.size(); ++i) {
    const v1::CommandSegment& c = v.commands[i];
    const std::string field = prefix + "commands[" + std::to_string(i) + "]";
    if (!(c.start_s() >= 0.0) || !(c.start_s() >= previous_start_s)) {
      os << field << ".start_s must be >= 0 and not before the previous segment, got "
         << c.start_s();
      Fail(source, os.str());
    }
    previous_start_s = c.start_s();
    for (const auto& [name, rpm] : c.thruster_rpm()) {
      if (!thrusters.count(name)) {
        Fail(source, field + ".thruster_rpm: vehicle '" + v.vehicle.name() +
                         "' has no thruster '" + name + "' (it has: " + Known(thrusters) + ")");
      }
      if (!std::isfinite(rpm)) Fail(source, field + ".thruster_rpm[" + name + "] must be finite");
    }
    for (const auto& [name, deg] : c.fin_deg()) {
      if (!fins.count(name)) {
        Fail(source, field + ".fin_deg: vehicle '" + v.vehicle.name() + "' has no fin '" + name +
                         "' (it has: " + Known(fins) + ")");
      }
      if (!std::isfinite(deg) || std::abs(deg) > 90.0) {
        os << field << ".fin_deg[" << name << "] must be in [-90, 90] degrees, got " << deg;
        Fail(source, os.str());
      }
    }
    if (c.body_velocity_size() != 0) {
      if (c.body_velocity_size() != 6) {
        os << field << ".body_velocity needs 6 values (u, v, w, p, q, r), got "
           << c.body_velocity_size();
        Fail(source, os.str());
      }
      if (!v.vehicle.kinematic_only()) {
        Fail(source, field + ".body_velocity is only for kinematic vehicles; vehicle '" +
                         v.vehicle.name() + "' is dynamic (set kinematic_only: true in its file)");
      }
      for (double value : c.body_velocity()) {
        if (!std::isfinite(value)) Fail(source, field + ".body_velocity values must be finite");
      }
    }
  }
  std::set<std::string> names;
  for (size_t i = 0; i < v.sensors.size(); ++i) {
    const v1::SensorConfig& sensor = v.sensors[i];
    const std::string field = prefix + "sensors[" + std::to_string(i) + "]";
    if (sensor.name().empty()) Fail(source, field + ".name must be set");
    if (!SafeName(sensor.name())) {
      Fail(source, field + ".name '" + sensor.name() + "' may hold only letters, digits, _ and -");
    }
    if (!names.insert(sensor.name()).second) {
      Fail(source, field + ".name '" + sensor.name() + "' is used twice");
    }
    if (!(sensor.rate_hz() > 0.0) || sensor.rate_hz() > 1000.0) {
      os << field << ".rate_hz must be in (0, 1000], got " << sensor.rate_hz();
      Fail(source, os.str());
    }
    if (sensor.spec_case() == v1::SensorConfig::SPEC_NOT_SET) {
      Fail(source, field + " needs a sensor spec (echo_sounder, side_scan, multibeam, ...)");
    }
    if (IsInternalSensor(sensor)) {
      try {
        (void)MakeInternalSensor(sensor, 0);
      } catch (const std::invalid_argument& e) {
        Fail(source, field + ": " + e.what());
      }
    }
  }
}

}  // namespace

v1::Pose DefaultStartPose() { return MakePoseProto({20.0, 100.0, 5.0}, RollPitchYaw{}); }

std::string DefaultScenePath() {
  return (std::filesystem::path(BATHYRAY_SOURCE_DIR) / "terrains" / "sample_bay.asc").string();
}

RunSetup LoadScenarioRun(const std::string& scenario_path) {
  // SubSim .sub files and NEPTUNE projects are converted in memory (dynamics_client/import).
  if (IsImportableScenario(scenario_path)) return LoadImportedRun(scenario_path);
  RunSetup setup;
  LoadMessageFile(scenario_path, &setup.scenario);
  const v1::Scenario& s = setup.scenario;
  const std::filesystem::path base = std::filesystem::path(scenario_path).parent_path();
  if (s.vehicles_size() == 0) {
    if (s.vehicle_file().empty()) Fail(scenario_path, "vehicle_file (or vehicles) must be set");
    VehicleSetup v;
    v.vehicle = LoadVehicleFileOrImport(Resolve(base, s.vehicle_file()));
    v.name = v.vehicle.name();
    v.initial_pose_ned = s.has_initial_pose_ned() ? s.initial_pose_ned() : DefaultStartPose();
    v.commands.assign(s.commands().begin(), s.commands().end());
    v.sensors = CollectSensors(v.vehicle, s.sensors(), scenario_path);
    if (s.has_mission()) v.mission = s.mission();
    setup.vehicles.push_back(std::move(v));
  } else {
    if (!s.vehicle_file().empty() || s.has_initial_pose_ned() || s.has_initial_pose_geo() ||
        s.commands_size() > 0 || s.sensors_size() > 0 || s.has_mission()) {
      Fail(scenario_path, "with vehicles set, vehicle_file, initial_pose_ned (or _geo), commands, "
                          "sensors and mission belong inside each vehicles[] entry");
    }
    std::set<std::string> names;
    for (int i = 0; i < s.vehicles_size(); ++i) {
      const v1::VehicleRun& run = s.vehicles(i);
      const std::string field = "vehicles[" + std::to_string(i) + "]";
      if (!SafeName(run.name())) {
        Fail(scenario_path, field + ".name '" + run.name() +
                                "' must be set and hold only letters, digits, _ and -");
      }
      if (!names.insert(run.name()).second) {
        Fail(scenario_path, field + ".name '" + run.name() + "' is used twice");
      }
      if (run.vehicle_file().empty()) Fail(scenario_path, field + ".vehicle_file must be set");
      VehicleSetup v;
      v.vehicle = LoadVehicleFileOrImport(Resolve(base, run.vehicle_file()));
      v.name = run.name();
      v.out_subdir = "vehicles/" + run.name();
      v.initial_pose_ned = run.has_initial_pose_ned() ? run.initial_pose_ned() : DefaultStartPose();
      v.commands.assign(run.commands().begin(), run.commands().end());
      v.sensors = CollectSensors(v.vehicle, run.sensors(), scenario_path);
      if (run.has_mission()) v.mission = run.mission();
      setup.vehicles.push_back(std::move(v));
    }
  }
  const std::string scene_path =
      s.scene_file().empty() ? DefaultScenePath() : Resolve(base, s.scene_file());
  setup.scene = LoadSceneFile(scene_path);
  ValidateRunSetup(setup, scenario_path);
  return setup;
}

RunSetup MakeOpenLoopRun(const std::string& vehicle_path, double duration_s,
                         const std::map<std::string, double>& thrust_rpm,
                         const std::string& scene_path,
                         const std::map<std::string, double>& fin_deg) {
  RunSetup setup;
  VehicleSetup v;
  v.vehicle = LoadVehicleFileOrImport(vehicle_path);
  v.name = v.vehicle.name();
  v.initial_pose_ned = DefaultStartPose();
  v1::CommandSegment command;
  command.set_start_s(0.0);
  for (const auto& [name, rpm] : thrust_rpm) (*command.mutable_thruster_rpm())[name] = rpm;
  for (const auto& [name, deg] : fin_deg) (*command.mutable_fin_deg())[name] = deg;
  v.commands.push_back(command);
  v.sensors = CollectSensors(v.vehicle, {}, vehicle_path);
  setup.scenario.set_name("open loop " + v.vehicle.name());
  setup.scenario.set_vehicle_file(vehicle_path);
  setup.scenario.set_scene_file(scene_path);
  *setup.scenario.mutable_initial_pose_ned() = v.initial_pose_ned;
  setup.scenario.set_duration_s(duration_s);
  *setup.scenario.add_commands() = command;
  setup.vehicles.push_back(std::move(v));
  setup.scene = LoadSceneFile(scene_path);
  ValidateRunSetup(setup, "--vehicle/--duration/--thrust/--fin");
  return setup;
}

void ValidateRunSetup(const RunSetup& setup, const std::string& source) {
  const v1::Scenario& s = setup.scenario;
  std::ostringstream os;
  if (!(s.duration_s() > 0.0) || !std::isfinite(s.duration_s()) || s.duration_s() > 1e7) {
    os << "duration_s must be in (0, 1e7] s, got " << s.duration_s();
    Fail(source, os.str());
  }
  if (!(s.step_s() >= 0.0) || s.step_s() > 1.0 || !std::isfinite(s.step_s())) {
    os << "step_s must be in [0, 1] s (0 means 0.01), got " << s.step_s();
    Fail(source, os.str());
  }
  if (!(s.trajectory_rate_hz() >= 0.0) || !std::isfinite(s.trajectory_rate_hz())) {
    os << "trajectory_rate_hz must be >= 0, got " << s.trajectory_rate_hz();
    Fail(source, os.str());
  }
  const v1::Pacing& pacing = s.pacing();
  if (!(pacing.speedup() >= 0.0) || !std::isfinite(pacing.speedup()) || pacing.speedup() > 1e6) {
    os << "pacing.speedup must be in [0, 1e6] (0 means 1), got " << pacing.speedup();
    Fail(source, os.str());
  }
  if (!(pacing.frame_deadline_s() >= 0.0) || !std::isfinite(pacing.frame_deadline_s())) {
    os << "pacing.frame_deadline_s must be >= 0, got " << pacing.frame_deadline_s();
    Fail(source, os.str());
  }
  // Areas in lat/lon are checked once they are resolved (geo_inputs.h).
  bool areas_in_lat_lon = false;
  for (const v1::OperatingArea& area : s.areas()) {
    for (const v1::PolygonVertex& vertex : area.vertices()) areas_in_lat_lon |= vertex.has_position_geo();
  }
  if (!areas_in_lat_lon) {
    try {
      ValidateOperatingAreas(s.areas(), "areas");
    } catch (const std::invalid_argument& e) {
      Fail(source, e.what());
    }
  }
  if (setup.vehicles.empty()) Fail(source, "the run has no vehicle");
  for (size_t i = 0; i < setup.vehicles.size(); ++i) {
    ValidateVehicle(setup.vehicles[i],
                    s.vehicles_size() > 0 ? "vehicles[" + std::to_string(i) + "]." : "", source);
  }
  try {
    (void)MakeEnvironmentModel(s.environment());
  } catch (const std::invalid_argument& e) {
    Fail(source, std::string("environment.") + e.what());
  }
  try {
    FaultSchedule schedule(s.faults(), FaultTargets(setup));
  } catch (const std::invalid_argument& e) {
    Fail(source, e.what());
  }
}

std::vector<FaultTargetNames> FaultTargets(const RunSetup& setup) {
  std::vector<FaultTargetNames> targets;
  for (const VehicleSetup& v : setup.vehicles) {
    FaultTargetNames names;
    names.vehicle = v.name;
    for (const auto& t : v.vehicle.thrusters()) names.thrusters.push_back(t.name());
    for (const auto& sensor : v.sensors) names.sensors.push_back(sensor.name());
    targets.push_back(std::move(names));
  }
  return targets;
}

std::map<std::string, double> ParseThrustList(const std::string& list) {
  return ParseNamedValues(list, "--thrust", "rpm");
}

std::map<std::string, double> ParseNamedValues(const std::string& list, const std::string& flag,
                                               const std::string& unit) {
  std::map<std::string, double> out;
  std::stringstream ss(list);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const auto eq = item.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == item.size()) {
      throw std::invalid_argument(flag + ": '" + item + "' is not NAME=VALUE");
    }
    const std::string name = item.substr(0, eq);
    const std::string value = item.substr(eq + 1);
    char* end = nullptr;
    const double number = std::strtod(value.c_str(), &end);
    if (end == value.c_str() || *end != '\0' || !std::isfinite(number)) {
      throw std::invalid_argument(flag + ": '" + item + "': '" + value + "' is not a number of " +
                                  unit);
    }
    if (!out.emplace(name, number).second) {
      throw std::invalid_argument(flag + ": '" + name + "' is given twice");
    }
  }
  if (out.empty()) throw std::invalid_argument(flag + ": empty list");
  return out;
}

}  // namespace bathyray
