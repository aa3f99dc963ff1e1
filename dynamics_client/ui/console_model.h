// The browser console's model of a run (proto/bathyray/v1/console.proto): what every
// connected browser sees of the run's first vehicle, and what the operator may command.
// It is a ControlHook (control/control_hook.h) on the run and the data behind the
// console's HTTP/WebSocket server (console_server.h).
//
// Interfaces (the page's top menu), in order: "navigation" (true state: x_m y_m z_m
// roll_rad pitch_rad yaw_rad u_mps v_mps w_mps p_radps q_radps r_radps), every sensor of
// the vehicle (internal: the columns of its CSV after t_s and valid, from its first
// reading; rendered: frames, late, failed), "thrusters" and "fins" (the commands applied,
// in their units, bars over their limits), "mission" (distance_m, coverage_m2,
// remaining_s) and "faults" (active: the scenario's faults on now).
// States: OFF before data; OK; WARNING for an invalid reading, a late frame, data older
// than 3 periods, the operator driving or a pause; ERROR for a failed frame, an active
// fault, an abort or a broken operating area. Changes to and from ERROR/WARNING are logged
// (at most one entry per interface per 5 s of simulation time).
//
// Fleet: the run's other vehicles (ConsoleDescription.fleet) are watched, not commanded:
// their true states ride in every ConsoleState and their track points carry their name.
//
// Driving: "mission" (the scenario's commands or mission, or a control port's
// commands: "controller"), "console" (take_control holds the commands of that step;
// actuators set commands by name; autopilot flies depth/heading/speed with
// SetpointPilot) or "failsafe" (abort: thrusters 0 and fins 0 until the end).
// Commands are applied at the next plant step; last_command_id then names them.
// Pause (real time): the run waits in BeforeCommands, and TakePausedWall moves the
// pacer's schedule by the pause.
//
// Updates: the hook side queues them; TakeUpdates (the server's broadcaster) moves them
// into the history a newcomer gets and returns them, so history + later updates is
// exactly what every other browser saw. States are built at state_rate_hz of wall time,
// and at once after a command is applied (so the operator sees it within a broadcast).
// Coverage: per side-scan ping, the swath edges at horizontal range sqrt(R^2 - a^2)
// abeam (R the last sample's slant range, a the altitude over the bathymetry map);
// coverage_m2 adds the quadrilaterals between consecutive pings (overlap counted twice).
//
// Thread safety: hook calls come from the run's thread, the rest from server threads;
// all state is behind one mutex.
#pragma once

#include <chrono>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "dynamics_client/control/control_hook.h"
#include "dynamics_client/mission/run_setup.h"
#include "dynamics_client/ui/bathymetry_map.h"

namespace bathyray {

struct ConsoleModelOptions {
  std::string log_csv_path;  // the black box (t_s,wall_unix_s,id,kind,comment_on,message); "" none
  bool control_port = false;
  double state_rate_hz = 10.0;
  double track_period_s = 0.5;          // simulation time between track points
  double camera_period_wall_s = 0.5;    // at most this often per camera
  int camera_max_width_px = 480;
  int waterfall_samples = 400;          // per channel, after max-pooling
  size_t history_states = 300;          // 30 s at 10 Hz
  size_t history_waterfall_rows = 400;  // per side-scan
};

class ConsoleModel final : public ControlHook {
 public:
  // Throws std::runtime_error when the log cannot be written.
  ConsoleModel(const RunSetup& setup, BathymetryMap map, ConsoleModelOptions options);
  ~ConsoleModel() override;
  ConsoleModel(const ConsoleModel&) = delete;
  ConsoleModel& operator=(const ConsoleModel&) = delete;

  // ConsoleUpdate JSON (proto field names): the description / the history.
  std::string DescriptionJson() const;
  std::string HistoryJson() const;
  // ConsoleState JSON of the latest state (for scripts: /api/state).
  std::string StateJson() const;
  // Moves the updates queued since the last call (and a state when due) into the
  // history and appends their JSON to *out.
  void TakeUpdates(std::vector<std::string>* out);
  // One ConsoleCommand JSON from a browser (`source` names it in the log). Returns the
  // ConsoleUpdate JSON of the error for that browser, or "" when accepted.
  std::string HandleCommand(std::string_view json, const std::string& source);

  const std::vector<uint8_t>& bathymetry_png() const { return bathymetry_png_; }
  std::string LogCsv() const;
  bool finished() const;
  // Log entries so far (tests).
  size_t log_size() const;

  void Start(const ControlVehicleInfo& info) override;
  void OnReading(const std::string& sensor, std::string_view csv_header,
                 std::span<const double> row, bool valid) override;
  void OnFrame(const std::string& sensor, double t_s, uint64_t sequence, bool late,
               const v1::RenderResult& result) override;
  void BeforeCommands(double t_s, uint64_t step) override;
  void ApplyCommands(double t_s, double dt_s, const VehicleState& state,
                     ActuatorCommands* commands) override;
  void Finish(double t_s) override;
  void OnFleetState(const std::string& vehicle, double t_s, const VehicleState& state) override;
  std::chrono::steady_clock::duration TakePausedWall() override;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
  std::vector<uint8_t> bathymetry_png_;
};

}  // namespace bathyray
