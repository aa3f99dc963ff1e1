// What the control port (control_port.h) and the browser console (ui/console_model.h)
// both tell a client about a run's first vehicle, and how both check the commands they
// receive: the Hello, the true state, CSV columns, actuator and autopilot set-points
// (proto/bathyray/v1/vehicle_service.proto).
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "bathyray/v1/vehicle_service.pb.h"
#include "dynamics_client/control/control_hook.h"

namespace bathyray {

// "t_s,valid,depth_m" -> {"t_s", "valid", "depth_m"}.
std::vector<std::string> SplitCsvColumns(std::string_view header);

// Scenario, vehicle, step, duration, thrusters with their command units, fins and
// sensors of `info` (mode and command timeout are the caller's).
void FillHello(const ControlVehicleInfo& info, v1::Hello* hello);

// NED position, ZYX Euler angles and nu_B of `state` at t_s.
void FillTrueState(double t_s, const VehicleState& state, v1::TrueState* truth);

// The error of a set-point for `model` ("actuators.thruster_command: no thruster 'x'"),
// or empty. Autopilot: depth >= 0, heading finite, speed > 0.
std::string CheckActuatorSetpoint(const v1::ActuatorSetpoint& setpoint, const VehicleModel& model);
std::string CheckAutopilotSetpoint(const v1::AutopilotSetpoint& setpoint);

}  // namespace bathyray
