// The seam between a run (mission/mission_runner.cpp) and an external controller:
// RunMission calls these at fixed points of every step of the run's first vehicle when
// RunOptions::control is set (control/control_port.h implements them over gRPC).
//
// Per step k at t_s = k dt: frames due are requested, results drained (OnFrame) and
// internal sensors sampled (OnReading); then BeforeCommands (lock-step: blocks until
// the controller grants a step); then the scenario's commands / mission are computed
// and ApplyCommands may replace them (and sees the true state at t_s); then the plant
// steps. Finish once after the last step and the final drain.
//
// All calls come from the run's thread. Implementations do no per-step heap allocation
// on the run side beyond the update messages they queue.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "bathyray/v1/render_service.pb.h"
#include "dynamics_client/actuators/actuator_commands.h"
#include "dynamics_client/dynamics/vehicle_model.h"
#include "proto/vehicle_state.h"

namespace bathyray {

struct ControlVehicleInfo {
  std::string scenario;
  std::string vehicle;
  const VehicleModel* model = nullptr;  // outlives the run
  double water_density_kgpm3 = 1026.0;
  double step_s = 0.01;
  double duration_s = 0.0;
  std::vector<std::string> sensors;  // internal, then rendered
  // RunOptions::stop (Ctrl-C): a hook that blocks (lock-step, pause) returns once it is
  // set, and the run then stops at the top of its next step. May be null.
  const std::atomic<bool>* stop = nullptr;
};

class ControlHook {
 public:
  virtual ~ControlHook() = default;
  virtual void Start(const ControlVehicleInfo& info) = 0;
  // One internal sensor reading: its CSV header and row (t_s first).
  virtual void OnReading(const std::string& sensor, std::string_view csv_header,
                         std::span<const double> row, bool valid) = 0;
  // One rendered frame as logged (result carries its status).
  virtual void OnFrame(const std::string& sensor, double t_s, uint64_t sequence, bool late,
                       const v1::RenderResult& result) = 0;
  virtual void BeforeCommands(double t_s, uint64_t step) = 0;
  virtual void ApplyCommands(double t_s, double dt_s, const VehicleState& state,
                             ActuatorCommands* commands) = 0;
  virtual void Finish(double t_s) = 0;
  // Every other vehicle of the run, once per step after its commands are chosen (the
  // console draws the fleet); the hook drives none of them.
  virtual void OnFleetState(const std::string& /*vehicle*/, double /*t_s*/,
                            const VehicleState& /*state*/) {}
  // Wall time spent paused inside BeforeCommands since the last call (a console's
  // pause): a real-time run moves its schedule later by as much.
  virtual std::chrono::steady_clock::duration TakePausedWall() { return {}; }
};

}  // namespace bathyray
