// The control port (dynamics_client/control/control_port.h) through its real gRPC
// service over the in-process channel: commands by name are applied and held, the
// failsafe engages exactly when the documented simulation-time timeout is exceeded in
// lock-step, a second controller is refused, bad commands are rejected, two
// lock-step runs driven by the same deterministic controller write identical files, and
// a lock-step run waiting for a controller that never comes stops when asked (Ctrl-C).
#include "dynamics_client/control/control_port.h"

#include <gtest/gtest.h>
#include <grpcpp/grpcpp.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>
#include <thread>

#include <google/protobuf/util/json_util.h>

#include "bathyray/v1/vehicle_service.grpc.pb.h"
#include "dynamics_client/control/control_hook_chain.h"
#include "dynamics_client/mission/mission_runner.h"
#include "dynamics_client/mission/run_setup.h"
#include "proto/message_file.h"

namespace bathyray {
namespace {

using Stream = grpc::ClientReaderWriter<v1::ControlMessage, v1::VehicleUpdate>;

VehicleModel Remus() {
  v1::VehicleSpec spec;
  LoadMessageFile(std::string(BATHYRAY_SOURCE_DIR) + "/dynamics_client/vehicles/remus100.yaml",
                  &spec);
  return MakeVehicleModel(spec);
}

ControlVehicleInfo Info(const VehicleModel& model) {
  ControlVehicleInfo info;
  info.scenario = "test";
  info.vehicle = model.name;
  info.model = &model;
  info.step_s = 0.01;
  info.duration_s = 10.0;
  info.sensors = {"depth"};
  return info;
}

v1::ControlMessage Actuators(uint64_t id, uint64_t advance,
                             std::initializer_list<std::pair<const char*, double>> thrusters,
                             std::initializer_list<std::pair<const char*, double>> fins) {
  v1::ControlMessage message;
  message.set_command_id(id);
  message.set_advance_steps(advance);
  auto* actuators = message.mutable_actuators();
  for (const auto& [name, value] : thrusters) (*actuators->mutable_thruster_command())[name] = value;
  for (const auto& [name, value] : fins) (*actuators->mutable_fin_angle_rad())[name] = value;
  return message;
}

// Reads updates until one satisfies pred; false when the stream ends first.
template <typename Pred>
bool ReadUntil(Stream& stream, v1::VehicleUpdate* update, Pred pred) {
  while (stream.Read(update)) {
    if (pred(*update)) return true;
  }
  return false;
}

ActuatorCommands Scenario(double rpm, double fin_rad) {
  ActuatorCommands commands;
  commands.thruster = {rpm};
  commands.fin_angle_rad = {fin_rad, fin_rad};
  return commands;
}

TEST(ControlPort, AppliesCommandsByNameAndHoldsThem) {
  const VehicleModel model = Remus();
  ControlPortOptions options;
  options.mode = ControlMode::kLockStep;
  ControlPort port(options);
  port.Start(Info(model));
  auto stub = v1::VehicleService::NewStub(port.InProcessChannel());
  grpc::ClientContext context;
  auto stream = stub->Control(&context);
  v1::VehicleUpdate update;
  ASSERT_TRUE(stream->Read(&update));
  ASSERT_TRUE(update.has_hello());
  EXPECT_EQ(update.hello().mode(), "lock-step");
  ASSERT_EQ(update.hello().thrusters_size(), 1);
  EXPECT_EQ(update.hello().thrusters(0), "propeller");
  EXPECT_EQ(update.hello().thruster_units(0), "rpm");
  ASSERT_EQ(update.hello().fins_size(), 2);
  EXPECT_EQ(update.hello().fins(0), "rudder");
  EXPECT_EQ(update.hello().fins(1), "stern");

  const VehicleState state;
  // Before the first command the scenario's commands are replaced by zeros.
  v1::ControlMessage advance_only;
  advance_only.set_advance_steps(1);
  ASSERT_TRUE(stream->Write(advance_only));
  port.BeforeCommands(0.0, 0);
  ActuatorCommands commands = Scenario(500.0, 0.3);
  port.ApplyCommands(0.0, 0.01, state, &commands);
  EXPECT_EQ(commands.thruster, std::vector<double>({0.0}));
  EXPECT_EQ(commands.fin_angle_rad, std::vector<double>({0.0, 0.0}));

  ASSERT_TRUE(stream->Write(Actuators(7, 1, {{"propeller", 1000.0}}, {{"rudder", 0.2}})));
  port.BeforeCommands(0.01, 1);
  commands = Scenario(500.0, 0.3);
  port.ApplyCommands(0.01, 0.01, state, &commands);
  EXPECT_EQ(commands.thruster, std::vector<double>({1000.0}));
  EXPECT_EQ(commands.fin_angle_rad, std::vector<double>({0.2, 0.0}));

  // Unnamed actuators keep their last command.
  ASSERT_TRUE(stream->Write(Actuators(8, 1, {}, {{"stern", -0.1}})));
  port.BeforeCommands(0.02, 2);
  commands = Scenario(500.0, 0.3);
  port.ApplyCommands(0.02, 0.01, state, &commands);
  EXPECT_EQ(commands.thruster, std::vector<double>({1000.0}));
  EXPECT_EQ(commands.fin_angle_rad, std::vector<double>({0.2, -0.1}));

  // The true state of that step is stamped with the command it obeyed.
  ASSERT_TRUE(ReadUntil(*stream, &update, [](const v1::VehicleUpdate& u) {
    return u.has_state() && u.command_id() == 8;
  }));
  EXPECT_DOUBLE_EQ(update.state().t_s(), 0.02);
  EXPECT_EQ(update.state().nu_b_size(), 6);
  EXPECT_EQ(port.failsafe_count(), 0u);
  port.Finish(0.02);
  ASSERT_TRUE(ReadUntil(*stream, &update, [](const v1::VehicleUpdate& u) {
    return u.has_event() && u.event().kind() == "end";
  }));
  stream->WritesDone();
  EXPECT_TRUE(stream->Finish().ok());
}

TEST(ControlPort, FailsafeEngagesWhenTheSimulationTimeTimeoutIsExceeded) {
  const VehicleModel model = Remus();
  ControlPortOptions options;
  options.mode = ControlMode::kLockStep;
  options.command_timeout_s = 0.5;
  const std::string events = ::testing::TempDir() + "control_port_events.csv";
  options.events_csv_path = events;
  ControlPort port(options);
  port.Start(Info(model));
  auto stub = v1::VehicleService::NewStub(port.InProcessChannel());
  grpc::ClientContext context;
  auto stream = stub->Control(&context);
  v1::VehicleUpdate update;
  ASSERT_TRUE(stream->Read(&update));
  // One command at t = 0, then 100 steps granted without a new command.
  ASSERT_TRUE(stream->Write(Actuators(1, 100, {{"propeller", 1200.0}}, {{"rudder", 0.1}})));
  const VehicleState state;
  int first_off_step = -1;
  for (int k = 0; k < 100; ++k) {
    const double t_s = std::round(k * 0.01 * 1e9) / 1e9;
    port.BeforeCommands(t_s, static_cast<uint64_t>(k));
    ActuatorCommands commands = Scenario(0.0, 0.0);
    port.ApplyCommands(t_s, 0.01, state, &commands);
    if (commands.thruster[0] == 0.0 && first_off_step < 0) first_off_step = k;
    if (first_off_step >= 0) {
      EXPECT_EQ(commands.thruster[0], 0.0) << "step " << k;
      EXPECT_EQ(commands.fin_angle_rad, std::vector<double>({0.0, 0.0})) << "step " << k;
    } else {
      EXPECT_EQ(commands.thruster[0], 1200.0) << "step " << k;
    }
  }
  // Age 0.50 s is still within the timeout; 0.51 s exceeds it.
  EXPECT_EQ(first_off_step, 51);
  EXPECT_EQ(port.failsafe_count(), 1u);
  ASSERT_TRUE(ReadUntil(*stream, &update, [](const v1::VehicleUpdate& u) {
    return u.has_event() && u.event().kind() == "failsafe";
  }));
  EXPECT_DOUBLE_EQ(update.event().t_s(), 0.51);

  // A new command releases the failsafe.
  ASSERT_TRUE(stream->Write(Actuators(2, 1, {{"propeller", 800.0}}, {})));
  port.BeforeCommands(1.0, 100);
  ActuatorCommands commands = Scenario(0.0, 0.0);
  port.ApplyCommands(1.0, 0.01, state, &commands);
  EXPECT_EQ(commands.thruster[0], 800.0);
  EXPECT_EQ(commands.fin_angle_rad, std::vector<double>({0.1, 0.0}));
  port.Finish(1.0);
  ASSERT_TRUE(ReadUntil(*stream, &update, [](const v1::VehicleUpdate& u) {
    return u.has_event() && u.event().kind() == "end";
  }));
  stream->WritesDone();
  EXPECT_TRUE(stream->Finish().ok());
  std::ifstream in(events);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_NE(text.str().find("0.51,failsafe,"), std::string::npos) << text.str();
  EXPECT_NE(text.str().find(",failsafe_cleared,"), std::string::npos) << text.str();
}

TEST(ControlPort, RefusesASecondControllerAndRejectsUnknownActuators) {
  const VehicleModel model = Remus();
  ControlPortOptions options;
  options.mode = ControlMode::kLockStep;
  ControlPort port(options);
  port.Start(Info(model));
  auto stub = v1::VehicleService::NewStub(port.InProcessChannel());
  grpc::ClientContext context;
  auto stream = stub->Control(&context);
  v1::VehicleUpdate update;
  ASSERT_TRUE(stream->Read(&update));

  grpc::ClientContext second_context;
  auto second = stub->Control(&second_context);
  v1::VehicleUpdate ignored;
  EXPECT_FALSE(second->Read(&ignored));
  EXPECT_EQ(second->Finish().error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);

  ASSERT_TRUE(stream->Write(Actuators(3, 1, {{"bow_thruster", 100.0}}, {})));
  ASSERT_TRUE(ReadUntil(*stream, &update, [](const v1::VehicleUpdate& u) {
    return u.has_event() && u.event().kind() == "rejected";
  }));
  EXPECT_NE(update.event().message().find("bow_thruster"), std::string::npos);
  port.BeforeCommands(0.0, 0);
  ActuatorCommands commands = Scenario(0.0, 0.0);
  port.ApplyCommands(0.0, 0.01, VehicleState{}, &commands);
  EXPECT_EQ(commands.thruster[0], 0.0);
  port.Finish(0.0);
  ASSERT_TRUE(ReadUntil(*stream, &update, [](const v1::VehicleUpdate& u) {
    return u.has_event() && u.event().kind() == "end";
  }));
  stream->WritesDone();
  EXPECT_TRUE(stream->Finish().ok());
}

TEST(ControlPort, AutopilotSetpointDrivesThePropellerAndFins) {
  const VehicleModel model = Remus();
  ControlPortOptions options;
  options.mode = ControlMode::kLockStep;
  ControlPort port(options);
  port.Start(Info(model));
  auto stub = v1::VehicleService::NewStub(port.InProcessChannel());
  grpc::ClientContext context;
  auto stream = stub->Control(&context);
  v1::VehicleUpdate update;
  ASSERT_TRUE(stream->Read(&update));
  v1::ControlMessage message;
  message.set_command_id(4);
  message.set_advance_steps(1);
  message.mutable_autopilot()->set_depth_m(10.0);
  message.mutable_autopilot()->set_heading_rad(1.5707963267948966);  // east
  message.mutable_autopilot()->set_speed_mps(1.5);
  ASSERT_TRUE(stream->Write(message));
  port.BeforeCommands(0.0, 0);
  VehicleState state;  // at the surface heading north, at rest
  ActuatorCommands commands = Scenario(0.0, 0.0);
  port.ApplyCommands(0.0, 0.01, state, &commands);
  // At rest, 1.5 m/s asked: ahead; east is to starboard: positive rudder; 10 m
  // deeper: nose down, a positive stern plane (remus100.yaml: a positive stern plane
  // pitches the nose down, as an open-loop run shows).
  EXPECT_GT(commands.thruster[0], 0.0);
  EXPECT_GT(commands.fin_angle_rad[0], 0.0);
  EXPECT_GT(commands.fin_angle_rad[1], 0.0);
  port.Finish(0.0);
  ASSERT_TRUE(ReadUntil(*stream, &update, [](const v1::VehicleUpdate& u) {
    return u.has_event() && u.event().kind() == "end";
  }));
  stream->WritesDone();
  EXPECT_TRUE(stream->Finish().ok());
}

TEST(ControlPortAddress, AcceptsPortOrHostPortAndNamesTheFlag) {
  EXPECT_EQ(ControlPortAddress("5000"), "127.0.0.1:5000");
  EXPECT_EQ(ControlPortAddress("0.0.0.0:0"), "0.0.0.0:0");
  EXPECT_THROW(ControlPortAddress(""), std::invalid_argument);
  EXPECT_THROW(ControlPortAddress("70000"), std::invalid_argument);
  try {
    ControlPortAddress("localhost:x");
    ADD_FAILURE() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("--control-port"), std::string::npos);
  }
}

// A deterministic controller: at every StepReady, stern plane from the depth reading
// and rudder from the AHRS yaw, propeller at 1000 rpm, 5 steps granted.
void DeterministicController(ControlPort* port, int* step_readies) {
  auto stub = v1::VehicleService::NewStub(port->InProcessChannel());
  grpc::ClientContext context;
  auto stream = stub->Control(&context);
  v1::VehicleUpdate update;
  double depth_m = 0.0, yaw_rad = 0.0;
  uint64_t id = 0;
  while (stream->Read(&update)) {
    if (update.has_reading()) {
      const v1::SensorReading& r = update.reading();
      if (r.sensor() == "depth" && r.valid()) depth_m = r.values(2);
      if (r.sensor() == "ahrs" && r.valid()) yaw_rad = r.values(4);
    } else if (update.has_step_ready()) {
      ++*step_readies;
      const double stern = std::clamp(0.2 * (depth_m - 4.0), -0.4, 0.4);
      const double rudder = std::clamp(0.5 * (0.3 - yaw_rad), -0.4, 0.4);
      if (!stream->Write(Actuators(++id, 5, {{"propeller", 1000.0}},
                                   {{"rudder", rudder}, {"stern", stern}}))) {
        break;
      }
    } else if (update.has_event() && update.event().kind() == "end") {
      break;
    }
  }
  stream->WritesDone();
  (void)stream->Finish();
}

std::string ReadAll(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(ControlPort, LockStepRunsAreDeterministic) {
  RunSetup setup =
      LoadScenarioRun(std::string(BATHYRAY_SOURCE_DIR) + "/tests/e2e/control_port_remus.yaml");
  setup.scenario.set_duration_s(4.0);
  std::string trajectories[2], depths[2];
  double distances[2] = {0.0, 0.0};
  for (int run = 0; run < 2; ++run) {
    const std::string out = ::testing::TempDir() + "control_port_lockstep_" + std::to_string(run);
    std::filesystem::remove_all(out);
    ControlPortOptions options;
    options.mode = ControlMode::kLockStep;
    ControlPort port(options);
    int step_readies = 0;
    std::thread controller(DeterministicController, &port, &step_readies);
    auto connection = RenderConnection::Open("");
    RunOptions run_options;
    run_options.control = &port;
    const RunSummary summary = RunMission(setup, *connection, out, run_options);
    controller.join();
    EXPECT_EQ(summary.steps, 400u);
    // Steps 0, 5, ..., 400 wait for the controller (401 commands points, every 5th).
    EXPECT_EQ(step_readies, 81);
    EXPECT_EQ(port.failsafe_count(), 0u);
    distances[run] = summary.vehicles.at(0).distance_m;
    trajectories[run] = ReadAll(out + "/trajectory.csv");
    depths[run] = ReadAll(out + "/sensors/depth.csv");
  }
  EXPECT_GT(trajectories[0].size(), 1000u);
  EXPECT_EQ(trajectories[0], trajectories[1]);
  EXPECT_EQ(depths[0], depths[1]);
  // The controller flew it: at 1000 rpm from rest (1 s propeller lag) it covers metres.
  EXPECT_GT(distances[0], 2.0);
  EXPECT_EQ(distances[0], distances[1]);
}

// What a controller saw of a run: every depth reading, frame and true state.
struct Seen {
  std::vector<v1::SensorReading> depth;
  std::vector<v1::FrameInfo> frames;
  uint64_t states = 0;
};

void RecordingController(ControlPort* port, Seen* seen) {
  auto stub = v1::VehicleService::NewStub(port->InProcessChannel());
  grpc::ClientContext context;
  auto stream = stub->Control(&context);
  v1::VehicleUpdate update;
  uint64_t id = 0;
  while (stream->Read(&update)) {
    if (update.has_reading() && update.reading().sensor() == "depth") {
      seen->depth.push_back(update.reading());
    } else if (update.has_frame()) {
      seen->frames.push_back(update.frame());
    } else if (update.has_state()) {
      ++seen->states;
    } else if (update.has_step_ready()) {
      v1::ControlMessage message = Actuators(++id, 10, {{"propeller", 800.0}}, {});
      message.set_want_frame_payloads(true);
      if (!stream->Write(message)) break;
    } else if (update.has_event() && update.event().kind() == "end") {
      break;
    }
  }
  stream->WritesDone();
  (void)stream->Finish();
}

TEST(ControlPort, StreamsEveryReadingFrameAndStateOfTheRun) {
  RunSetup setup =
      LoadScenarioRun(std::string(BATHYRAY_SOURCE_DIR) + "/tests/e2e/control_port_remus.yaml");
  setup.scenario.set_duration_s(2.0);
  v1::SensorConfig echo;
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(
                  R"({"name": "echo", "rate_hz": 2, "echo_sounder": {
                        "mount_body": {"orientation": {"w": 0.7071067811865476,
                                                       "y": -0.7071067811865476}},
                        "cone_half_angle_rad": 0.15, "max_range_m": 60,
                        "range_resolution_m": 0.05}})",
                  &echo)
                  .ok());
  setup.vehicles.at(0).sensors.push_back(echo);
  const std::string out = ::testing::TempDir() + "control_port_stream";
  std::filesystem::remove_all(out);
  ControlPortOptions options;
  options.mode = ControlMode::kLockStep;
  ControlPort port(options);
  Seen seen;
  std::thread controller(RecordingController, &port, &seen);
  auto connection = RenderConnection::Open("");
  RunOptions run_options;
  run_options.control = &port;
  const RunSummary summary = RunMission(setup, *connection, out, run_options);
  controller.join();
  ASSERT_EQ(summary.steps, 200u);
  EXPECT_EQ(seen.states, 201u);  // one per step, t = 0 .. 2 s

  // Depth: 10 Hz over 2 s, the rows of sensors/depth.csv, columns named once.
  std::ifstream csv(out + "/sensors/depth.csv");
  std::string header, line;
  std::getline(csv, header);
  EXPECT_EQ(header, "t_s,valid,depth_m");
  std::vector<std::string> rows;
  while (std::getline(csv, line)) rows.push_back(line);
  ASSERT_EQ(seen.depth.size(), 21u);
  ASSERT_EQ(rows.size(), seen.depth.size());
  ASSERT_EQ(seen.depth[0].columns_size(), 3);
  EXPECT_EQ(seen.depth[0].columns(2), "depth_m");
  EXPECT_EQ(seen.depth[1].columns_size(), 0);
  for (size_t i = 0; i < rows.size(); ++i) {
    double t_s = 0.0, valid = 0.0, depth_m = 0.0;
    ASSERT_EQ(std::sscanf(rows[i].c_str(), "%lf,%lf,%lf", &t_s, &valid, &depth_m), 3);
    ASSERT_EQ(seen.depth[i].values_size(), 3);
    EXPECT_NEAR(seen.depth[i].t_s(), 0.1 * static_cast<double>(i), 1e-9);
    EXPECT_NEAR(seen.depth[i].values(0), t_s, 1e-9);
    EXPECT_NEAR(seen.depth[i].values(2), depth_m, 1e-6) << "row " << i;
  }

  // Echo sounder at 2 Hz: frames at 0, 0.5, ..., 2 s, all rendered; payloads once asked.
  ASSERT_EQ(seen.frames.size(), 5u);
  size_t with_payload = 0;
  for (size_t i = 0; i < seen.frames.size(); ++i) {
    EXPECT_EQ(seen.frames[i].sensor(), "echo");
    EXPECT_NEAR(seen.frames[i].t_s(), 0.5 * static_cast<double>(i), 1e-9);
    EXPECT_EQ(seen.frames[i].status_code(), 0) << seen.frames[i].status_message();
    if (seen.frames[i].has_payload()) {
      ++with_payload;
      EXPECT_TRUE(seen.frames[i].payload().has_echo_sounder());
    }
  }
  EXPECT_GE(with_payload, 4u);
}

// Lock-step with no controller waits for a grant that never comes; setting
// RunOptions::stop must end that wait: the step goes ahead ungranted and the run
// throws RunInterrupted at the top of the next one, so trajectory.csv holds t = 0 only.
// A watchdog grants steps if the run still waits long after the stop, so a broken wait
// fails this test (watchdog_fired) instead of hanging it.
// Sets the stop flag when the run's first step reaches the controller's turn.
class StopAtFirstStep final : public ControlHook {
 public:
  explicit StopAtFirstStep(std::atomic<bool>* stop) : stop_(stop) {}
  void Start(const ControlVehicleInfo&) override {}
  void OnReading(const std::string&, std::string_view, std::span<const double>, bool) override {}
  void OnFrame(const std::string&, double, uint64_t, bool, const v1::RenderResult&) override {}
  void BeforeCommands(double, uint64_t step) override {
    if (step == 0) stop_->store(true);
  }
  void ApplyCommands(double, double, const VehicleState&, ActuatorCommands*) override {}
  void Finish(double) override {}

 private:
  std::atomic<bool>* stop_;
};

TEST(ControlPort, LockStepWithoutAControllerStopsWhenAsked) {
  RunSetup setup =
      LoadScenarioRun(std::string(BATHYRAY_SOURCE_DIR) + "/tests/e2e/control_port_remus.yaml");
  setup.scenario.set_duration_s(2.0);
  const std::string out = ::testing::TempDir() + "control_port_stop";
  std::filesystem::remove_all(out);
  ControlPortOptions options;
  options.mode = ControlMode::kLockStep;
  ControlPort port(options);
  std::atomic<bool> stop{false};
  std::mutex mu;
  std::condition_variable cv;
  bool run_returned = false;
  bool watchdog_fired = false;
  // The stop comes as the run reaches its first lock-step wait (a hook ahead of the port
  // in the chain), however long the run took to start on a loaded machine.
  StopAtFirstStep stopper(&stop);
  ControlHookChain hooks({&stopper, &port});
  std::thread watchdog([&] {
    std::unique_lock lock(mu);
    if (cv.wait_for(lock, std::chrono::seconds(30), [&] { return run_returned; })) return;
    watchdog_fired = true;
    lock.unlock();
    auto stub = v1::VehicleService::NewStub(port.InProcessChannel());
    grpc::ClientContext context;
    auto stream = stub->Control(&context);
    v1::VehicleUpdate hello;
    v1::ControlMessage grant;
    grant.set_advance_steps(1000);
    if (stream->Read(&hello)) (void)stream->Write(grant);
    lock.lock();
    cv.wait(lock, [&] { return run_returned; });
    context.TryCancel();
    (void)stream->Finish();
  });
  auto connection = RenderConnection::Open("");
  RunOptions run_options;
  run_options.control = &hooks;
  run_options.stop = &stop;
  bool interrupted = false;
  try {
    RunMission(setup, *connection, out, run_options);
  } catch (const RunInterrupted&) {
    interrupted = true;
  }
  {
    std::lock_guard lock(mu);
    run_returned = true;
  }
  cv.notify_all();
  watchdog.join();
  EXPECT_TRUE(interrupted);
  EXPECT_FALSE(watchdog_fired) << "the lock-step wait ignored the stop flag for 30 s";
  std::ifstream csv(out + "/trajectory.csv");
  std::string header, line;
  std::getline(csv, header);
  EXPECT_EQ(header.rfind("t_s,x_m,", 0), 0u) << header;
  std::vector<std::string> rows;
  while (std::getline(csv, line)) rows.push_back(line);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].rfind("0,", 0), 0u) << rows[0];
}

}  // namespace
}  // namespace bathyray
