// One vehicle of a run, as RunMission (mission_runner.h) drives it step by step: its
// motion (vehicle_stepper.h), its trajectory.csv (trajectory_log.h), its rendered and
// internal sensors (rendered_sensor_tracks.h, internal_sensor_tracks.h) with their
// logs under sensors/, the scheduled faults on all of them, and its summary. Outputs
// go to out_dir/setup.out_subdir.
//
// Not thread safe: one per vehicle, every call from the run's thread. References
// setup, scenario and environment, which must outlive it; not movable.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "bathyray/v1/scenario.pb.h"
#include "dynamics_client/control/control_hook.h"
#include "dynamics_client/environment/environment_model.h"
#include "dynamics_client/mission/fault_schedule.h"
#include "dynamics_client/mission/internal_sensor_tracks.h"
#include "dynamics_client/mission/pacer.h"
#include "dynamics_client/mission/rendered_sensor_tracks.h"
#include "dynamics_client/mission/run_options.h"
#include "dynamics_client/mission/run_setup.h"
#include "dynamics_client/mission/run_summary.h"
#include "dynamics_client/mission/trajectory_log.h"
#include "dynamics_client/mission/vehicle_stepper.h"
#include "dynamics_client/transport/frame_stream.h"

namespace bathyray {

class VehicleRunner {
 public:
  // Vehicle `index` of the run: creates its folders and opens its logs. The first
  // vehicle is driven by options.control. geo_frame: the W of a georeferenced scene
  // (trajectory.csv's lat_deg,lon_deg), null for a scene in local metres; it must
  // outlive the runner. Throws std::runtime_error when a log cannot be opened,
  // std::invalid_argument for a sensor spec that is not valid.
  VehicleRunner(const VehicleSetup& setup, size_t index, const v1::Scenario& scenario,
                const EnvironmentModel& environment, const std::string& out_dir,
                const RunOptions& options, const LocalTangentFrame* geo_frame = nullptr);
  VehicleRunner(const VehicleRunner&) = delete;
  VehicleRunner& operator=(const VehicleRunner&) = delete;

  const std::string& name() const { return setup_.name; }
  const VehicleState& state() const { return stepper_.state(); }
  // What the control port tells its controller about this vehicle (sensors: internal,
  // then rendered).
  ControlVehicleInfo ControlInfo() const;

  // Applies the schedule's state at t_s to the thrusters and sensors.
  void ApplyFaults(const FaultSchedule& schedule, double t_s);
  // Requests every frame due at t_s: rendered sensors' frames, then the rays of
  // internal sensors that need them (samples of the others are taken at once).
  // server_down: a scheduled outage; frames fail at once.
  void RequestDueFrames(double t_s, double duration_s, const std::string& scene_id,
                        bool server_down, uint64_t* sequence, FrameStream* stream);
  // Writes every result that is in, in each sensor's time order; with wait, waits for
  // them. Offline runs wait for internal sensors' rays at once (wait_for_rays: their
  // readings feed the autopilots), so the run is deterministic; real-time runs never
  // wait mid-run.
  void DrainFrames(FrameStream* stream, const Pacer& pacer, bool wait, bool wait_for_rays,
                   RunSummary* run);
  // The commands for the step from t_s (vehicle_stepper.h), with the DVL's altitude.
  void UpdateCommands(double t_s, double dt_s);
  void WriteTrajectoryRow(double t_s);
  void Step(double dt_s) { stepper_.Step(dt_s); }

  // Frames failed on purpose by scheduled faults.
  uint64_t frames_faulted() const;
  // Closes the logs (throws std::runtime_error when a write failed) and returns the
  // summary, sensors in the vehicle's order.
  VehicleSummary Finish();

 private:
  // Where each of setup.sensors went: internal_ or rendered_, and its index there.
  struct SensorSlot {
    bool internal;
    size_t index;
  };

  const VehicleSetup& setup_;
  size_t index_;
  VehicleStepper stepper_;
  std::unique_ptr<TrajectoryLog> trajectory_;
  RenderedSensorTracks rendered_;
  InternalSensorTracks internal_;
  std::vector<SensorSlot> sensor_slot_;  // per setup.sensors entry
  VehicleSummary summary_;
};

}  // namespace bathyray
