// Several ControlHooks on one run (the control port and the browser console): every call
// goes to each hook in order, so a later hook sees (and may replace) the commands an
// earlier one chose. Paused wall time adds up.
#pragma once

#include <vector>

#include "dynamics_client/control/control_hook.h"

namespace bathyray {

class ControlHookChain final : public ControlHook {
 public:
  explicit ControlHookChain(std::vector<ControlHook*> hooks) : hooks_(std::move(hooks)) {}

  void Start(const ControlVehicleInfo& info) override {
    for (ControlHook* hook : hooks_) hook->Start(info);
  }
  void OnReading(const std::string& sensor, std::string_view csv_header,
                 std::span<const double> row, bool valid) override {
    for (ControlHook* hook : hooks_) hook->OnReading(sensor, csv_header, row, valid);
  }
  void OnFrame(const std::string& sensor, double t_s, uint64_t sequence, bool late,
               const v1::RenderResult& result) override {
    for (ControlHook* hook : hooks_) hook->OnFrame(sensor, t_s, sequence, late, result);
  }
  void BeforeCommands(double t_s, uint64_t step) override {
    for (ControlHook* hook : hooks_) hook->BeforeCommands(t_s, step);
  }
  void ApplyCommands(double t_s, double dt_s, const VehicleState& state,
                     ActuatorCommands* commands) override {
    for (ControlHook* hook : hooks_) hook->ApplyCommands(t_s, dt_s, state, commands);
  }
  void OnFleetState(const std::string& vehicle, double t_s, const VehicleState& state) override {
    for (ControlHook* hook : hooks_) hook->OnFleetState(vehicle, t_s, state);
  }
  void Finish(double t_s) override {
    for (ControlHook* hook : hooks_) hook->Finish(t_s);
  }
  std::chrono::steady_clock::duration TakePausedWall() override {
    std::chrono::steady_clock::duration total{};
    for (ControlHook* hook : hooks_) total += hook->TakePausedWall();
    return total;
  }

 private:
  std::vector<ControlHook*> hooks_;
};

}  // namespace bathyray
