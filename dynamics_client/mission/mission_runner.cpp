#include "dynamics_client/mission/mission_runner.h"

#include <google/protobuf/util/json_util.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <vector>

#include <nlohmann/json.hpp>

#include "dynamics_client/actuators/affine_thruster.h"
#include "dynamics_client/dynamics/rk4_integrator.h"
#include "dynamics_client/dynamics/vehicle_model.h"
#include "dynamics_client/mission/pacer.h"
#include "dynamics_client/output/csv_writer.h"
#include "dynamics_client/output/sensor_log.h"
#include "dynamics_client/sensors/sensor_requests.h"
#include "dynamics_client/transport/frame_stream.h"
#include "proto/proto_conversions.h"
#include "proto/random.h"

namespace bathyray {
namespace {

constexpr double kDefaultStepS = 0.01;
constexpr double kTimeEpsilonS = 1e-9;

// A rendered sensor of one vehicle: its schedule, its frames in flight in time
// order, and its log.
struct RenderedTrack {
  const v1::SensorConfig* config = nullptr;
  uint64_t seed = 0;
  uint64_t next_frame = 0;
  double next_time_s = 0.0;
  double deadline_s = 0.0;  // simulated seconds a frame may take before it is late
  struct Pending {
    uint64_t sequence;
    double t_s;
  };
  std::deque<Pending> pending;
  std::unique_ptr<SensorLog> log;
};

// One vehicle of the run: model, state, actuator commands, outputs.
class VehicleRunner {
 public:
  VehicleRunner(const VehicleSetup& setup, size_t index, const v1::Scenario& scenario,
                const std::string& out_dir)
      : setup_(setup), index_(index), model_(MakeVehicleModel(setup.vehicle)) {
    const std::filesystem::path dir = std::filesystem::path(out_dir) / setup.out_subdir;
    std::filesystem::create_directories(dir / "sensors");
    state_.p_WB_W_m = ToEigen(setup.initial_pose_ned.position_m());
    state_.q_WB = ToEigen(setup.initial_pose_ned.orientation());
    rpm_.assign(model_.thrusters.size(), 0.0);
    for (size_t i = 0; i < model_.thrusters.size(); ++i) {
      thruster_index_[model_.thrusters[i].name] = i;
    }
    std::string header = kTrajectoryCsvHeader;
    for (const ThrusterModel& t : model_.thrusters) header += "," + t.name + "_cmd";
    trajectory_ = std::make_unique<CsvWriter>((dir / "trajectory.csv").string(), header);
    for (size_t j = 0; j < setup.sensors.size(); ++j) {
      const v1::SensorConfig& config = setup.sensors[j];
      RenderedTrack track;
      track.config = &config;
      track.seed = SensorSeed(scenario.seed(), index, j);
      track.deadline_s = scenario.pacing().frame_deadline_s() > 0.0
                             ? scenario.pacing().frame_deadline_s()
                             : 1.0 / config.rate_hz();
      track.log = MakeSensorLog(config, (dir / "sensors" / config.name()).string());
      rendered_.push_back(std::move(track));
    }
    summary_.name = setup.name;
    summary_.vehicle_name = model_.name;
    summary_.out_subdir = setup.out_subdir;
    summary_.start_ned_m = state_.p_WB_W_m;
  }

  // Open-loop command segments due at t_s.
  void ApplyCommands(double t_s) {
    while (next_command_ < setup_.commands.size() &&
           setup_.commands[next_command_].start_s() <= t_s + kTimeEpsilonS) {
      for (const auto& [name, value] : setup_.commands[next_command_].thruster_rpm()) {
        rpm_[thruster_index_.at(name)] = value;
      }
      ++next_command_;
    }
  }

  void WriteTrajectoryRow(double t_s) {
    const RollPitchYaw rpy = RollPitchYawFromQuaternion(state_.q_WB);
    trajectory_->Add(t_s)
        .Add(state_.p_WB_W_m.x()).Add(state_.p_WB_W_m.y()).Add(state_.p_WB_W_m.z())
        .Add(rpy.roll_rad).Add(rpy.pitch_rad).Add(rpy.yaw_rad);
    for (int i = 0; i < 6; ++i) trajectory_->Add(state_.nu_B(i));
    for (double rpm : rpm_) trajectory_->Add(rpm);
    trajectory_->EndRow();
  }

  // Requests every rendered frame due at t_s. server_down: a scheduled outage, the
  // frames fail at once with UNAVAILABLE.
  void RequestDueFrames(double t_s, double duration_s, const std::string& scene_id,
                        bool server_down, uint64_t* sequence, FrameStream* stream) {
    for (RenderedTrack& track : rendered_) {
      while (track.next_time_s <= t_s + kTimeEpsilonS &&
             track.next_time_s <= duration_s + kTimeEpsilonS) {
        const uint64_t seq = (*sequence)++;
        track.pending.push_back({seq, t_s});
        if (server_down) {
          stream->Fail(seq, grpc::StatusCode::UNAVAILABLE,
                       "render server lost (scheduled fault); frame not rendered");
        } else {
          v1::FrameContext context;
          context.set_scene_id(scene_id);
          ToProto(MakeTransform(state_.p_WB_W_m, state_.q_WB), context.mutable_vehicle_pose_ned());
          context.set_seed(MixSeed(track.seed, track.next_frame));
          context.set_t_s(t_s);
          v1::RenderRequest request;
          request.set_sequence(seq);
          FillSensorRequest(*track.config, context, &request);
          stream->Send(std::move(request));
        }
        ++track.next_frame;
        track.next_time_s = static_cast<double>(track.next_frame) / track.config->rate_hz();
      }
    }
  }

  // Writes every frame whose result is in, in each sensor's time order; with wait,
  // waits for all of them (the end of the run).
  void DrainFrames(FrameStream* stream, const Pacer& pacer, bool wait, RunSummary* run) {
    v1::RenderResult result;
    FrameStream::Clock::time_point arrival;
    for (RenderedTrack& track : rendered_) {
      while (!track.pending.empty()) {
        const RenderedTrack::Pending& front = track.pending.front();
        if (wait) {
          stream->Take(front.sequence, &result, &arrival);
        } else if (!stream->TryTake(front.sequence, &result, &arrival)) {
          break;
        }
        const bool late = pacer.IsLate(front.t_s, track.deadline_s, arrival);
        if (result.status_code() != 0) {
          ++run->frames_failed;
          if (run->first_error.empty()) {
            run->first_error = track.config->name() + ": " + result.status_message();
          }
        } else {
          ++run->frames_ok;
        }
        if (late) ++run->frames_late;
        track.log->Add(result, late);
        track.pending.pop_front();
      }
    }
  }

  void Step(double dt_s) {
    const Vector6d tau_B = TotalThrusterWrench(model_, rpm_);
    const Eigen::Vector3d p_before = state_.p_WB_W_m;
    StepRk4(model_, tau_B, dt_s, &state_);
    summary_.distance_m += (state_.p_WB_W_m - p_before).norm();
    summary_.max_speed_mps = std::max(summary_.max_speed_mps, state_.nu_B.head<3>().norm());
  }

  VehicleSummary Finish() {
    trajectory_->Close();
    summary_.end_ned_m = state_.p_WB_W_m;
    for (RenderedTrack& track : rendered_) summary_.sensors.push_back(track.log->Finish());
    return summary_;
  }

  uint64_t ExpectedFrames(double duration_s) const {
    uint64_t n = 0;
    for (const RenderedTrack& track : rendered_) {
      n += static_cast<uint64_t>(std::floor(duration_s * track.config->rate_hz() + 1e-9)) + 1;
    }
    return n;
  }

 private:
  const VehicleSetup& setup_;
  size_t index_;
  VehicleModel model_;
  VehicleState state_;
  std::vector<double> rpm_;
  std::map<std::string, size_t> thruster_index_;
  size_t next_command_ = 0;
  std::unique_ptr<CsvWriter> trajectory_;
  std::vector<RenderedTrack> rendered_;
  VehicleSummary summary_;
};

std::string LoadScene(const RunSetup& setup, RenderConnection& connection) {
  grpc::ClientContext context;
  v1::LoadSceneRequest request;
  *request.mutable_scene() = setup.scene;
  v1::SceneInfo info;
  const grpc::Status status = connection.stub().LoadScene(&context, request, &info);
  if (!status.ok()) {
    throw std::runtime_error("LoadScene on " + connection.description() + " failed (" +
                             std::to_string(status.error_code()) + "): " +
                             status.error_message());
  }
  return info.scene_id();
}

nlohmann::ordered_json Ned(const Eigen::Vector3d& p) { return {p.x(), p.y(), p.z()}; }

nlohmann::ordered_json SummaryJson(const RunSummary& summary) {
  nlohmann::ordered_json json;
  json["scenario"] = summary.scenario_name;
  json["scene_id"] = summary.scene_id;
  json["pacing"] = summary.pacing;
  json["duration_s"] = summary.duration_s;
  json["step_s"] = summary.step_s;
  json["steps"] = summary.steps;
  json["frames_requested"] = summary.frames_requested;
  json["frames_ok"] = summary.frames_ok;
  json["frames_failed"] = summary.frames_failed;
  json["frames_late"] = summary.frames_late;
  if (!summary.first_error.empty()) json["first_error"] = summary.first_error;
  nlohmann::ordered_json vehicles = nlohmann::ordered_json::array();
  for (const VehicleSummary& v : summary.vehicles) {
    nlohmann::ordered_json vj;
    vj["name"] = v.name;
    vj["vehicle"] = v.vehicle_name;
    vj["outputs"] = v.out_subdir.empty() ? "." : v.out_subdir;
    vj["start_ned_m"] = Ned(v.start_ned_m);
    vj["end_ned_m"] = Ned(v.end_ned_m);
    vj["distance_m"] = v.distance_m;
    vj["max_speed_mps"] = v.max_speed_mps;
    nlohmann::ordered_json sensors = nlohmann::ordered_json::array();
    for (const SensorSummary& s : v.sensors) {
      sensors.push_back({{"name", s.name}, {"kind", s.kind}, {"frames", s.frames},
                         {"returns", s.returns}, {"failed", s.failed}, {"late", s.late},
                         {"min_range_m", s.min_range_m}, {"mean_range_m", s.mean_range_m},
                         {"max_range_m", s.max_range_m}});
    }
    vj["sensors"] = sensors;
    vehicles.push_back(vj);
  }
  json["vehicles"] = vehicles;
  nlohmann::ordered_json faults = nlohmann::ordered_json::array();
  for (const FaultRecord& f : summary.faults) {
    faults.push_back({{"t_s", f.t_s}, {"vehicle", f.vehicle}, {"event", f.started ? "start" : "end"},
                      {"fault", f.description}});
  }
  json["faults"] = faults;
  return json;
}

void WriteJson(const nlohmann::ordered_json& json, const std::string& path) {
  std::ofstream out(path);
  out << json.dump(2) << '\n';
  if (!out) throw std::runtime_error(path + ": write failed");
}

}  // namespace

uint64_t VehicleSeed(uint64_t scenario_seed, size_t vehicle_index) {
  return MixSeed(MixSeed(scenario_seed, 0x76656869636c65ull), vehicle_index);
}

uint64_t SensorSeed(uint64_t scenario_seed, size_t vehicle_index, size_t sensor_index) {
  // Vehicle 0 keeps the foundation's seeds, so single-vehicle runs are unchanged.
  const uint64_t base =
      vehicle_index == 0 ? scenario_seed : MixSeed(VehicleSeed(scenario_seed, vehicle_index), 1);
  return MixSeed(base, sensor_index);
}

RunSummary RunMission(const RunSetup& setup, RenderConnection& connection,
                      const std::string& out_dir) {
  const auto wall_start = std::chrono::steady_clock::now();
  const v1::Scenario& scenario = setup.scenario;
  RunSummary summary;
  summary.scenario_name = scenario.name();
  summary.scene_id = LoadScene(setup, connection);

  const double dt_s = scenario.step_s() > 0.0 ? scenario.step_s() : kDefaultStepS;
  const auto steps = static_cast<uint64_t>(std::llround(scenario.duration_s() / dt_s));
  const double duration_s = static_cast<double>(steps) * dt_s;
  summary.duration_s = duration_s;
  summary.step_s = dt_s;
  const double trajectory_period_s =
      scenario.trajectory_rate_hz() > 0.0 ? 1.0 / scenario.trajectory_rate_hz() : 0.0;

  std::filesystem::create_directories(out_dir);
  std::vector<std::unique_ptr<VehicleRunner>> vehicles;
  for (size_t i = 0; i < setup.vehicles.size(); ++i) {
    vehicles.push_back(std::make_unique<VehicleRunner>(setup.vehicles[i], i, scenario, out_dir));
  }

  const Pacer pacer(scenario.pacing());
  summary.pacing = pacer.real_time() ? "real_time x" + FormatDouble(pacer.speedup()) : "offline";
  FrameStreamOptions stream_options;
  // Offline, the dynamics wait for room in the window; in real time they never wait,
  // and a frame beyond a generous window fails rather than stalling the clock.
  stream_options.block_when_full = !pacer.real_time();
  stream_options.window = pacer.real_time() ? 1024 : 64;
  FrameStream stream(connection, stream_options);

  uint64_t sequence = 0;
  double next_trajectory_s = 0.0;
  for (uint64_t step = 0; step <= steps; ++step) {
    // Rounded to the nanosecond so that logs read 29.99, not 29.990000000000002.
    const double t_s = std::round(static_cast<double>(step) * dt_s * 1e9) / 1e9;
    pacer.WaitUntil(t_s);
    const bool write_trajectory = t_s + kTimeEpsilonS >= next_trajectory_s;
    if (write_trajectory) next_trajectory_s += trajectory_period_s;
    for (auto& vehicle : vehicles) {
      vehicle->ApplyCommands(t_s);
      if (write_trajectory) vehicle->WriteTrajectoryRow(t_s);
      vehicle->RequestDueFrames(t_s, duration_s, summary.scene_id, /*server_down=*/false,
                                &sequence, &stream);
      vehicle->DrainFrames(&stream, pacer, /*wait=*/false, &summary);
    }
    if (step == steps) break;
    for (auto& vehicle : vehicles) vehicle->Step(dt_s);
    ++summary.steps;
  }
  for (auto& vehicle : vehicles) vehicle->DrainFrames(&stream, pacer, /*wait=*/true, &summary);
  summary.frames_requested = sequence;
  summary.stream_reconnects = stream.reconnects();
  for (auto& vehicle : vehicles) summary.vehicles.push_back(vehicle->Finish());
  summary.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return summary;
}

void WriteSummaryJson(const RunSummary& summary, const std::string& path) {
  WriteJson(SummaryJson(summary), path);
}

void WriteRunJson(const RunSetup& setup, const RunSummary& summary, const std::string& path) {
  google::protobuf::util::JsonPrintOptions options;
  options.preserve_proto_field_names = true;
  std::string scenario_json;
  (void)google::protobuf::util::MessageToJsonString(setup.scenario, &scenario_json, options);
  nlohmann::ordered_json json;
  json["scenario"] = nlohmann::ordered_json::parse(scenario_json);
  nlohmann::ordered_json seeds;
  const uint64_t seed = setup.scenario.seed();
  seeds["scenario"] = seed;
  nlohmann::ordered_json vehicles = nlohmann::ordered_json::array();
  for (size_t i = 0; i < setup.vehicles.size(); ++i) {
    nlohmann::ordered_json sensors;
    for (size_t j = 0; j < setup.vehicles[i].sensors.size(); ++j) {
      sensors[setup.vehicles[i].sensors[j].name()] = SensorSeed(seed, i, j);
    }
    vehicles.push_back({{"name", setup.vehicles[i].name},
                        {"vehicle", VehicleSeed(seed, i)},
                        {"sensors", sensors}});
  }
  seeds["vehicles"] = vehicles;
  json["seeds"] = seeds;
  json["summary"] = SummaryJson(summary);
  WriteJson(json, path);
}

}  // namespace bathyray
