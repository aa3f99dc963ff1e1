// The mission controller of one vehicle: guidance (waypoints with lookahead-based
// line-of-sight steering, Fossen 2021 §12.3.2, or a lawnmower survey flown as
// waypoints) and the autopilots (heading, depth, altitude, speed PIDs with
// anti-windup), turning the navigation state into actuator commands each step.
//
// Two kinds of vehicle, chosen from the model (see mission.proto AutopilotSpec):
//  - fin-steered (model has fins, e.g. REMUS 100): heading -> rudder angle;
//    depth -> pitch setpoint -> stern-plane angle; speed -> propeller command;
//  - thruster-steered (no fins, e.g. URIS): demanded surge force, heave force and yaw
//    moment (roll and pitch moments 0) -> thrusts by the allocation matrix's
//    pseudo-inverse -> commands by the inverse thruster model, saturated.
// Kinematic vehicles (model.kinematic_only) get a commanded body velocity instead:
// (u_d, 0, heave rate, 0, 0, yaw rate) from proportional loops.
//
// Frames: nav is X_WB (W local NED, B body FRD) and nu_B; heading is the yaw of
// ZYX Euler angles, depth is p_WB_W.z, altitude is the height of O above the seabed.
//
// Thread safety: one controller per vehicle and run; not shareable while updating.
// Update does no heap allocation once the command vectors have their sizes.
#pragma once

#include <array>
#include <cstddef>
#include <limits>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "bathyray/v1/mission.pb.h"
#include "dynamics_client/actuators/actuator_commands.h"
#include "dynamics_client/dynamics/vehicle_model.h"
#include "proto/vehicle_state.h"
#include "dynamics_client/environment/environment_model.h"
#include "dynamics_client/guidance/autopilots.h"

namespace bathyray {

enum class VerticalMode { kDepth, kAltitude };

// A waypoint as flown (survey lines already expanded, defaults filled in).
struct MissionWaypoint {
  double north_m = 0.0;
  double east_m = 0.0;
  VerticalMode vertical_mode = VerticalMode::kDepth;
  // Depth (m, down) or altitude (m above the seabed) by vertical_mode; NaN: hold the
  // previous leg's reference.
  double vertical_m = std::numeric_limits<double>::quiet_NaN();
  double speed_mps = 0.0;
  double acceptance_radius_m = 0.0;
};

// What the controller is doing, for logs. NaN where a value does not apply.
struct MissionStatus {
  // Index of the waypoint steered to; == waypoint_count once finished.
  size_t active_waypoint = 0;
  size_t waypoint_count = 0;
  bool finished = false;
  double desired_heading_rad = std::numeric_limits<double>::quiet_NaN();
  double desired_depth_m = std::numeric_limits<double>::quiet_NaN();
  // Altitude legs only.
  double desired_altitude_m = std::numeric_limits<double>::quiet_NaN();
  double desired_speed_mps = std::numeric_limits<double>::quiet_NaN();
  // Fin-steered only: the depth loop's pitch setpoint.
  double desired_pitch_rad = std::numeric_limits<double>::quiet_NaN();
  // LOS cross-track error e (m, positive when the vehicle is right of the leg, looking
  // along it) and the horizontal distance to the active waypoint.
  double cross_track_error_m = std::numeric_limits<double>::quiet_NaN();
  double distance_to_waypoint_m = std::numeric_limits<double>::quiet_NaN();
};

// Log columns of MissionStatus, in this order:
// mission_waypoint, mission_finished, desired_heading_rad, desired_depth_m,
// desired_altitude_m, desired_speed_mps, desired_pitch_rad, cross_track_error_m,
// distance_to_waypoint_m.
inline constexpr size_t kMissionStatusColumnCount = 9;
const std::array<std::string_view, kMissionStatusColumnCount>& MissionStatusColumnNames();
std::array<double, kMissionStatusColumnCount> MissionStatusColumnValues(
    const MissionStatus& status);

class MissionController {
 public:
  // Validates `mission` against `model` and computes the default gains. Throws
  // std::invalid_argument whose message names the field path (under `field_prefix`,
  // e.g. "mission.survey.line_spacing_m") and the offending value: no mission kind;
  // no waypoints; a non-finite coordinate; a depth < 0, altitude <= 0, speed < 0 or no
  // speed at all, radius or lookahead < 0; survey area or spacing invalid (see
  // survey_pattern.h); gains not finite or output_min > output_max; a fin-steered
  // vehicle without a rudder-like or stern-like fin (one whose lift turns mainly in
  // yaw, or in pitch) or without a thruster along body x; a thruster-steered vehicle
  // whose thrusters cannot produce surge, heave and yaw independently.
  // water_density_kgpm3 is used for the fin and drag models behind the default gains
  // and the feed-forward terms.
  MissionController(const v1::MissionSpec& mission, const VehicleModel& model,
                    std::string_view field_prefix = "mission",
                    double water_density_kgpm3 = kDefaultWaterDensityKgpm3);
  ~MissionController();
  MissionController(MissionController&&) noexcept;
  MissionController& operator=(MissionController&&) noexcept;
  MissionController(const MissionController&) = delete;
  MissionController& operator=(const MissionController&) = delete;

  // One control step at time t_s (the first call starts the mission from nav's
  // position). nav is the navigation state (the true state today); altitude_m the
  // measured altitude above the seabed, NaN when unknown (the altitude loop then holds
  // its last depth setpoint). Writes every field of *commands, resizing its vectors to
  // the model's thrusters and fins. Throws std::invalid_argument if commands is null
  // or dt_s is not finite and > 0.
  void Update(double t_s, double dt_s, const VehicleState& nav, double altitude_m,
              ActuatorCommands* commands);

  bool finished() const;
  const MissionStatus& status() const;
  const std::vector<MissionWaypoint>& waypoints() const;
  SteeringKind steering() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace bathyray
