// control_latency_bench: the control port (dynamics_client/control/control_port.h) against
// a bare gRPC baseline measured in the same process run, all over TCP on 127.0.0.1.
//
//  1. bare gRPC: an echo VehicleService in a second server whose Control handler answers
//     every ControlMessage with a VehicleUpdate ack on the handler's own thread (no run,
//     no queue); the client ping-pongs --commands messages: round trip median / p99.
//  2. the control port in real time: RunMission in a thread with a ControlPort on
//     127.0.0.1:0, REMUS 100 (tests/e2e/control_port_remus.yaml: DVL, AHRS, depth and the
//     IMU raised to 1 kHz) at step 0.001 s paced to the wall clock. The client sends an
//     actuator command right after a reading and times, per command, (a) command -> its
//     ack, (b) command -> the first `state` update stamped with its command_id (the plant
//     step that obeys it), (c) command -> the first `reading` stamped with it (the first
//     sensor sample that reflects it: README "Control port", two plant steps).
//  3. lock-step throughput: the same run in lock-step, the client answering every
//     step_ready with a command and advance_steps = 1 while reading every update (SIL at
//     one round trip per step), against the same run OFFLINE without the port. Steps/s
//     is timed from the end of step 0's BeforeCommands to Finish by a forwarding hook,
//     so scene loading is excluded from both; the offline figure is the median of
//     --offline-repeats runs (each takes tens of milliseconds).
// The first --warmup commands / messages of 1 and 2 are not counted. Percentiles are
// nearest-rank. Output: a table on stdout and, with --json FILE, the fields documented
// in README.md ("Control latency bench"), "schema": "bathyray.control_latency_bench.v1".
//
//   build/bench/control_latency_bench --json bench/results/control_latency.json
#include <grpcpp/grpcpp.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "bathyray/v1/vehicle_service.grpc.pb.h"
#include "dynamics_client/control/control_port.h"
#include "dynamics_client/mission/mission_runner.h"
#include "dynamics_client/mission/run_setup.h"
#include "dynamics_client/transport/render_connection.h"

namespace bathyray::control_bench {
namespace {

using Clock = std::chrono::steady_clock;
using Json = nlohmann::ordered_json;
using Stream = grpc::ClientReaderWriter<v1::ControlMessage, v1::VehicleUpdate>;

double Micros(Clock::duration d) { return std::chrono::duration<double, std::micro>(d).count(); }

int64_t SteadyNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch())
      .count();
}

struct Options {
  int commands = 1000;
  int warmup = 100;
  double lockstep_sim_s = 10.0;
  int offline_repeats = 5;
  double step_s = 0.001;
  double imu_rate_hz = 1000.0;
  std::string json_file;
};

struct Stats {
  size_t count = 0;
  double median = 0.0, p99 = 0.0, mean = 0.0, max = 0.0;
};

// Nearest-rank percentiles of values (microseconds).
Stats Summarise(std::vector<double> values) {
  Stats s;
  s.count = values.size();
  if (values.empty()) return s;
  std::sort(values.begin(), values.end());
  const auto rank = [&](double p) {
    const double r = std::ceil(p * static_cast<double>(values.size()));
    return values[static_cast<size_t>(std::clamp(r, 1.0, static_cast<double>(values.size()))) - 1];
  };
  s.median = rank(0.5);
  s.p99 = rank(0.99);
  double sum = 0.0;
  for (double v : values) sum += v;
  s.mean = sum / static_cast<double>(values.size());
  s.max = values.back();
  return s;
}

Json StatsJson(const Stats& s) {
  return {{"count", s.count}, {"median", s.median}, {"p99", s.p99}, {"mean", s.mean},
          {"max", s.max}};
}

// A command like a controller's: propeller and both fins named.
v1::ControlMessage Command(uint64_t id, uint64_t advance_steps) {
  v1::ControlMessage message;
  message.set_command_id(id);
  message.set_advance_steps(advance_steps);
  auto* actuators = message.mutable_actuators();
  (*actuators->mutable_thruster_command())["propeller"] = 1200.0;
  (*actuators->mutable_fin_angle_rad())["rudder"] = 0.01 * static_cast<double>(id % 7);
  (*actuators->mutable_fin_angle_rad())["stern"] = -0.02;
  return message;
}

// The baseline: Control answers each message at once with the ack the port sends.
class EchoVehicleService final : public v1::VehicleService::Service {
 public:
  grpc::Status Control(
      grpc::ServerContext* /*context*/,
      grpc::ServerReaderWriter<v1::VehicleUpdate, v1::ControlMessage>* stream) override {
    v1::ControlMessage message;
    v1::VehicleUpdate ack;
    while (stream->Read(&message)) {
      ack.set_command_id(message.command_id());
      ack.mutable_ack()->set_command_id(message.command_id());
      ack.mutable_ack()->set_server_receive_ns(SteadyNs());
      if (!stream->Write(ack)) break;
    }
    return grpc::Status::OK;
  }
};

std::shared_ptr<grpc::Channel> LoopbackChannel(int port) {
  auto channel = grpc::CreateChannel("127.0.0.1:" + std::to_string(port),
                                     grpc::InsecureChannelCredentials());
  if (!channel->WaitForConnected(std::chrono::system_clock::now() + std::chrono::seconds(10))) {
    throw std::runtime_error("cannot connect to 127.0.0.1:" + std::to_string(port));
  }
  return channel;
}

std::vector<double> BareGrpcRoundTrips(const Options& o) {
  EchoVehicleService service;
  grpc::ServerBuilder builder;
  int port = 0;
  builder.AddListeningPort("127.0.0.1:0", grpc::InsecureServerCredentials(), &port);
  builder.RegisterService(&service);
  std::unique_ptr<grpc::Server> server = builder.BuildAndStart();
  if (!server || port == 0) throw std::runtime_error("echo server: cannot listen on 127.0.0.1");
  auto stub = v1::VehicleService::NewStub(LoopbackChannel(port));
  grpc::ClientContext context;
  auto stream = stub->Control(&context);
  std::vector<double> rtt_us;
  rtt_us.reserve(static_cast<size_t>(o.commands));
  v1::VehicleUpdate update;
  for (int i = 0; i < o.warmup + o.commands; ++i) {
    const auto id = static_cast<uint64_t>(i + 1);
    const v1::ControlMessage message = Command(id, 0);
    const Clock::time_point sent = Clock::now();
    if (!stream->Write(message) || !stream->Read(&update)) {
      throw std::runtime_error("echo stream broke at message " + std::to_string(id));
    }
    const Clock::time_point back = Clock::now();
    if (update.ack().command_id() != id) throw std::runtime_error("echo answered out of order");
    if (i >= o.warmup) rtt_us.push_back(Micros(back - sent));
  }
  stream->WritesDone();
  const grpc::Status status = stream->Finish();
  if (!status.ok()) throw std::runtime_error("echo stream: " + status.error_message());
  server->Shutdown();
  return rtt_us;
}

// Forwards to `inner` (may be null) and times the run from the end of step 0's
// BeforeCommands to Finish.
class TimedHook final : public ControlHook {
 public:
  explicit TimedHook(ControlHook* inner) : inner_(inner) {}
  void Start(const ControlVehicleInfo& info) override {
    if (inner_) inner_->Start(info);
  }
  void OnReading(const std::string& sensor, std::string_view csv_header,
                 std::span<const double> row, bool valid) override {
    if (inner_) inner_->OnReading(sensor, csv_header, row, valid);
  }
  void OnFrame(const std::string& sensor, double t_s, uint64_t sequence, bool late,
               const v1::RenderResult& result) override {
    if (inner_) inner_->OnFrame(sensor, t_s, sequence, late, result);
  }
  void BeforeCommands(double t_s, uint64_t step) override {
    if (inner_) inner_->BeforeCommands(t_s, step);
    if (step == 0) first_ = Clock::now();
  }
  void ApplyCommands(double t_s, double dt_s, const VehicleState& state,
                     ActuatorCommands* commands) override {
    if (inner_) inner_->ApplyCommands(t_s, dt_s, state, commands);
  }
  void Finish(double t_s) override {
    last_ = Clock::now();
    if (inner_) inner_->Finish(t_s);
  }
  std::chrono::steady_clock::duration TakePausedWall() override {
    return inner_ ? inner_->TakePausedWall() : std::chrono::steady_clock::duration{};
  }
  double seconds() const { return std::chrono::duration<double>(last_ - first_).count(); }

 private:
  ControlHook* inner_;
  Clock::time_point first_{}, last_{};
};

RunSetup BenchSetup(const Options& o, double duration_s, v1::Pacing::Mode pacing) {
  RunSetup setup =
      LoadScenarioRun(std::string(BATHYRAY_SOURCE_DIR) + "/tests/e2e/control_port_remus.yaml");
  setup.scenario.set_step_s(o.step_s);
  setup.scenario.set_duration_s(duration_s);
  setup.scenario.mutable_pacing()->set_mode(pacing);
  setup.scenario.mutable_pacing()->set_speedup(1.0);
  bool has_imu = false;
  for (v1::SensorConfig& sensor : setup.vehicles.at(0).sensors) {
    if (sensor.has_imu()) {
      sensor.set_rate_hz(o.imu_rate_hz);
      has_imu = true;
    }
  }
  if (!has_imu) throw std::runtime_error("control_port_remus.yaml: no IMU to speed up");
  return setup;
}

std::string OutDir(const std::string& name) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / "control_latency_bench" / name;
  std::filesystem::remove_all(dir);
  return dir.string();
}

struct RunOutcome {
  uint64_t steps = 0;
  bool interrupted = false;  // RunOptions::stop ended it
  std::string error;         // anything else it threw
};

// RunMission of `setup` with `hook` and `stop` on a thread of its own, outputs in a
// scratch folder `name`; `outcome` is complete once the thread is joined.
std::thread StartRun(const RunSetup& setup, ControlHook* hook, const std::atomic<bool>* stop,
                     const std::string& name, RunOutcome* outcome) {
  return std::thread([&setup, hook, stop, name, outcome] {
    try {
      auto connection = RenderConnection::Open("");
      RunOptions options;
      options.control = hook;
      options.stop = stop;
      outcome->steps = RunMission(setup, *connection, OutDir(name), options).steps;
    } catch (const RunInterrupted&) {
      outcome->interrupted = true;
    } catch (const std::exception& e) {
      outcome->error = e.what();
    }
  });
}

struct RealTimeResult {
  std::vector<double> ack_us, state_us, reading_us;
  uint64_t failsafes = 0;
};

// The client of the real-time run: command after a reading, then wait for its ack,
// state and reading.
void TimeCommands(const Options& o, int port, RealTimeResult* result) {
  auto stub = v1::VehicleService::NewStub(LoopbackChannel(port));
  grpc::ClientContext context;
  auto stream = stub->Control(&context);
  v1::VehicleUpdate update;
  std::string error;
  if (!stream->Read(&update) || !update.has_hello()) error = "no hello from the control port";
  // Start timing after a reading, as a controller reacting to its sensors does.
  while (error.empty() && stream->Read(&update) && !update.has_reading()) {
  }
  for (int i = 0; error.empty() && i < o.warmup + o.commands; ++i) {
    const auto id = static_cast<uint64_t>(i + 1);
    const v1::ControlMessage message = Command(id, 0);
    const Clock::time_point sent = Clock::now();
    if (!stream->Write(message)) {
      error = "control stream broke";
      break;
    }
    double ack = -1.0, state = -1.0, reading = -1.0;
    while (ack < 0.0 || state < 0.0 || reading < 0.0) {
      if (!stream->Read(&update)) {
        error = "control stream ended";
        break;
      }
      const double us = Micros(Clock::now() - sent);
      if (update.has_ack() && update.ack().command_id() == id) ack = us;
      if (update.command_id() >= id) {
        if (state < 0.0 && update.has_state()) state = us;
        if (reading < 0.0 && update.has_reading()) reading = us;
      }
    }
    if (error.empty() && i >= o.warmup) {
      result->ack_us.push_back(ack);
      result->state_us.push_back(state);
      result->reading_us.push_back(reading);
    }
  }
  context.TryCancel();
  (void)stream->Finish();
  if (!error.empty()) throw std::runtime_error(error);
}

RealTimeResult RealTimeLatency(const Options& o) {
  // Long enough for every command at two steps each, with room for a slow machine; the
  // run is stopped (RunOptions::stop) once the commands are timed.
  const double duration_s = 60.0 + 0.01 * (o.commands + o.warmup);
  const RunSetup setup = BenchSetup(o, duration_s, v1::Pacing::REAL_TIME);
  ControlPortOptions port_options;
  port_options.mode = ControlMode::kRealTime;
  ControlPort port(port_options);
  std::atomic<bool> stop{false};
  RunOutcome outcome;
  std::thread run = StartRun(setup, &port, &stop, "real_time", &outcome);

  RealTimeResult result;
  std::string error;
  try {
    TimeCommands(o, port.port(), &result);
  } catch (const std::exception& e) {
    error = e.what();
  }
  stop.store(true);
  run.join();
  result.failsafes = port.failsafe_count();
  if (!error.empty()) throw std::runtime_error("real time: " + error);
  if (!outcome.error.empty()) throw std::runtime_error("real-time run: " + outcome.error);
  if (!outcome.interrupted) {
    throw std::runtime_error("real-time run: ended before all commands were timed");
  }
  return result;
}

struct ThroughputResult {
  uint64_t steps = 0;
  double seconds = 0.0;
  uint64_t updates = 0;  // lock-step: updates the controller read
  double steps_per_s() const { return static_cast<double>(steps) / seconds; }
};

// The SIL controller: every step_ready answered with a command granting one step.
// Returns the updates read; throws when the stream ends before the run's "end".
uint64_t GrantStepByStep(int port) {
  auto stub = v1::VehicleService::NewStub(LoopbackChannel(port));
  grpc::ClientContext context;
  auto stream = stub->Control(&context);
  v1::VehicleUpdate update;
  uint64_t id = 0, updates = 0;
  bool ended = false;
  while (stream->Read(&update)) {
    ++updates;
    if (update.has_step_ready()) {
      if (!stream->Write(Command(++id, 1))) break;
    } else if (update.has_event() && update.event().kind() == "end") {
      ended = true;
      break;
    }
  }
  stream->WritesDone();
  (void)stream->Finish();
  if (!ended) throw std::runtime_error("the stream ended before the run");
  return updates;
}

ThroughputResult LockStepThroughput(const Options& o) {
  const RunSetup setup = BenchSetup(o, o.lockstep_sim_s, v1::Pacing::OFFLINE);
  ControlPortOptions port_options;
  port_options.mode = ControlMode::kLockStep;
  ControlPort port(port_options);
  TimedHook hook(&port);
  ThroughputResult result;
  std::atomic<bool> stop{false};  // a failed controller must not leave the run waiting
  RunOutcome outcome;
  std::thread run = StartRun(setup, &hook, &stop, "lock_step", &outcome);
  std::string error;
  try {
    result.updates = GrantStepByStep(port.port());
  } catch (const std::exception& e) {
    error = e.what();
    stop.store(true);
  }
  run.join();
  if (!error.empty()) throw std::runtime_error("lock-step controller: " + error);
  if (!outcome.error.empty()) throw std::runtime_error("lock-step run: " + outcome.error);
  if (outcome.interrupted) throw std::runtime_error("lock-step run: interrupted");
  result.steps = outcome.steps;
  result.seconds = hook.seconds();
  return result;
}

ThroughputResult OfflineThroughput(const Options& o) {
  const RunSetup setup = BenchSetup(o, o.lockstep_sim_s, v1::Pacing::OFFLINE);
  TimedHook hook(nullptr);
  auto connection = RenderConnection::Open("");
  RunOptions options;
  options.control = &hook;
  ThroughputResult result;
  result.steps = RunMission(setup, *connection, OutDir("offline"), options).steps;
  result.seconds = hook.seconds();
  return result;
}

std::string LoadAverage() {
  std::ifstream in("/proc/loadavg");
  std::string one, five, fifteen;
  in >> one >> five >> fifteen;
  return one + " " + five + " " + fifteen;
}

int Run(const Options& o) {
  const std::string load_before = LoadAverage();
  const Stats bare = Summarise(BareGrpcRoundTrips(o));
  const RealTimeResult rt = RealTimeLatency(o);
  const Stats ack = Summarise(rt.ack_us), state = Summarise(rt.state_us),
              reading = Summarise(rt.reading_us);
  const ThroughputResult lock_step = LockStepThroughput(o);
  // The offline run takes tens of milliseconds: the median of several.
  std::vector<ThroughputResult> offline_runs;
  for (int i = 0; i < o.offline_repeats; ++i) offline_runs.push_back(OfflineThroughput(o));
  std::sort(offline_runs.begin(), offline_runs.end(),
            [](const ThroughputResult& a, const ThroughputResult& b) {
              return a.steps_per_s() < b.steps_per_s();
            });
  const ThroughputResult offline = offline_runs[offline_runs.size() / 2];
  const std::string load_after = LoadAverage();

  const double step_us = o.step_s * 1e6;
  std::printf("control_latency_bench: REMUS 100, step %g s, IMU %g Hz, %d commands after %d "
              "warm-up, loopback TCP; load %s -> %s\n",
              o.step_s, o.imu_rate_hz, o.commands, o.warmup, load_before.c_str(),
              load_after.c_str());
  std::printf("%-40s %10s %10s %12s %12s\n", "round trip (us)", "median", "p99",
              "median/bare", "p99/bare");
  const auto row = [&](const char* name, const Stats& s) {
    std::printf("%-40s %10.1f %10.1f %12.2f %12.2f\n", name, s.median, s.p99,
                s.median / bare.median, s.p99 / bare.p99);
  };
  row("bare gRPC echo", bare);
  row("port: command -> ack", ack);
  row("port: command -> first state with id", state);
  row("port: command -> first reading with id", reading);
  std::printf("(command -> reading in plant steps: median %.2f, p99 %.2f)\n",
              reading.median / step_us, reading.p99 / step_us);
  const double ratio = lock_step.steps_per_s() / offline.steps_per_s();
  const double lock_step_us = 1e6 / lock_step.steps_per_s();
  std::printf("%-40s %10s %10s %12s\n", "throughput", "steps", "steps/s", "us/step");
  std::printf("%-40s %10llu %10.0f %12.1f\n", "lock-step, 1 step per command",
              static_cast<unsigned long long>(lock_step.steps), lock_step.steps_per_s(),
              lock_step_us);
  std::printf("%-40s %10llu %10.0f %12.1f\n", "offline, no port (median run)",
              static_cast<unsigned long long>(offline.steps), offline.steps_per_s(),
              1e6 / offline.steps_per_s());
  std::printf("lock-step / offline: %.3f; lock-step step / bare round trip: %.2f; "
              "x real time: lock-step %.2f, offline %.2f\n",
              ratio, lock_step_us / bare.median, lock_step.steps_per_s() * o.step_s,
              offline.steps_per_s() * o.step_s);
  if (rt.failsafes > 0) {
    std::printf("warning: %llu failsafe engagements during the real-time run\n",
                static_cast<unsigned long long>(rt.failsafes));
  }

  if (!o.json_file.empty()) {
    Json j;
    j["schema"] = "bathyray.control_latency_bench.v1";
    j["scenario"] = "tests/e2e/control_port_remus.yaml";
    j["step_s"] = o.step_s;
    j["imu_rate_hz"] = o.imu_rate_hz;
    j["commands"] = o.commands;
    j["warmup"] = o.warmup;
    j["load_average"] = {{"before", load_before}, {"after", load_after}};
    j["bare_grpc_rtt_us"] = StatsJson(bare);
    j["real_time"] = {{"ack_rtt_us", StatsJson(ack)},
                      {"command_to_state_us", StatsJson(state)},
                      {"command_to_reading_us", StatsJson(reading)},
                      {"command_to_reading_steps_median", reading.median / step_us},
                      {"failsafes", rt.failsafes}};
    j["ratios_to_bare"] = {{"ack_median", ack.median / bare.median},
                           {"ack_p99", ack.p99 / bare.p99},
                           {"reading_median", reading.median / bare.median},
                           {"lock_step_us_per_step", lock_step_us / bare.median}};
    j["lock_step"] = {{"sim_s", o.lockstep_sim_s},
                      {"steps", lock_step.steps},
                      {"seconds", lock_step.seconds},
                      {"steps_per_s", lock_step.steps_per_s()},
                      {"updates_read", lock_step.updates}};
    j["offline"] = {{"runs", o.offline_repeats},
                    {"steps", offline.steps},
                    {"seconds", offline.seconds},
                    {"steps_per_s", offline.steps_per_s()}};
    j["lock_step_over_offline"] = ratio;
    const std::filesystem::path path(o.json_file);
    if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
    std::ofstream out(o.json_file);
    out << j.dump(2) << "\n";
    if (!out) throw std::runtime_error("--json: cannot write '" + o.json_file + "'");
  }
  std::filesystem::remove_all(std::filesystem::temp_directory_path() / "control_latency_bench");
  return 0;
}

}  // namespace
}  // namespace bathyray::control_bench

int main(int argc, char** argv) {
  CLI::App app{"control_latency_bench: the control port's latency and lock-step throughput "
               "against bare gRPC and an offline run, in one process run"};
  bathyray::control_bench::Options o;
  app.add_option("--commands", o.commands, "timed commands (and bare echo messages)")
      ->check(CLI::Range(10, 1000000))
      ->capture_default_str();
  app.add_option("--warmup", o.warmup, "commands / messages not timed first")
      ->check(CLI::Range(0, 100000))
      ->capture_default_str();
  app.add_option("--lockstep-sim", o.lockstep_sim_s,
                 "simulated seconds of the lock-step and offline runs")
      ->check(CLI::Range(0.1, 3600.0))
      ->capture_default_str();
  app.add_option("--offline-repeats", o.offline_repeats,
                 "offline runs (the median is the baseline)")
      ->check(CLI::Range(1, 101))
      ->capture_default_str();
  app.add_option("--step", o.step_s, "plant step, seconds (command -> reading is two steps)")
      ->check(CLI::Range(1e-4, 0.1))
      ->capture_default_str();
  app.add_option("--imu-rate", o.imu_rate_hz, "IMU rate, Hz (one reading per step at 1 / --step)")
      ->check(CLI::Range(1.0, 10000.0))
      ->capture_default_str();
  app.add_option("--json", o.json_file, "write the results as JSON to FILE");
  CLI11_PARSE(app, argc, argv);
  try {
    return bathyray::control_bench::Run(o);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "control_latency_bench: %s\n", e.what());
    return 1;
  }
}
