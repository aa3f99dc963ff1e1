#include "dynamics_client/control/setpoint_pilot.h"

#include <cmath>
#include <limits>

namespace bathyray {
namespace {
// A leg this long along the commanded heading is "hold heading" for the LOS guidance.
constexpr double kHeadingLegM = 10000.0;
}  // namespace

std::string SetpointPilot::Set(const v1::AutopilotSetpoint& s, const VehicleState& state) {
  if (controller_ && s.depth_m() == setpoint_.depth_m() &&
      s.heading_rad() == setpoint_.heading_rad() && s.speed_mps() == setpoint_.speed_mps()) {
    return {};
  }
  v1::MissionSpec spec;
  v1::WaypointMission* mission = spec.mutable_waypoints();
  v1::Waypoint* waypoint = mission->add_waypoints();
  waypoint->set_north_m(state.p_WB_W_m.x() + kHeadingLegM * std::cos(s.heading_rad()));
  waypoint->set_east_m(state.p_WB_W_m.y() + kHeadingLegM * std::sin(s.heading_rad()));
  waypoint->set_depth_m(s.depth_m());
  mission->set_speed_mps(s.speed_mps());
  try {
    controller_.emplace(spec, *model_, "autopilot", water_density_kgpm3_);
  } catch (const std::exception& e) {
    controller_.reset();
    return e.what();
  }
  setpoint_ = s;
  return {};
}

void SetpointPilot::Update(double t_s, double dt_s, const VehicleState& state,
                           ActuatorCommands* commands) {
  controller_->Update(t_s, dt_s, state, std::numeric_limits<double>::quiet_NaN(), commands);
}

}  // namespace bathyray
