// ControlHookChain (dynamics_client/control/control_hook_chain.h): every call reaches every
// hook in order, a later hook sees and may replace the commands an earlier one chose,
// and paused wall time adds up.
#include "dynamics_client/control/control_hook_chain.h"

#include <gtest/gtest.h>

#include <string>

namespace bathyray {
namespace {

class RecordingHook final : public ControlHook {
 public:
  RecordingHook(std::string name, std::string* journal, double rpm, int paused_ms)
      : name_(std::move(name)), journal_(journal), rpm_(rpm), paused_ms_(paused_ms) {}
  void Start(const ControlVehicleInfo&) override { *journal_ += name_ + ".start "; }
  void OnReading(const std::string& sensor, std::string_view, std::span<const double>, bool) override {
    *journal_ += name_ + ".reading(" + sensor + ") ";
  }
  void OnFrame(const std::string& sensor, double, uint64_t, bool, const v1::RenderResult&) override {
    *journal_ += name_ + ".frame(" + sensor + ") ";
  }
  void BeforeCommands(double, uint64_t) override { *journal_ += name_ + ".before "; }
  void ApplyCommands(double, double, const VehicleState&, ActuatorCommands* commands) override {
    *journal_ += name_ + ".apply(" + std::to_string(static_cast<int>(commands->thruster[0])) + ") ";
    commands->thruster[0] = rpm_;
  }
  void Finish(double) override { *journal_ += name_ + ".finish "; }
  std::chrono::steady_clock::duration TakePausedWall() override {
    return std::chrono::milliseconds(paused_ms_);
  }

 private:
  std::string name_;
  std::string* journal_;
  double rpm_;
  int paused_ms_;
};

TEST(ControlHookChainTest, CallsEveryHookInOrderAndTheLastWordWins) {
  std::string journal;
  RecordingHook port("port", &journal, 800.0, 0);
  RecordingHook console("console", &journal, 0.0, 0);
  RecordingHook watcher("watcher", &journal, 300.0, 0);
  ControlHookChain chain({&port, &console, &watcher});
  chain.Start(ControlVehicleInfo{});
  const double row[] = {0.0, 1.0};
  chain.OnReading("dvl", "t_s,valid", row, true);
  chain.OnFrame("sss", 0.0, 1, false, v1::RenderResult());
  chain.BeforeCommands(0.0, 0);
  ActuatorCommands commands;
  commands.thruster = {1000.0};
  chain.ApplyCommands(0.0, 0.01, VehicleState(), &commands);
  chain.Finish(1.0);
  EXPECT_EQ(journal,
            "port.start console.start watcher.start port.reading(dvl) console.reading(dvl) "
            "watcher.reading(dvl) port.frame(sss) console.frame(sss) watcher.frame(sss) "
            "port.before console.before watcher.before port.apply(1000) console.apply(800) "
            "watcher.apply(0) port.finish console.finish watcher.finish ");
  EXPECT_EQ(commands.thruster[0], 300.0);
}

TEST(ControlHookChainTest, PausedWallTimeAddsUp) {
  std::string journal;
  RecordingHook a("a", &journal, 0.0, 120);
  RecordingHook b("b", &journal, 0.0, 30);
  ControlHookChain chain({&a, &b});
  EXPECT_EQ(chain.TakePausedWall(), std::chrono::milliseconds(150));
}

}  // namespace
}  // namespace bathyray
