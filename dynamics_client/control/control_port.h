// The control port of `dynamics_client run --control-port`: a gRPC VehicleService
// (proto/bathyray/v1/vehicle_service.proto) served from the dynamics client, through
// which external control software (HIL or SIL) reads the first vehicle's sensors and
// commands its actuators. It is the run's ControlHook (control_hook.h).
//
// Semantics (README "Control port"):
//  - The vehicle obeys the last command: actuator commands by name (unnamed actuators
//    keep their command) or autopilot set-points (depth, heading, speed), flown by the
//    client's mission controller (guidance/mission_controller.h) on a straight
//    line-of-sight leg from where the set-point was received along the heading.
//    Commands replace whatever the scenario's own commands or mission asked for.
//  - Before the first command, and in failsafe, every thruster command is 0 (rpm, V or
//    N m) and every fin is at 0 rad.
//  - Command timeout T (default 1 s): when no command has arrived for more than T, the
//    failsafe engages and is logged as an event ("failsafe"); the next command releases
//    it ("failsafe_cleared"). T is wall time in real-time mode and simulation time in
//    lock-step mode (so lock-step runs stay deterministic). advance_steps alone does not
//    count as a command. T = 0 disables the timeout.
//  - Real-time mode: the run is paced to the wall clock (Pacer); updates are dropped
//    while no controller is connected.
//  - Lock-step mode: the clock advances only by steps the controller grants
//    (ControlMessage.advance_steps); with none granted the run waits at step k, after
//    the sensors of t_k were sent and a StepReady was queued, for as long as it takes
//    (forever without a controller; a controller that disconnects may reconnect, and
//    gets the updates queued meanwhile), or until ControlVehicleInfo::stop is set
//    (looked at every 50 ms; the step then goes ahead ungranted and the run stops at
//    the top of the next one). Updates are queued while no controller is connected.
//  - One controller at a time; a second Control call gets RESOURCE_EXHAUSTED.
//  - Events are also appended to events_csv_path (t_s,kind,message) and printed to
//    stderr.
//
// Thread safety: the ControlHook calls come from the run's thread; gRPC threads serve
// the stream; all shared state is behind one mutex.
#pragma once

#include <memory>
#include <string>

#include <grpcpp/channel.h>

#include "dynamics_client/control/control_hook.h"

namespace bathyray {

enum class ControlMode { kRealTime, kLockStep };

struct ControlPortOptions {
  // HOST:PORT, or PORT alone (then 127.0.0.1); port 0 picks a free port.
  std::string address = "127.0.0.1:0";
  ControlMode mode = ControlMode::kRealTime;
  double command_timeout_s = 1.0;
  std::string events_csv_path;  // empty: no file
};

// "5000" -> "127.0.0.1:5000"; "0.0.0.0:5000" unchanged. Throws std::invalid_argument
// naming --control-port for an empty value or a port outside 0..65535.
std::string ControlPortAddress(const std::string& value);

class ControlPort final : public ControlHook {
 public:
  // Starts serving. Throws std::runtime_error when the address cannot be bound and
  // std::invalid_argument for a negative or non-finite timeout.
  explicit ControlPort(const ControlPortOptions& options);
  ~ControlPort() override;
  ControlPort(const ControlPort&) = delete;
  ControlPort& operator=(const ControlPort&) = delete;

  // The bound port (the one picked when the address asked for 0).
  int port() const;
  // A channel to this service inside the process (tests).
  std::shared_ptr<grpc::Channel> InProcessChannel();
  // Failsafe engagements so far.
  uint64_t failsafe_count() const;

  void Start(const ControlVehicleInfo& info) override;
  void OnReading(const std::string& sensor, std::string_view csv_header,
                 std::span<const double> row, bool valid) override;
  void OnFrame(const std::string& sensor, double t_s, uint64_t sequence, bool late,
               const v1::RenderResult& result) override;
  void BeforeCommands(double t_s, uint64_t step) override;
  void ApplyCommands(double t_s, double dt_s, const VehicleState& state,
                     ActuatorCommands* commands) override;
  void Finish(double t_s) override;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace bathyray
