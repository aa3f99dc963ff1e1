// Flies a run: integrates every vehicle at a fixed RK4 step, sends a frame request to
// the render service whenever a rendered sensor is due (over one robust stream, see
// transport/frame_stream.h), writes each result as it arrives, paces simulated time
// against the wall clock when asked, and writes the trajectories, the sensor logs,
// run.json and summary.json into the output folder.
//
// Output (under out_dir, or out_dir/vehicles/NAME/ per vehicle when there are several):
//   trajectory.csv       kTrajectoryCsvHeader: t_s, NED position, ZYX Euler, body
//                        velocities, then one column per actuator state
//   sensors/NAME.*       per sensor kind, see output/sensor_log.h
// and once per run, under out_dir:
//   run.json             the scenario echo, the seeds, and the summary
//   summary.json         the summary alone (as before)
// Frames are requested at t = k / rate_hz, on the first step at or after that time.
// Neither JSON file holds wall-clock figures, so two runs of the same scenario and
// seed write identical files.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "dynamics_client/mission/run_setup.h"
#include "dynamics_client/output/sensor_log.h"
#include "dynamics_client/transport/render_connection.h"

namespace bathyray {

class ControlHook;

struct VehicleSummary {
  std::string name;          // the run's name for the vehicle
  std::string vehicle_name;  // VehicleSpec.name
  std::string out_subdir;
  Eigen::Vector3d start_ned_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d end_ned_m = Eigen::Vector3d::Zero();
  double distance_m = 0.0;
  double max_speed_mps = 0.0;
  bool has_mission = false;
  bool mission_finished = false;
  // Samples of contact sensors that reported a collision, and the first one's time.
  uint64_t collisions = 0;
  double first_collision_t_s = 0.0;
  // Rendered and internal sensors, in the vehicle's order. Internal sensors: frames =
  // samples, returns = valid samples (DVL: min/max_range_m are altitudes in lock).
  std::vector<SensorSummary> sensors;
};

// A fault of the schedule starting or ending.
struct FaultRecord {
  double t_s = 0.0;
  std::string vehicle;
  std::string description;
  bool started = true;
};

struct RunSummary {
  std::string scenario_name;
  double duration_s = 0.0;
  double step_s = 0.0;
  uint64_t steps = 0;
  std::string pacing;  // "offline" or "real_time xN"
  uint64_t frames_requested = 0;
  uint64_t frames_ok = 0;
  uint64_t frames_failed = 0;
  // Of frames_failed, those a scheduled fault (render server loss, sensor dropout)
  // failed on purpose.
  uint64_t frames_failed_by_faults = 0;
  uint64_t frames_late = 0;
  uint64_t stream_reconnects = 0;
  // Frames sent again after their stream broke; scene bundles uploaded to servers
  // that lacked the scene. Printed, not written: they depend on the farm, the
  // outputs do not.
  uint64_t frames_resent = 0;
  uint64_t scene_uploads = 0;
  std::string scene_id;
  // The failure of the earliest request (lowest sequence), whenever it arrived.
  std::string first_error;
  uint64_t first_error_sequence = UINT64_MAX;
  double wall_time_s = 0.0;  // not written to the JSON files
  std::vector<VehicleSummary> vehicles;
  std::vector<FaultRecord> faults;
};

// summary.json: the summary without wall-clock figures.
void WriteSummaryJson(const RunSummary& summary, const std::string& path);
// run.json: {"scenario": <the scenario as protobuf JSON>, "seeds": {...},
// "summary": <as summary.json>}.
void WriteRunJson(const RunSetup& setup, const RunSummary& summary, const std::string& path);

// How a run is flown beyond its setup.
struct RunOptions {
  // Render streams kept open (0: two per server).
  size_t lanes = 0;
  // Makes each rendered sensor's log; empty: MakeSensorLog (output/sensor_log.h).
  std::function<std::unique_ptr<SensorLog>(const v1::SensorConfig& config,
                                           const std::string& base_path)>
      make_sensor_log;
  // Checked every step; once true the run stops and RunMission throws RunInterrupted.
  const std::atomic<bool>* stop = nullptr;
  // The control port (control/control_hook.h): drives the first vehicle; null = none.
  ControlHook* control = nullptr;
};

// RunMission stopped by RunOptions::stop; its outputs are incomplete.
class RunInterrupted : public std::runtime_error {
 public:
  RunInterrupted() : std::runtime_error("run interrupted") {}
};

// Throws std::runtime_error when the scene cannot be loaded or outputs not written;
// frames that fail (bad request, lost server, scheduled outage) are logged with
// their status and counted, and the run goes on.
// lanes: render streams kept open (0: two per server).
RunSummary RunMission(const RunSetup& setup, RenderConnection& connection,
                      const std::string& out_dir, size_t lanes = 0);
RunSummary RunMission(const RunSetup& setup, RenderConnection& connection,
                      const std::string& out_dir, const RunOptions& options);

// The leading columns of every trajectory.csv; actuator state columns follow.
inline constexpr const char* kTrajectoryCsvHeader =
    "t_s,x_m,y_m,z_m,roll_rad,pitch_rad,yaw_rad,u_mps,v_mps,w_mps,p_radps,q_radps,r_radps";

// Seeds of the run, all derived from Scenario.seed: the plant of vehicle i, and the
// frames of sensor j of vehicle i (frame k's seed is MixSeed(SensorSeed(i, j), k)).
uint64_t VehicleSeed(uint64_t scenario_seed, size_t vehicle_index);
uint64_t SensorSeed(uint64_t scenario_seed, size_t vehicle_index, size_t sensor_index);

}  // namespace bathyray
