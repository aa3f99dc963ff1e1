#include "dynamics_client/mission/vehicle_runner.h"

#include <filesystem>

#include "dynamics_client/mission/run_seeds.h"
#include "dynamics_client/sensors/internal/internal_sensor.h"

namespace bathyray {

VehicleRunner::VehicleRunner(const VehicleSetup& setup, size_t index,
                             const v1::Scenario& scenario, const EnvironmentModel& environment,
                             const std::string& out_dir, const RunOptions& options,
                             const LocalTangentFrame* geo_frame)
    : setup_(setup),
      index_(index),
      stepper_(setup, environment, VehicleSeed(scenario.seed(), index),
               index == 0 ? options.control : nullptr),
      rendered_(index == 0 ? options.control : nullptr),
      internal_(index == 0 ? options.control : nullptr) {
  const std::filesystem::path dir = std::filesystem::path(out_dir) / setup.out_subdir;
  std::filesystem::create_directories(dir / "sensors");
  trajectory_ = std::make_unique<TrajectoryLog>((dir / "trajectory.csv").string(),
                                                stepper_.plant(), stepper_.mission() != nullptr,
                                                geo_frame);
  for (size_t j = 0; j < setup.sensors.size(); ++j) {
    const v1::SensorConfig& config = setup.sensors[j];
    const std::string base = (dir / "sensors" / config.name()).string();
    const uint64_t seed = SensorSeed(scenario.seed(), index, j);
    if (IsInternalSensor(config)) {
      sensor_slot_.push_back({true, internal_.Add(config, seed, base)});
      continue;
    }
    std::unique_ptr<SensorLog> log = options.make_sensor_log
                                         ? options.make_sensor_log(config, base)
                                         : MakeSensorLog(config, base);
    sensor_slot_.push_back({false, rendered_.Add(config, seed, setup.sensors_start_s,
                                                 scenario.pacing().frame_deadline_s(),
                                                 std::move(log))});
  }
  summary_.name = setup.name;
  summary_.vehicle_name = stepper_.model().name;
  summary_.out_subdir = setup.out_subdir;
  summary_.start_ned_m = stepper_.state().p_WB_W_m;
}

ControlVehicleInfo VehicleRunner::ControlInfo() const {
  ControlVehicleInfo info;
  info.vehicle = stepper_.model().name;
  info.model = &stepper_.model();
  info.water_density_kgpm3 = stepper_.water_density_kgpm3();
  for (size_t i = 0; i < internal_.size(); ++i) info.sensors.push_back(internal_.name(i));
  for (size_t i = 0; i < rendered_.size(); ++i) info.sensors.push_back(rendered_.name(i));
  return info;
}

void VehicleRunner::ApplyFaults(const FaultSchedule& schedule, double t_s) {
  stepper_.ApplyThrusterFaults(schedule, index_, t_s);
  for (size_t j = 0; j < sensor_slot_.size(); ++j) {
    const v1::SensorFaultKind kind = schedule.SensorFaultAt(index_, j, t_s);
    if (sensor_slot_[j].internal) {
      internal_.SetFault(sensor_slot_[j].index, kind);
    } else {
      rendered_.SetFault(sensor_slot_[j].index, kind);
    }
  }
}

void VehicleRunner::RequestDueFrames(double t_s, double duration_s, const std::string& scene_id,
                                     bool server_down, uint64_t* sequence,
                                     FrameStream* stream) {
  rendered_.RequestDue(t_s, duration_s, stepper_.state(), scene_id, server_down, sequence,
                       stream);
  // The truth is computed once per step, and only when some sensor samples it.
  if (internal_.AnyDue(t_s, duration_s)) {
    internal_.RequestDue(stepper_.Truth(t_s), duration_s, scene_id, server_down, sequence,
                         stream);
  }
}

void VehicleRunner::DrainFrames(FrameStream* stream, const Pacer& pacer, bool wait,
                                bool wait_for_rays, RunSummary* run) {
  rendered_.Collect(stream, pacer, wait, run);
  internal_.Collect(stream, wait || wait_for_rays, run);
}

void VehicleRunner::UpdateCommands(double t_s, double dt_s) {
  stepper_.UpdateCommands(t_s, dt_s, internal_.altitude_m());
}

void VehicleRunner::WriteTrajectoryRow(double t_s) {
  trajectory_->WriteRow(t_s, stepper_.plant(), stepper_.mission());
}

uint64_t VehicleRunner::frames_faulted() const {
  return rendered_.frames_faulted() + internal_.frames_faulted();
}

VehicleSummary VehicleRunner::Finish() {
  trajectory_->Close();
  summary_.end_ned_m = stepper_.state().p_WB_W_m;
  summary_.distance_m = stepper_.distance_m();
  summary_.max_speed_mps = stepper_.max_speed_mps();
  summary_.mission_finished = stepper_.mission() != nullptr && stepper_.mission()->finished();
  summary_.has_mission = stepper_.mission() != nullptr;
  summary_.collisions = internal_.collisions();
  summary_.first_collision_t_s = internal_.first_collision_t_s();
  for (const SensorSlot& slot : sensor_slot_) {
    summary_.sensors.push_back(slot.internal ? internal_.Finish(slot.index)
                                             : rendered_.Finish(slot.index));
  }
  return summary_;
}

}  // namespace bathyray
