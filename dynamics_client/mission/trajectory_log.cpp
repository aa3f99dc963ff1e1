#include "dynamics_client/mission/trajectory_log.h"

#include <span>
#include <string_view>

#include "dynamics_client/dynamics/vehicle_plant.h"
#include "dynamics_client/guidance/mission_controller.h"
#include "proto/frames.h"
#include "proto/geodesy.h"

namespace bathyray {
namespace {

std::string TrajectoryHeader(const VehiclePlant& plant, bool has_mission, bool georeferenced) {
  std::string header = kTrajectoryCsvHeader;
  for (const std::string& column : plant.actuator_column_names()) {
    header.push_back(',');
    header.append(column);
  }
  if (has_mission) {
    for (std::string_view column : MissionStatusColumnNames()) {
      header.push_back(',');
      header.append(column);
    }
  }
  if (georeferenced) header.append(",lat_deg,lon_deg");
  return header;
}

}  // namespace

TrajectoryLog::TrajectoryLog(const std::string& path, const VehiclePlant& plant,
                             bool has_mission, const LocalTangentFrame* geo_frame)
    : csv_(path, TrajectoryHeader(plant, has_mission, geo_frame != nullptr)),
      geo_frame_(geo_frame) {}

void TrajectoryLog::WriteRow(double t_s, const VehiclePlant& plant,
                             const MissionController* mission) {
  const VehicleState& state = plant.state();
  const RollPitchYaw rpy = RollPitchYawFromQuaternion(state.q_WB);
  csv_.Add(t_s)
      .Add(state.p_WB_W_m.x()).Add(state.p_WB_W_m.y()).Add(state.p_WB_W_m.z())
      .Add(rpy.roll_rad).Add(rpy.pitch_rad).Add(rpy.yaw_rad);
  for (int i = 0; i < 6; ++i) csv_.Add(state.nu_B(i));
  plant.ActuatorColumnValues(&actuator_values_);
  for (double value : actuator_values_) csv_.Add(value);
  if (mission != nullptr) {
    for (double value : MissionStatusColumnValues(mission->status())) csv_.Add(value);
  }
  if (geo_frame_ != nullptr) {
    Eigen::Vector3d lat_lon_height = state.p_WB_W_m;
    geo_frame_->GeodeticFromNed(std::span<Eigen::Vector3d>(&lat_lon_height, 1));
    csv_.Add(lat_lon_height.x()).Add(lat_lon_height.y());
  }
  csv_.EndRow();
}

}  // namespace bathyray
