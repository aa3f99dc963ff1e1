#include "dynamics_client/dataset/sample_setup.h"

#include <cmath>

#include "proto/frames.h"
#include "proto/proto_conversions.h"
#include "proto/random.h"

namespace bathyray {
namespace {

constexpr uint64_t kSampleSeedSalt = 0x5A3D1E0F00000000ull;

void ApplyWater(const WaterDrawResult& water, v1::SensorConfig* sensor) {
  if (sensor->has_camera()) {
    v1::CameraSpec* camera = sensor->mutable_camera();
    if (water.has_water_type) camera->set_water_type(water.water_type);
    if (water.has_surface_irradiance) camera->set_surface_irradiance(water.surface_irradiance);
    for (v1::CameraLamp& lamp : *camera->mutable_lamps()) {
      lamp.set_intensity(lamp.intensity() * water.lamp_intensity_scale);
    }
  }
  v1::SonarSignalSpec* signal = nullptr;
  if (sensor->has_side_scan()) signal = sensor->mutable_side_scan()->mutable_signal();
  if (sensor->has_multibeam()) signal = sensor->mutable_multibeam()->mutable_signal();
  if (signal != nullptr) {
    if (water.has_temperature) signal->mutable_water()->set_temperature_c(water.temperature_c);
    if (water.has_salinity) signal->mutable_water()->set_salinity_psu(water.salinity_psu);
  }
}

}  // namespace

uint64_t DatasetSampleSeed(uint64_t dataset_seed, uint32_t sample_index) {
  return MixSeed(dataset_seed ^ kSampleSeedSalt, sample_index);
}

RunSetup MakeSampleRunSetup(const DatasetSetup& setup, const GeneratedWorld& world,
                            uint32_t sample_index, uint64_t sample_seed) {
  const v1::DatasetConfig& config = setup.config;
  const SurveyLine& line = world.line;
  RunSetup run;
  v1::Scenario& scenario = run.scenario;
  char name[64];
  std::snprintf(name, sizeof(name), " sample %06u", sample_index);
  scenario.set_name((config.name().empty() ? std::string("dataset") : config.name()) + name);
  const double run_in_s = line.speed_mps > 0.0 ? line.run_in_m / line.speed_mps : 0.0;
  const double line_s = line.length_m / line.speed_mps;
  scenario.set_duration_s(std::round((run_in_s + line_s) * 1000.0) / 1000.0);
  scenario.set_step_s(config.step_s() > 0.0 ? config.step_s() : 0.01);
  scenario.set_seed(sample_seed);
  scenario.set_trajectory_rate_hz(10.0);
  scenario.mutable_pacing()->set_mode(v1::Pacing::OFFLINE);
  run.scene = world.scene;

  VehicleSetup vehicle;
  vehicle.name = setup.vehicle.name().empty() ? "vehicle" : setup.vehicle.name();
  vehicle.vehicle = setup.vehicle;
  const Eigen::Vector3d p_WB(line.run_in_start_ne_m.x(), line.run_in_start_ne_m.y(), line.depth_m);
  vehicle.initial_pose_ned = MakePoseProto(p_WB, RollPitchYaw{0.0, 0.0, line.heading_rad});
  vehicle.initial_nu_B = {line.speed_mps, 0.0, 0.0, 0.0, 0.0, 0.0};
  vehicle.sensors_start_s = run_in_s;
  for (const v1::SensorConfig& sensor : config.sensors()) {
    vehicle.sensors.push_back(sensor);
    ApplyWater(world.water, &vehicle.sensors.back());
  }
  v1::MissionSpec mission;
  v1::WaypointMission* waypoints = mission.mutable_waypoints();
  waypoints->set_speed_mps(line.speed_mps);
  for (const Eigen::Vector2d& point : {line.start_ne_m, line.end_ne_m}) {
    v1::Waypoint* waypoint = waypoints->add_waypoints();
    waypoint->set_north_m(point.x());
    waypoint->set_east_m(point.y());
    waypoint->set_depth_m(line.depth_m);
  }
  vehicle.mission = mission;
  run.vehicles.push_back(std::move(vehicle));
  ValidateRunSetup(run, scenario.name());
  return run;
}

}  // namespace bathyray
