#include "dynamics_client/control/control_messages.h"

#include <algorithm>
#include <cmath>

#include "dynamics_client/actuators/thruster.h"
#include "proto/frames.h"

namespace bathyray {

std::vector<std::string> SplitCsvColumns(std::string_view header) {
  std::vector<std::string> columns;
  size_t start = 0;
  while (start <= header.size()) {
    const size_t comma = header.find(',', start);
    const size_t end = comma == std::string_view::npos ? header.size() : comma;
    columns.emplace_back(header.substr(start, end - start));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return columns;
}

void FillHello(const ControlVehicleInfo& info, v1::Hello* hello) {
  hello->set_scenario(info.scenario);
  hello->set_vehicle(info.vehicle);
  hello->set_step_s(info.step_s);
  hello->set_duration_s(info.duration_s);
  for (const ThrusterModel& thruster : info.model->thrusters) {
    hello->add_thrusters(thruster.name);
    hello->add_thruster_units(std::string(ThrusterCommandUnit(thruster)));
  }
  for (const FinModel& fin : info.model->fins) hello->add_fins(fin.name);
  for (const std::string& sensor : info.sensors) hello->add_sensors(sensor);
}

void FillTrueState(double t_s, const VehicleState& state, v1::TrueState* truth) {
  truth->set_t_s(t_s);
  truth->set_x_m(state.p_WB_W_m.x());
  truth->set_y_m(state.p_WB_W_m.y());
  truth->set_z_m(state.p_WB_W_m.z());
  const RollPitchYaw rpy = RollPitchYawFromQuaternion(state.q_WB);
  truth->set_roll_rad(rpy.roll_rad);
  truth->set_pitch_rad(rpy.pitch_rad);
  truth->set_yaw_rad(rpy.yaw_rad);
  truth->clear_nu_b();
  for (int i = 0; i < 6; ++i) truth->add_nu_b(state.nu_B(i));
}

std::string CheckActuatorSetpoint(const v1::ActuatorSetpoint& setpoint, const VehicleModel& model) {
  for (const auto& [name, value] : setpoint.thruster_command()) {
    const bool known = std::any_of(model.thrusters.begin(), model.thrusters.end(),
                                   [&](const ThrusterModel& t) { return t.name == name; });
    if (!known) return "actuators.thruster_command: no thruster '" + name + "'";
    if (!std::isfinite(value)) return "actuators.thruster_command[" + name + "] not finite";
  }
  for (const auto& [name, value] : setpoint.fin_angle_rad()) {
    const bool known = std::any_of(model.fins.begin(), model.fins.end(),
                                   [&](const FinModel& f) { return f.name == name; });
    if (!known) return "actuators.fin_angle_rad: no fin '" + name + "'";
    if (!std::isfinite(value)) return "actuators.fin_angle_rad[" + name + "] not finite";
  }
  return {};
}

std::string CheckAutopilotSetpoint(const v1::AutopilotSetpoint& s) {
  if (!std::isfinite(s.depth_m()) || s.depth_m() < 0.0) {
    return "autopilot.depth_m must be >= 0, got " + std::to_string(s.depth_m());
  }
  if (!std::isfinite(s.heading_rad())) return "autopilot.heading_rad not finite";
  if (!std::isfinite(s.speed_mps()) || s.speed_mps() <= 0.0) {
    return "autopilot.speed_mps must be > 0, got " + std::to_string(s.speed_mps());
  }
  return {};
}

}  // namespace bathyray
