// One vehicle's motion in a run: its model and plant, the commands that drive it and
// the faults on its thrusters. Commands, at each step: the scenario's open-loop segments
// as they come due (each holds until the next changes it; fins in degrees there), then
// the mission's autopilots, then the control port's override. Also the distance flown
// and the top speed, for the summary.
//
// Frames: W local NED, B body FRD. Not thread safe; one per vehicle, called from the
// run's thread. References setup and environment, which must outlive it; not movable
// (the plant references the model it holds). No heap allocation per step.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <string>

#include "dynamics_client/actuators/actuator_commands.h"
#include "dynamics_client/dynamics/vehicle_model.h"
#include "dynamics_client/dynamics/vehicle_plant.h"
#include "dynamics_client/environment/environment_model.h"
#include "dynamics_client/guidance/mission_controller.h"
#include "dynamics_client/mission/fault_schedule.h"
#include "dynamics_client/mission/run_setup.h"
#include "dynamics_client/sensors/internal/true_motion.h"

namespace bathyray {

class ControlHook;

class VehicleStepper {
 public:
  // Starts at setup's initial pose and body velocity, commands at zero. seed: the
  // plant's (VehicleSeed). control: overrides the commands; null: none.
  VehicleStepper(const VehicleSetup& setup, const EnvironmentModel& environment,
                 uint64_t seed, ControlHook* control);
  VehicleStepper(const VehicleStepper&) = delete;
  VehicleStepper& operator=(const VehicleStepper&) = delete;

  // The commands for the step from t_s: open-loop segments due at t_s, then the
  // mission's (altitude_m: the DVL's latest altitude in bottom lock, NaN when none),
  // then the control port's.
  void UpdateCommands(double t_s, double dt_s, double altitude_m);
  // Thruster efficiencies of this vehicle (vehicle_index in the schedule) at t_s.
  void ApplyThrusterFaults(const FaultSchedule& schedule, size_t vehicle_index, double t_s);
  // Advances the plant by dt_s with the commands held.
  void Step(double dt_s);

  // The true motion at t_s, what internal sensors sample.
  TrueMotion Truth(double t_s) const;

  const VehicleModel& model() const { return model_; }
  const VehiclePlant& plant() const { return plant_; }
  const VehicleState& state() const { return plant_.state(); }
  // Null when the vehicle flies no mission.
  const MissionController* mission() const { return mission_ ? &*mission_ : nullptr; }
  double water_density_kgpm3() const { return environment_.water_density_kgpm3; }
  double distance_m() const { return distance_m_; }
  double max_speed_mps() const { return max_speed_mps_; }

 private:
  const VehicleSetup& setup_;
  const EnvironmentModel& environment_;
  VehicleModel model_;
  VehiclePlant plant_;
  ControlHook* control_ = nullptr;
  ActuatorCommands commands_;
  std::map<std::string, size_t> thruster_index_;
  std::map<std::string, size_t> fin_index_;
  std::optional<MissionController> mission_;
  size_t next_command_ = 0;
  double distance_m_ = 0.0;
  double max_speed_mps_ = 0.0;
};

}  // namespace bathyray
