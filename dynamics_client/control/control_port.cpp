#include "dynamics_client/control/control_port.h"

#include <grpcpp/grpcpp.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <fstream>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <stdexcept>
#include <thread>

#include "bathyray/v1/vehicle_service.grpc.pb.h"
#include "dynamics_client/control/control_messages.h"
#include "dynamics_client/control/listen_address.h"
#include "dynamics_client/control/setpoint_pilot.h"

namespace bathyray {
namespace {

using Clock = std::chrono::steady_clock;

// Real-time mode: updates a slow controller has not taken beyond this are dropped
// (oldest first), so a stalled reader cannot grow the client's memory without bound.
constexpr size_t kMaxQueuedUpdatesRealTime = 100000;
// A blocking wait on the run's thread looks at ControlVehicleInfo::stop this often.
constexpr std::chrono::milliseconds kStopPollPeriod{50};

int64_t SteadyNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch())
      .count();
}

}  // namespace

std::string ControlPortAddress(const std::string& value) {
  return ListenAddress(value, "--control-port");
}

struct ControlPort::Impl final : public v1::VehicleService::Service {
  ControlPortOptions options;
  std::mutex mu;
  std::condition_variable cv;
  bool started = false;
  bool finished = false;
  ControlVehicleInfo info;
  std::map<std::string, size_t> thruster_index, fin_index;

  bool connected = false;
  std::deque<v1::VehicleUpdate> outbox;
  uint64_t dropped = 0;
  // Column names of each internal sensor, from its CSV header; every stream gets them
  // with its first reading of the sensor (see the writer loop of Control).
  std::map<std::string, std::vector<std::string>> sensor_columns;
  bool want_payloads = false;

  // Latest command received (under mu).
  bool has_command = false;
  uint64_t command_serial = 0;
  v1::ControlMessage latest;
  Clock::time_point last_command_wall;
  double last_command_sim_s = 0.0;
  uint64_t budget = 0;
  double current_t_s = 0.0;
  bool failsafe = false;
  uint64_t failsafe_count = 0;

  // Run-thread state.
  uint64_t applied_serial = 0;
  uint64_t applied_id = 0;
  enum class Mode { kNone, kActuators, kAutopilot } mode = Mode::kNone;
  ActuatorCommands held;
  std::optional<SetpointPilot> autopilot;  // made in Start

  std::ofstream events;
  std::unique_ptr<grpc::Server> server;
  int port = 0;

  bool lock_step() const { return options.mode == ControlMode::kLockStep; }

  // mu held.
  void Push(v1::VehicleUpdate&& update) {
    if (!connected && !lock_step()) return;
    if (!lock_step() && outbox.size() >= kMaxQueuedUpdatesRealTime) {
      outbox.pop_front();
      ++dropped;
    }
    outbox.push_back(std::move(update));
    cv.notify_all();
  }

  // mu held.
  void LogEvent(double t_s, const std::string& kind, const std::string& message) {
    std::fprintf(stderr, "dynamics_client: control t=%.3f s %s: %s\n", t_s, kind.c_str(),
                 message.c_str());
    if (events.is_open()) {
      std::string quoted = message;
      for (char& c : quoted) {
        if (c == '"') c = '\'';
      }
      events << t_s << ',' << kind << ",\"" << quoted << "\"\n";
      events.flush();
    }
    v1::VehicleUpdate update;
    update.set_command_id(applied_id);
    v1::ControlEvent* event = update.mutable_event();
    event->set_t_s(t_s);
    event->set_kind(kind);
    event->set_message(message);
    Push(std::move(update));
  }

  // mu held. The error of a command, or empty.
  std::string CheckCommand(const v1::ControlMessage& message) const {
    if (message.has_actuators()) return CheckActuatorSetpoint(message.actuators(), *info.model);
    if (message.has_autopilot()) return CheckAutopilotSetpoint(message.autopilot());
    return {};
  }

  // mu held.
  void Receive(const v1::ControlMessage& message) {
    v1::VehicleUpdate ack;
    ack.set_command_id(applied_id);
    ack.mutable_ack()->set_command_id(message.command_id());
    ack.mutable_ack()->set_server_receive_ns(SteadyNs());
    Push(std::move(ack));
    want_payloads = message.want_frame_payloads();
    if (message.command_case() != v1::ControlMessage::COMMAND_NOT_SET) {
      const std::string error = CheckCommand(message);
      if (!error.empty()) {
        LogEvent(current_t_s, "rejected", error);
      } else {
        latest = message;
        ++command_serial;
        has_command = true;
        last_command_wall = Clock::now();
        last_command_sim_s = current_t_s;
      }
    }
    if (lock_step() && message.advance_steps() > 0) {
      budget += message.advance_steps();
      cv.notify_all();
    }
  }

  grpc::Status Control(
      grpc::ServerContext* context,
      grpc::ServerReaderWriter<v1::VehicleUpdate, v1::ControlMessage>* stream) override {
    v1::VehicleUpdate hello;
    {
      std::unique_lock lock(mu);
      if (connected) {
        return {grpc::StatusCode::RESOURCE_EXHAUSTED,
                "another controller is connected to this control port"};
      }
      cv.wait(lock, [&] { return started || finished; });
      if (finished) return {grpc::StatusCode::UNAVAILABLE, "the run has ended"};
      connected = true;
      v1::Hello* h = hello.mutable_hello();
      FillHello(info, h);
      h->set_mode(lock_step() ? "lock-step" : "real-time");
      h->set_command_timeout_s(options.command_timeout_s);
      hello.set_command_id(applied_id);
      LogEvent(current_t_s, "connected", context->peer());
    }
    if (!stream->Write(hello)) {
      std::lock_guard lock(mu);
      connected = false;
      return grpc::Status::OK;
    }
    bool reader_done = false;
    std::thread reader([&] {
      v1::ControlMessage message;
      while (stream->Read(&message)) {
        std::lock_guard lock(mu);
        Receive(message);
      }
      std::lock_guard lock(mu);
      reader_done = true;
      cv.notify_all();
    });
    std::deque<v1::VehicleUpdate> sending;
    std::set<std::string> described;  // sensors whose columns this stream was sent
    std::unique_lock lock(mu);
    bool write_failed = false;
    while (!write_failed) {
      cv.wait(lock, [&] { return !outbox.empty() || reader_done || finished; });
      if (outbox.empty()) break;  // the controller left, or the run ended and all is sent
      sending.swap(outbox);
      // The first reading of each sensor on this stream names its columns.
      for (v1::VehicleUpdate& update : sending) {
        if (!update.has_reading()) continue;
        v1::SensorReading* reading = update.mutable_reading();
        if (!described.insert(reading->sensor()).second) {
          reading->clear_columns();
          continue;
        }
        if (reading->columns_size() == 0) {
          for (const std::string& column : sensor_columns[reading->sensor()]) reading->add_columns(column);
        }
      }
      lock.unlock();
      while (!sending.empty()) {
        if (!stream->Write(sending.front())) {
          write_failed = true;
          break;
        }
        sending.pop_front();
      }
      lock.lock();
      // Lock-step: what could not be sent waits for the next controller.
      while (!sending.empty()) {
        if (lock_step()) outbox.push_front(std::move(sending.back()));
        sending.pop_back();
      }
    }
    connected = false;
    if (!finished) LogEvent(current_t_s, "disconnected", context->peer());
    // Give the controller time to close its side after "end", then cut the call.
    if (!cv.wait_for(lock, std::chrono::seconds(2), [&] { return reader_done; })) {
      context->TryCancel();
    }
    lock.unlock();
    reader.join();
    return grpc::Status::OK;
  }

};

ControlPort::ControlPort(const ControlPortOptions& options) : impl_(std::make_unique<Impl>()) {
  if (!std::isfinite(options.command_timeout_s) || options.command_timeout_s < 0.0) {
    throw std::invalid_argument("--command-timeout must be >= 0 seconds, got " +
                                std::to_string(options.command_timeout_s));
  }
  impl_->options = options;
  if (!options.events_csv_path.empty()) {
    impl_->events.open(options.events_csv_path);
    if (!impl_->events) throw std::runtime_error(options.events_csv_path + ": cannot write");
    impl_->events << "t_s,kind,message\n";
  }
  grpc::ServerBuilder builder;
  builder.AddListeningPort(options.address, grpc::InsecureServerCredentials(), &impl_->port);
  builder.RegisterService(impl_.get());
  impl_->server = builder.BuildAndStart();
  if (!impl_->server || impl_->port == 0) {
    throw std::runtime_error("--control-port: cannot listen on " + options.address);
  }
}

ControlPort::~ControlPort() {
  {
    std::lock_guard lock(impl_->mu);
    impl_->finished = true;
    impl_->cv.notify_all();
  }
  impl_->server->Shutdown(std::chrono::system_clock::now() + std::chrono::seconds(3));
  impl_->server->Wait();
}

int ControlPort::port() const { return impl_->port; }

std::shared_ptr<grpc::Channel> ControlPort::InProcessChannel() {
  return impl_->server->InProcessChannel(grpc::ChannelArguments());
}

uint64_t ControlPort::failsafe_count() const {
  std::lock_guard lock(impl_->mu);
  return impl_->failsafe_count;
}

void ControlPort::Start(const ControlVehicleInfo& info) {
  std::lock_guard lock(impl_->mu);
  impl_->info = info;
  for (size_t i = 0; i < info.model->thrusters.size(); ++i) {
    impl_->thruster_index[info.model->thrusters[i].name] = i;
  }
  for (size_t i = 0; i < info.model->fins.size(); ++i) {
    impl_->fin_index[info.model->fins[i].name] = i;
  }
  impl_->held.thruster.assign(info.model->thrusters.size(), 0.0);
  impl_->held.fin_angle_rad.assign(info.model->fins.size(), 0.0);
  impl_->autopilot.emplace(*info.model, info.water_density_kgpm3);
  impl_->started = true;
  impl_->cv.notify_all();
}

void ControlPort::OnReading(const std::string& sensor, std::string_view csv_header,
                            std::span<const double> row, bool valid) {
  std::lock_guard lock(impl_->mu);
  if (!impl_->connected && !impl_->lock_step()) return;
  v1::VehicleUpdate update;
  update.set_command_id(impl_->applied_id);
  v1::SensorReading* reading = update.mutable_reading();
  reading->set_sensor(sensor);
  reading->set_t_s(row.empty() ? impl_->current_t_s : row[0]);
  reading->set_valid(valid);
  if (impl_->sensor_columns.find(sensor) == impl_->sensor_columns.end()) {
    impl_->sensor_columns[sensor] = SplitCsvColumns(csv_header);
  }
  reading->mutable_values()->Reserve(static_cast<int>(row.size()));
  for (double value : row) reading->add_values(value);
  impl_->Push(std::move(update));
}

void ControlPort::OnFrame(const std::string& sensor, double t_s, uint64_t sequence, bool late,
                          const v1::RenderResult& result) {
  std::lock_guard lock(impl_->mu);
  if (!impl_->connected && !impl_->lock_step()) return;
  v1::VehicleUpdate update;
  update.set_command_id(impl_->applied_id);
  v1::FrameInfo* frame = update.mutable_frame();
  frame->set_sensor(sensor);
  frame->set_t_s(t_s);
  frame->set_sequence(sequence);
  frame->set_status_code(result.status_code());
  frame->set_status_message(result.status_message());
  frame->set_late(late);
  if (impl_->want_payloads) *frame->mutable_payload() = result;
  impl_->Push(std::move(update));
}

void ControlPort::BeforeCommands(double t_s, uint64_t step) {
  std::unique_lock lock(impl_->mu);
  impl_->current_t_s = t_s;
  if (!impl_->lock_step()) return;
  if (impl_->budget == 0) {
    v1::VehicleUpdate update;
    update.set_command_id(impl_->applied_id);
    update.mutable_step_ready()->set_t_s(t_s);
    update.mutable_step_ready()->set_step(step);
    impl_->Push(std::move(update));
    // Woken by a grant, or every kStopPollPeriod to look at the stop flag (Ctrl-C):
    // then the step goes ahead ungranted and the run stops at the top of the next one.
    const std::atomic<bool>* stop = impl_->info.stop;
    while (impl_->budget == 0) {
      if (stop != nullptr && stop->load(std::memory_order_relaxed)) return;
      impl_->cv.wait_for(lock, kStopPollPeriod, [&] { return impl_->budget > 0; });
    }
  }
  --impl_->budget;
}

void ControlPort::ApplyCommands(double t_s, double dt_s, const VehicleState& state,
                                ActuatorCommands* commands) {
  Impl& d = *impl_;
  std::optional<v1::ControlMessage> fresh;
  {
    std::lock_guard lock(d.mu);
    if (d.command_serial != d.applied_serial) {
      fresh = d.latest;
      d.applied_serial = d.command_serial;
      d.applied_id = d.latest.command_id();
      if (d.failsafe) {
        d.failsafe = false;
        d.LogEvent(t_s, "failsafe_cleared", "command " + std::to_string(d.applied_id));
      }
    }
    if (d.has_command && !d.failsafe && d.options.command_timeout_s > 0.0) {
      const double age_s =
          d.lock_step() ? t_s - d.last_command_sim_s
                        : std::chrono::duration<double>(Clock::now() - d.last_command_wall).count();
      if (age_s > d.options.command_timeout_s + 1e-9) {
        d.failsafe = true;
        ++d.failsafe_count;
        char message[160];
        std::snprintf(message, sizeof(message),
                      "no command for %.3f s (%s timeout %g s): thrusters 0, fins 0", age_s,
                      d.lock_step() ? "simulation-time" : "wall-time",
                      d.options.command_timeout_s);
        d.LogEvent(t_s, "failsafe", message);
      }
    }
  }
  if (fresh) {
    if (fresh->has_actuators()) {
      d.mode = Impl::Mode::kActuators;
      for (const auto& [name, value] : fresh->actuators().thruster_command()) {
        d.held.thruster[d.thruster_index.at(name)] = value;
      }
      for (const auto& [name, value] : fresh->actuators().fin_angle_rad()) {
        d.held.fin_angle_rad[d.fin_index.at(name)] = value;
      }
    } else {
      const std::string error = d.autopilot->Set(fresh->autopilot(), state);
      d.mode = error.empty() ? Impl::Mode::kAutopilot : Impl::Mode::kNone;
      if (!error.empty()) {
        std::lock_guard lock(d.mu);
        d.LogEvent(t_s, "rejected", error);
      }
    }
  }
  bool off = false;
  {
    std::lock_guard lock(d.mu);
    off = !d.has_command || d.failsafe;
  }
  commands->thruster.assign(d.held.thruster.size(), 0.0);
  commands->fin_angle_rad.assign(d.held.fin_angle_rad.size(), 0.0);
  commands->body_velocity_B.setZero();
  if (!off && d.mode == Impl::Mode::kActuators) {
    commands->thruster = d.held.thruster;
    commands->fin_angle_rad = d.held.fin_angle_rad;
  } else if (!off && d.mode == Impl::Mode::kAutopilot && d.autopilot->active()) {
    d.autopilot->Update(t_s, dt_s, state, commands);
  }

  v1::VehicleUpdate update;
  FillTrueState(t_s, state, update.mutable_state());
  std::lock_guard lock(d.mu);
  update.set_command_id(d.applied_id);
  if (d.connected || d.lock_step()) d.Push(std::move(update));
}

void ControlPort::Finish(double t_s) {
  std::lock_guard lock(impl_->mu);
  impl_->LogEvent(t_s, "end", "run finished");
  impl_->finished = true;
  impl_->cv.notify_all();
}

}  // namespace bathyray
