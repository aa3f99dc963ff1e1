// What a run reports: per vehicle (distance, speed, collisions, per-sensor counts and
// ranges), the frames of the whole run, and the faults of the schedule as they started
// and ended; and the two files that hold it, under the run's folder:
//   summary.json  the summary without wall-clock figures
//   run.json      {"scenario": <the scenario as protobuf JSON>, "seeds": {...},
//                 "summary": <as summary.json>}
// Neither file holds wall-clock or farm-dependent figures, so two runs of the same
// scenario and seed write identical files.
//
// Plain structs; the functions are thread safe on distinct summaries.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "dynamics_client/mission/run_setup.h"
#include "dynamics_client/output/sensor_log.h"

namespace bathyray {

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
  // Georeferenced scenes only (else crs_wkt is empty): the scene's CRS (WKT2) and the
  // geographic origin of NED, as the server read them; run.json's "geo", from which
  // `dynamics_client products` georeferences its GeoTIFFs.
  std::string crs_wkt;
  double geo_origin_lat_deg = 0.0;
  double geo_origin_lon_deg = 0.0;
};

// Counts a frame (or ray) of request `sequence` that failed: frames_failed, and
// first_error = error_prefix + message when it is the earliest failure so far (the
// same on every farm, whatever order the results arrived in).
void CountFailedFrame(uint64_t sequence, std::string_view error_prefix,
                      std::string_view message, RunSummary* run);

// Write the files; throw std::runtime_error naming the path when a write fails.
void WriteSummaryJson(const RunSummary& summary, const std::string& path);
void WriteRunJson(const RunSetup& setup, const RunSummary& summary, const std::string& path);

}  // namespace bathyray
