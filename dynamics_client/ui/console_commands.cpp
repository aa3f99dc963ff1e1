#include "dynamics_client/ui/console_commands.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "dynamics_client/control/control_messages.h"

namespace bathyray {
namespace {

constexpr size_t kMaxCommentChars = 2000;

size_t IndexOf(const std::vector<std::string>& names, const std::string& name) {
  return static_cast<size_t>(std::find(names.begin(), names.end(), name) - names.begin());
}

}  // namespace

void ConsoleCommands::Start(const VehicleModel& model, double water_density_kgpm3) {
  model_ = &model;
  thruster_names_.clear();
  fin_names_.clear();
  for (const ThrusterModel& thruster : model.thrusters) thruster_names_.push_back(thruster.name);
  for (const FinModel& fin : model.fins) fin_names_.push_back(fin.name);
  held_.thruster.assign(model.thrusters.size(), 0.0);
  held_.fin_angle_rad.assign(model.fins.size(), 0.0);
  pilot_.emplace(model, water_density_kgpm3);
}

const char* ConsoleCommands::driver(bool control_port) const {
  return aborted_                     ? "failsafe"
         : drive_ != Drive::kMission ? "console"
         : control_port               ? "controller"
                                      : "mission";
}

ConsoleCommands::Accepted ConsoleCommands::Accept(
    const v1::ConsoleCommand& command, const std::string& source, bool control_port,
    const std::function<bool(uint32_t)>& log_entry_exists, const LogFn& log) {
  const uint32_t id = command.command_id();
  const std::string from = " (" + source + ")";
  switch (command.command_case()) {
    case v1::ConsoleCommand::kTakeControl:
      drive_ = Drive::kHold;
      pending_take_ = true;
      log("command", "take control" + from, 0);
      break;
    case v1::ConsoleCommand::kReleaseControl:
      drive_ = Drive::kMission;
      log("command",
          "release control to the " + std::string(control_port ? "controller" : "mission") + from, 0);
      break;
    case v1::ConsoleCommand::kPause:
    case v1::ConsoleCommand::kResume: {
      const bool pause = command.command_case() == v1::ConsoleCommand::kPause;
      if (paused_ != pause) log("command", std::string(pause ? "pause" : "resume") + from, 0);
      paused_ = pause;
      applied_command_id_ = id;
      return {{}, true};
    }
    case v1::ConsoleCommand::kAbort:
      if (!aborted_) log("command", "abort: failsafe, thrusters 0 and fins 0 until the end" + from, 0);
      aborted_ = true;
      break;
    case v1::ConsoleCommand::kActuators: {
      std::string error = CheckActuatorSetpoint(command.actuators(), *model_);
      if (!error.empty()) return {std::move(error), false};
      AcceptActuators(command.actuators(), from, log);
      break;
    }
    case v1::ConsoleCommand::kAutopilot: {
      std::string error = CheckAutopilotSetpoint(command.autopilot());
      if (!error.empty()) return {std::move(error), false};
      AcceptAutopilot(command.autopilot(), from, log);
      break;
    }
    case v1::ConsoleCommand::kComment: {
      const v1::OperatorComment& comment = command.comment();
      if (comment.text().empty()) return {"comment.text is empty", false};
      if (comment.text().size() > kMaxCommentChars) {
        return {"comment.text has " + std::to_string(comment.text().size()) +
                    " characters, more than " + std::to_string(kMaxCommentChars),
                false};
      }
      if (comment.entry_id() != 0 && !log_entry_exists(comment.entry_id())) {
        return {"comment.entry_id " + std::to_string(comment.entry_id()) + ": no such log entry",
                false};
      }
      log("comment", comment.text(), comment.entry_id());
      applied_command_id_ = id;
      return {{}, true};
    }
    case v1::ConsoleCommand::COMMAND_NOT_SET:
      return {"ConsoleCommand: no command set (one of take_control, release_control, "
              "pause, resume, abort, actuators, autopilot, comment)",
              false};
  }
  pending_command_id_ = id;
  return {};
}

void ConsoleCommands::AcceptActuators(const v1::ActuatorSetpoint& setpoint, const std::string& from,
                                      const LogFn& log) {
  if (drive_ != Drive::kActuators && drive_ != Drive::kHold) pending_take_ = true;
  drive_ = Drive::kActuators;
  for (const auto& [name, value] : setpoint.thruster_command()) {
    (*pending_actuators_.mutable_thruster_command())[name] = value;
  }
  for (const auto& [name, value] : setpoint.fin_angle_rad()) {
    (*pending_actuators_.mutable_fin_angle_rad())[name] = value;
  }
  have_pending_actuators_ = true;
  std::string text;
  for (const auto& [name, value] : setpoint.thruster_command()) {
    const auto& logged = last_logged_actuators_.thruster_command();
    if (logged.count(name) && logged.at(name) == value) continue;
    text += " " + name + "=" + std::to_string(value);
    (*last_logged_actuators_.mutable_thruster_command())[name] = value;
  }
  for (const auto& [name, value] : setpoint.fin_angle_rad()) {
    const auto& logged = last_logged_actuators_.fin_angle_rad();
    if (logged.count(name) && logged.at(name) == value) continue;
    text += " " + name + "=" + std::to_string(value) + " rad";
    (*last_logged_actuators_.mutable_fin_angle_rad())[name] = value;
  }
  if (!text.empty()) log("command", "actuators" + text + from, 0);
}

void ConsoleCommands::AcceptAutopilot(const v1::AutopilotSetpoint& setpoint, const std::string& from,
                                      const LogFn& log) {
  drive_ = Drive::kAutopilot;
  autopilot_ = setpoint;
  have_pending_autopilot_ = true;
  const v1::AutopilotSetpoint& l = last_logged_autopilot_;
  if (setpoint.depth_m() != l.depth_m() || setpoint.heading_rad() != l.heading_rad() ||
      setpoint.speed_mps() != l.speed_mps()) {
    char text[160];
    std::snprintf(text, sizeof(text), "autopilot depth %.2f m, heading %.1f deg, speed %.2f m/s",
                  setpoint.depth_m(), setpoint.heading_rad() * 180.0 / std::numbers::pi, setpoint.speed_mps());
    log("command", text + from, 0);
    last_logged_autopilot_ = setpoint;
  }
}

ConsoleCommands::Step ConsoleCommands::TakeReceived(const ActuatorCommands& commands) {
  Step step;
  if (pending_take_) {
    held_.thruster = commands.thruster;
    held_.fin_angle_rad = commands.fin_angle_rad;
    pending_take_ = false;
  }
  if (have_pending_actuators_) {
    for (const auto& [name, value] : pending_actuators_.thruster_command()) {
      held_.thruster[IndexOf(thruster_names_, name)] = value;
    }
    for (const auto& [name, value] : pending_actuators_.fin_angle_rad()) {
      held_.fin_angle_rad[IndexOf(fin_names_, name)] = value;
    }
    have_pending_actuators_ = false;
  }
  if (have_pending_autopilot_) {
    step.autopilot = autopilot_;
    have_pending_autopilot_ = false;
  }
  if (applied_command_id_ != pending_command_id_) {
    applied_command_id_ = pending_command_id_;
    step.newly_applied = true;
  }
  step.drive = drive_;
  step.aborted = aborted_;
  return step;
}

std::string ConsoleCommands::Steer(const Step& step, double t_s, double dt_s,
                                   const VehicleState& state, ActuatorCommands* commands) {
  if (step.drive == Drive::kMission && pilot_->active()) pilot_->Reset();
  std::string refused;
  if (step.autopilot) refused = pilot_->Set(*step.autopilot, state);
  if (step.aborted) {
    std::fill(commands->thruster.begin(), commands->thruster.end(), 0.0);
    std::fill(commands->fin_angle_rad.begin(), commands->fin_angle_rad.end(), 0.0);
    commands->body_velocity_B.setZero();
  } else if (step.drive == Drive::kAutopilot && pilot_->active()) {
    pilot_->Update(t_s, dt_s, state, commands);
  } else if (step.drive != Drive::kMission) {
    commands->thruster = held_.thruster;
    commands->fin_angle_rad = held_.fin_angle_rad;
  }
  return refused;
}

}  // namespace bathyray

