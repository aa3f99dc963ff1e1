// One vehicle's trajectory.csv: kTrajectoryCsvHeader (t_s, NED position, ZYX Euler
// angles, body velocities), then the plant's actuator columns
// (VehiclePlant::actuator_column_names), then the mission status columns
// (MissionStatusColumnNames) when the vehicle flies a mission, then lat_deg,lon_deg
// (WGS 84, the NED position through the scene's local tangent frame, proto/geodesy.h)
// when the scene is georeferenced. Each row is the plant's and the mission's state at
// the time given.
//
// Not thread safe; one log per vehicle. WriteRow allocates nothing after its first call.
#pragma once

#include <string>
#include <vector>

#include "dynamics_client/output/csv_writer.h"

namespace bathyray {

class LocalTangentFrame;
class MissionController;
class VehiclePlant;

// The leading columns of every trajectory.csv; actuator state columns follow.
inline constexpr const char* kTrajectoryCsvHeader =
    "t_s,x_m,y_m,z_m,roll_rad,pitch_rad,yaw_rad,u_mps,v_mps,w_mps,p_radps,q_radps,r_radps";

class TrajectoryLog {
 public:
  // Opens (truncates) path and writes the header for plant's actuators, the mission's
  // columns when has_mission, and lat_deg,lon_deg when geo_frame (the scene's W; null
  // for a scene in local metres) is given; geo_frame must outlive the log. Throws
  // std::runtime_error.
  TrajectoryLog(const std::string& path, const VehiclePlant& plant, bool has_mission,
                const LocalTangentFrame* geo_frame = nullptr);

  // One row at t_s. mission: the vehicle's, null when it flies none (as constructed).
  void WriteRow(double t_s, const VehiclePlant& plant, const MissionController* mission);
  // Flushes and closes; throws std::runtime_error if any write failed.
  void Close() { csv_.Close(); }

 private:
  CsvWriter csv_;
  const LocalTangentFrame* geo_frame_;
  std::vector<double> actuator_values_;  // scratch
};

}  // namespace bathyray
