// The operator's commands (ConsoleCommand) from their receipt on a server thread
// (Accept) to the run's thread at the next plant step (TakeReceived, then Steer): who
// drives — the mission, the console (take_control holds that step's commands, actuators
// set held commands by name, autopilot flies SetpointPilot) or the failsafe (abort:
// thrusters 0 and fins 0 until the end) — plus pause/resume and comments. Accepted
// commands are logged through the caller's LogFn, repeated setpoints only once.
//
// Thread safety: none by itself. Accept, TakeReceived, RefuseAutopilot and the getters
// run under ConsoleModel's mutex; Steer runs on the run's thread without it (it only
// touches the held commands and the pilot, which nothing else does).
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "bathyray/v1/console.pb.h"
#include "dynamics_client/control/control_hook.h"
#include "dynamics_client/control/setpoint_pilot.h"

namespace bathyray {

class ConsoleCommands {
 public:
  enum class Drive { kMission, kHold, kActuators, kAutopilot };
  using LogFn = std::function<void(const std::string& kind, const std::string& message,
                                   uint32_t comment_on)>;

  struct Accepted {
    std::string error;           // for the sender; "" when accepted
    bool applied_now = false;    // pause, resume, comment: last_command_id is already theirs
  };
  // What TakeReceived hands to Steer and to the step's interface states.
  struct Step {
    Drive drive = Drive::kMission;
    bool aborted = false;
    std::optional<v1::AutopilotSetpoint> autopilot;  // a new setpoint for the pilot
    bool newly_applied = false;  // last_command_id changed
  };

  // The vehicle whose thrusters and fins are commanded by name (outlives this).
  void Start(const VehicleModel& model, double water_density_kgpm3);

  // A browser's command; `source` names it in the log. Log entry ids for comment.entry_id
  // are checked with log_entry_exists.
  Accepted Accept(const v1::ConsoleCommand& command, const std::string& source, bool control_port,
                  const std::function<bool(uint32_t)>& log_entry_exists, const LogFn& log);

  // Run thread: the commands received since the last step, `commands` being this step's
  // commands before the console (what take_control holds).
  Step TakeReceived(const ActuatorCommands& commands);
  // Run thread: the console's commands of this step into *commands. Returns why the
  // pilot refused step.autopilot ("" when it did not); then call RefuseAutopilot.
  std::string Steer(const Step& step, double t_s, double dt_s, const VehicleState& state,
                    ActuatorCommands* commands);
  // After a refused autopilot setpoint: the console holds the commands.
  void RefuseAutopilot() { drive_ = Drive::kHold; }

  Drive drive() const { return drive_; }
  bool operator_driving() const { return drive_ != Drive::kMission; }
  bool aborted() const { return aborted_; }
  bool paused() const { return paused_; }
  uint32_t applied_command_id() const { return applied_command_id_; }
  // ConsoleState.driver: "failsafe", "console", "controller" or "mission".
  const char* driver(bool control_port) const;

 private:
  void AcceptActuators(const v1::ActuatorSetpoint& setpoint, const std::string& from,
                       const LogFn& log);
  void AcceptAutopilot(const v1::AutopilotSetpoint& setpoint, const std::string& from,
                       const LogFn& log);

  const VehicleModel* model_ = nullptr;
  std::vector<std::string> thruster_names_, fin_names_;
  Drive drive_ = Drive::kMission;
  bool aborted_ = false;
  bool paused_ = false;
  uint32_t pending_command_id_ = 0;  // received, not yet applied
  uint32_t applied_command_id_ = 0;
  bool pending_take_ = false;
  v1::ActuatorSetpoint pending_actuators_;
  bool have_pending_actuators_ = false;
  v1::AutopilotSetpoint autopilot_;
  bool have_pending_autopilot_ = false;
  v1::AutopilotSetpoint last_logged_autopilot_;
  v1::ActuatorSetpoint last_logged_actuators_;
  // Run thread only.
  ActuatorCommands held_;
  std::optional<SetpointPilot> pilot_;
};

}  // namespace bathyray
