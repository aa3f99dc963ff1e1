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

#include "dynamics_client/actuators/actuator_commands.h"
#include "dynamics_client/control/control_hook.h"
#include "dynamics_client/dynamics/vehicle_model.h"
#include "dynamics_client/dynamics/vehicle_plant.h"
#include "dynamics_client/environment/environment_model.h"
#include "dynamics_client/guidance/mission_controller.h"
#include "dynamics_client/mission/fault_schedule.h"
#include "dynamics_client/mission/pacer.h"
#include "dynamics_client/output/csv_writer.h"
#include "dynamics_client/output/sensor_log.h"
#include "dynamics_client/sensors/internal/internal_sensor.h"
#include "dynamics_client/sensors/internal/ray_w.h"
#include "dynamics_client/sensors/internal/true_motion.h"
#include "dynamics_client/sensors/sensor_requests.h"
#include "dynamics_client/transport/frame_stream.h"
#include "proto/proto_conversions.h"
#include "proto/random.h"
#include "proto/scene_upload.h"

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
    v1::Pose X_WB;  // the vehicle pose the frame was requested from
  };
  std::deque<Pending> pending;
  std::unique_ptr<SensorLog> log;
  // Scheduled sensor fault: dropout (frames fail without being rendered) or stuck
  // (the last good frame repeats, restamped).
  v1::SensorFaultKind fault = v1::SENSOR_FAULT_KIND_UNSPECIFIED;
  v1::RenderResult last_good;
  bool has_last_good = false;
};

// An internal sensor of one vehicle, sampled by the client. Sensors that need rays
// (DVL, contact) keep their samples pending until the ranges come back.
struct InternalTrack {
  const v1::SensorConfig* config = nullptr;
  uint64_t seed = 0;
  std::unique_ptr<InternalSensor> sensor;
  std::unique_ptr<CsvWriter> csv;
  uint64_t next_frame = 0;
  double next_time_s = 0.0;
  struct Pending {
    TrueMotion motion;
    uint64_t first_sequence;
    size_t ray_count;
  };
  std::deque<Pending> pending;
  std::vector<Ray_W> rays;                       // scratch
  std::vector<std::optional<double>> ranges_m;   // scratch
  int valid_column = -1;
  int altitude_column = -1;     // DVL
  int bottom_lock_column = -1;  // DVL
  int collision_column = -1;    // contact
  uint64_t locked_samples = 0;  // DVL: samples in bottom lock
  double altitude_sum_m = 0.0;
  SensorSummary summary;
};

constexpr double kPi = 3.14159265358979323846;

// One vehicle of the run: model, plant, commands (open loop or mission), sensors,
// outputs.
class VehicleRunner {
 public:
  VehicleRunner(const VehicleSetup& setup, size_t index, const v1::Scenario& scenario,
                const EnvironmentModel& environment, const std::string& out_dir,
                const RunOptions& options)
      : setup_(setup),
        index_(index),
        environment_(environment),
        model_(MakeVehicleModel(setup.vehicle)),
        plant_(model_, environment, VehicleSeed(scenario.seed(), index), InitialState(setup)),
        control_(index == 0 ? options.control : nullptr) {
    const std::filesystem::path dir = std::filesystem::path(out_dir) / setup.out_subdir;
    std::filesystem::create_directories(dir / "sensors");
    commands_.thruster.assign(model_.thrusters.size(), 0.0);
    commands_.fin_angle_rad.assign(model_.fins.size(), 0.0);
    for (size_t i = 0; i < model_.thrusters.size(); ++i) thruster_index_[model_.thrusters[i].name] = i;
    for (size_t i = 0; i < model_.fins.size(); ++i) fin_index_[model_.fins[i].name] = i;
    if (setup.mission) mission_.emplace(*setup.mission, model_, "mission");

    std::string header = kTrajectoryCsvHeader;
    for (const std::string& column : plant_.actuator_column_names()) {
      header.push_back(',');
      header.append(column);
    }
    if (mission_) {
      for (std::string_view column : MissionStatusColumnNames()) {
        header.push_back(',');
        header.append(column);
      }
    }
    trajectory_ = std::make_unique<CsvWriter>((dir / "trajectory.csv").string(), header);

    for (size_t j = 0; j < setup.sensors.size(); ++j) {
      const v1::SensorConfig& config = setup.sensors[j];
      const std::string base = (dir / "sensors" / config.name()).string();
      const uint64_t seed = SensorSeed(scenario.seed(), index, j);
      if (IsInternalSensor(config)) {
        InternalTrack track;
        track.config = &config;
        track.seed = seed;
        track.sensor = MakeInternalSensor(config, seed);
        track.csv = std::make_unique<CsvWriter>(base + ".csv", track.sensor->CsvHeader());
        track.valid_column = track.sensor->ColumnIndex("valid");
        if (config.has_dvl()) {
          track.altitude_column = track.sensor->ColumnIndex("altitude_m");
          track.bottom_lock_column = track.sensor->ColumnIndex("bottom_lock");
        }
        if (config.has_contact()) track.collision_column = track.sensor->ColumnIndex("collision");
        track.summary.name = config.name();
        track.summary.kind = std::string(v1::SensorConfig::GetDescriptor()
                                             ->FindFieldByNumber(config.spec_case())
                                             ->name());
        sensor_slot_.push_back({true, internal_.size()});
        internal_.push_back(std::move(track));
        continue;
      }
      RenderedTrack track;
      track.config = &config;
      track.seed = seed;
      track.deadline_s = scenario.pacing().frame_deadline_s() > 0.0
                             ? scenario.pacing().frame_deadline_s()
                             : 1.0 / config.rate_hz();
      track.log = options.make_sensor_log ? options.make_sensor_log(config, base)
                                          : MakeSensorLog(config, base);
      track.next_time_s = setup.sensors_start_s;
      sensor_slot_.push_back({false, rendered_.size()});
      rendered_.push_back(std::move(track));
    }
    summary_.name = setup.name;
    summary_.vehicle_name = model_.name;
    summary_.out_subdir = setup.out_subdir;
    summary_.start_ned_m = plant_.state().p_WB_W_m;
  }

  static VehicleState InitialState(const VehicleSetup& setup) {
    VehicleState state;
    state.p_WB_W_m = ToEigen(setup.initial_pose_ned.position_m());
    state.q_WB = ToEigen(setup.initial_pose_ned.orientation());
    for (int i = 0; i < 6; ++i) state.nu_B(i) = setup.initial_nu_B[static_cast<size_t>(i)];
    return state;
  }

  // Open-loop command segments due at t_s, then the mission's commands.
  void UpdateCommands(double t_s, double dt_s) {
    while (next_command_ < setup_.commands.size() &&
           setup_.commands[next_command_].start_s() <= t_s + kTimeEpsilonS) {
      const v1::CommandSegment& segment = setup_.commands[next_command_];
      for (const auto& [name, value] : segment.thruster_rpm()) {
        commands_.thruster[thruster_index_.at(name)] = value;
      }
      for (const auto& [name, deg] : segment.fin_deg()) {
        commands_.fin_angle_rad[fin_index_.at(name)] = deg * kPi / 180.0;
      }
      if (segment.body_velocity_size() == 6) {
        for (int i = 0; i < 6; ++i) commands_.body_velocity_B(i) = segment.body_velocity(i);
      }
      ++next_command_;
    }
    if (mission_) mission_->Update(t_s, dt_s, plant_.state(), altitude_m_, &commands_);
    if (control_ != nullptr) control_->ApplyCommands(t_s, dt_s, plant_.state(), &commands_);
  }

  // What the control port tells its controller about this vehicle.
  const std::string& name() const { return setup_.name; }
  const VehicleState& state() const { return plant_.state(); }

  ControlVehicleInfo ControlInfo() const {
    ControlVehicleInfo info;
    info.vehicle = model_.name;
    info.model = &model_;
    info.water_density_kgpm3 = environment_.water_density_kgpm3;
    for (const InternalTrack& track : internal_) info.sensors.push_back(track.config->name());
    for (const RenderedTrack& track : rendered_) info.sensors.push_back(track.config->name());
    return info;
  }

  void WriteTrajectoryRow(double t_s) {
    const VehicleState& state = plant_.state();
    const RollPitchYaw rpy = RollPitchYawFromQuaternion(state.q_WB);
    trajectory_->Add(t_s)
        .Add(state.p_WB_W_m.x()).Add(state.p_WB_W_m.y()).Add(state.p_WB_W_m.z())
        .Add(rpy.roll_rad).Add(rpy.pitch_rad).Add(rpy.yaw_rad);
    for (int i = 0; i < 6; ++i) trajectory_->Add(state.nu_B(i));
    plant_.ActuatorColumnValues(&actuator_values_);
    for (double value : actuator_values_) trajectory_->Add(value);
    if (mission_) {
      for (double value : MissionStatusColumnValues(mission_->status())) trajectory_->Add(value);
    }
    trajectory_->EndRow();
  }

  // Applies the schedule's state at t_s to this vehicle (vehicle_index in the schedule).
  void ApplyFaults(const FaultSchedule& schedule, double t_s) {
    for (size_t i = 0; i < model_.thrusters.size(); ++i) {
      plant_.SetThrusterEfficiency(i, schedule.ThrusterEfficiency(index_, i, t_s));
    }
    for (size_t j = 0; j < sensor_slot_.size(); ++j) {
      const v1::SensorFaultKind kind = schedule.SensorFaultAt(index_, j, t_s);
      if (sensor_slot_[j].internal) {
        InternalSensor& sensor = *internal_[sensor_slot_[j].index].sensor;
        sensor.ForceDropout(kind == v1::SENSOR_FAULT_DROPOUT);
        sensor.ForceStuck(kind == v1::SENSOR_FAULT_STUCK);
      } else {
        rendered_[sensor_slot_[j].index].fault = kind;
      }
    }
  }

  // Requests every frame due at t_s: rendered sensors' frames, and the rays of internal
  // sensors that need them. server_down: a scheduled outage; frames fail at once.
  void RequestDueFrames(double t_s, double duration_s, const std::string& scene_id,
                        bool server_down, uint64_t* sequence, FrameStream* stream) {
    const VehicleState& state = plant_.state();
    for (RenderedTrack& track : rendered_) {
      while (Due(track.next_time_s, t_s, duration_s)) {
        const uint64_t seq = (*sequence)++;
        track.pending.push_back({seq, t_s, {}});
        ToProto(MakeTransform(state.p_WB_W_m, state.q_WB), &track.pending.back().X_WB);
        if (track.fault == v1::SENSOR_FAULT_STUCK && track.has_last_good) {
          v1::RenderResult stuck = track.last_good;
          stuck.set_sequence(seq);
          Restamp(t_s, &stuck);
          stuck_results_[seq] = std::move(stuck);
        } else if (track.fault == v1::SENSOR_FAULT_DROPOUT) {
          stream->Fail(seq, grpc::StatusCode::UNAVAILABLE,
                       "sensor dropout (scheduled fault); frame not rendered");
          ++frames_faulted_;
        } else if (server_down) {
          stream->Fail(seq, grpc::StatusCode::UNAVAILABLE,
                       "render server lost (scheduled fault); frame not rendered");
          ++frames_faulted_;
        } else {
          v1::FrameContext context;
          context.set_scene_id(scene_id);
          ToProto(MakeTransform(state.p_WB_W_m, state.q_WB), context.mutable_vehicle_pose_ned());
          context.set_seed(MixSeed(track.seed, track.next_frame));
          context.set_t_s(t_s);
          v1::RenderRequest request;
          request.set_sequence(seq);
          FillSensorRequest(*track.config, context, &request);
          stream->Send(std::move(request));
        }
        ++track.next_frame;
        track.next_time_s = setup_.sensors_start_s +
                            static_cast<double>(track.next_frame) / track.config->rate_hz();
      }
    }
    for (InternalTrack& track : internal_) {
      while (Due(track.next_time_s, t_s, duration_s)) {
        const TrueMotion motion = Truth(t_s);
        if (!track.sensor->NeedsRays()) {
          Record(track, motion, {});
        } else {
          track.sensor->Rays(motion, &track.rays);
          const uint64_t first = *sequence;
          for (size_t r = 0; r < track.rays.size(); ++r) {
            const uint64_t seq = (*sequence)++;
            if (server_down) {
              stream->Fail(seq, grpc::StatusCode::UNAVAILABLE,
                           "render server lost (scheduled fault); ray not traced");
              ++frames_faulted_;
              continue;
            }
            v1::RenderRequest request;
            request.set_sequence(seq);
            v1::EchoSounderRequest* echo = request.mutable_echo_sounder();
            MakeEchoSounderRayRequest(track.rays[r], echo->mutable_spec(),
                                      echo->mutable_context()->mutable_vehicle_pose_ned());
            echo->mutable_context()->set_scene_id(scene_id);
            echo->mutable_context()->set_seed(MixSeed(MixSeed(track.seed, track.next_frame), r));
            echo->mutable_context()->set_t_s(t_s);
            stream->Send(std::move(request));
          }
          track.pending.push_back({motion, first, track.rays.size()});
        }
        ++track.next_frame;
        track.next_time_s = static_cast<double>(track.next_frame) / track.config->rate_hz();
      }
    }
  }

  // Writes every result that is in, in each sensor's time order; with wait, waits for
  // them. Offline runs wait for internal sensors' rays at once (their readings feed the
  // autopilots), so the run is deterministic; real-time runs never wait mid-run.
  void DrainFrames(FrameStream* stream, const Pacer& pacer, bool wait, bool wait_for_rays,
                   RunSummary* run) {
    FrameStream::Clock::time_point arrival;
    for (RenderedTrack& track : rendered_) {
      while (!track.pending.empty()) {
        const RenderedTrack::Pending& front = track.pending.front();
        v1::RenderResult& result = scratch_result_;
        if (auto stuck = stuck_results_.find(front.sequence); stuck != stuck_results_.end()) {
          result = std::move(stuck->second);
          stuck_results_.erase(stuck);
          arrival = FrameStream::Clock::now();
        } else if (wait) {
          stream->Take(front.sequence, &result, &arrival);
        } else if (!stream->TryTake(front.sequence, &result, &arrival)) {
          break;
        }
        const bool late = pacer.IsLate(front.t_s, track.deadline_s, arrival);
        if (result.sensor_case() == v1::RenderResult::SENSOR_NOT_SET) {
          // A failed frame carries no sensor message: give it the sensor's kind and
          // the frame's time, so its log row is where it belongs.
          StampFailedFrame(*track.config, front.t_s, &result);
        }
        if (result.status_code() != 0) {
          ++run->frames_failed;
          // The failure of the earliest request, not the first to arrive: the same
          // on every farm.
          if (front.sequence < run->first_error_sequence) {
            run->first_error_sequence = front.sequence;
            run->first_error = track.config->name() + ": " + result.status_message();
          }
        } else {
          ++run->frames_ok;
          if (track.fault != v1::SENSOR_FAULT_STUCK) {
            track.last_good = result;
            track.has_last_good = true;
          }
        }
        if (late) ++run->frames_late;
        track.log->AddWithVehiclePose(result, late, front.X_WB);
        if (control_ != nullptr) {
          control_->OnFrame(track.config->name(), front.t_s, front.sequence, late, result);
        }
        track.pending.pop_front();
      }
    }
    for (InternalTrack& track : internal_) {
      while (!track.pending.empty()) {
        InternalTrack::Pending& front = track.pending.front();
        if (!wait && !wait_for_rays) {
          bool all_in = true;
          for (size_t r = 0; r < front.ray_count && all_in; ++r) {
            all_in = stream->Arrived(front.first_sequence + r);
          }
          if (!all_in) break;
        }
        track.ranges_m.assign(front.ray_count, std::nullopt);
        for (size_t r = 0; r < front.ray_count; ++r) {
          v1::RenderResult& result = scratch_result_;
          stream->Take(front.first_sequence + r, &result, &arrival);
          if (result.status_code() == 0 && result.echo_sounder().has_return()) {
            track.ranges_m[r] = result.echo_sounder().range_m();
          }
          // Rays are traced for the sensor; they count as frames of the run.
          if (result.status_code() == 0) {
            ++run->frames_ok;
          } else {
            ++run->frames_failed;
            if (front.first_sequence + r < run->first_error_sequence) {
              run->first_error_sequence = front.first_sequence + r;
              run->first_error = track.config->name() + " ray: " + result.status_message();
            }
          }
        }
        Record(track, front.motion, track.ranges_m);
        track.pending.pop_front();
      }
    }
  }

  void Step(double dt_s) {
    const Eigen::Vector3d p_before = plant_.state().p_WB_W_m;
    plant_.Step(commands_, dt_s);
    summary_.distance_m += (plant_.state().p_WB_W_m - p_before).norm();
    summary_.max_speed_mps =
        std::max(summary_.max_speed_mps, plant_.state().nu_B.head<3>().norm());
  }

  VehicleSummary Finish() {
    trajectory_->Close();
    summary_.end_ned_m = plant_.state().p_WB_W_m;
    summary_.mission_finished = mission_ && mission_->finished();
    summary_.has_mission = mission_.has_value();
    for (size_t j = 0; j < sensor_slot_.size(); ++j) {
      if (sensor_slot_[j].internal) {
        InternalTrack& track = internal_[sensor_slot_[j].index];
        track.csv->Close();
        summary_.sensors.push_back(track.summary);
      } else {
        summary_.sensors.push_back(rendered_[sensor_slot_[j].index].log->Finish());
      }
    }
    return summary_;
  }

  uint64_t frames_faulted() const { return frames_faulted_; }

 private:
  struct SensorSlot {
    bool internal;
    size_t index;
  };

  static bool Due(double next_time_s, double t_s, double duration_s) {
    return next_time_s <= t_s + kTimeEpsilonS && next_time_s <= duration_s + kTimeEpsilonS;
  }

  // A stuck frame keeps its content but carries the time it was (re)delivered.
  static void Restamp(double t_s, v1::RenderResult* result) {
    switch (result->sensor_case()) {
      case v1::RenderResult::kEchoSounder:
        result->mutable_echo_sounder()->set_t_s(t_s);
        break;
      case v1::RenderResult::kSideScan:
        result->mutable_side_scan()->set_t_s(t_s);
        break;
      case v1::RenderResult::kMultibeam:
        result->mutable_multibeam()->set_t_s(t_s);
        break;
      case v1::RenderResult::kCamera:
        result->mutable_camera()->set_t_s(t_s);
        break;
      default:
        break;
    }
  }

  static void StampFailedFrame(const v1::SensorConfig& config, double t_s,
                               v1::RenderResult* result) {
    switch (config.spec_case()) {
      case v1::SensorConfig::kEchoSounder:
        result->mutable_echo_sounder()->set_t_s(t_s);
        break;
      case v1::SensorConfig::kSideScan:
        result->mutable_side_scan()->set_t_s(t_s);
        break;
      case v1::SensorConfig::kMultibeam:
        result->mutable_multibeam()->set_t_s(t_s);
        break;
      case v1::SensorConfig::kCamera:
        result->mutable_camera()->set_t_s(t_s);
        break;
      default:
        break;
    }
  }

  TrueMotion Truth(double t_s) const {
    TrueMotion motion;
    motion.t_s = t_s;
    motion.p_WB_W_m = plant_.state().p_WB_W_m;
    motion.q_WB = plant_.state().q_WB;
    motion.nu_B = plant_.state().nu_B;
    motion.nu_dot_B = plant_.body_acceleration_B();
    motion.current_W_mps = plant_.current_W_mps();
    motion.water_density_kgpm3 = environment_.water_density_kgpm3;
    return motion;
  }

  void Record(InternalTrack& track, const TrueMotion& motion,
              std::span<const std::optional<double>> ranges_m) {
    const bool valid = track.sensor->Sample(motion, ranges_m, track.csv.get());
    ++track.summary.frames;
    if (valid) ++track.summary.returns;
    const std::span<const double> row = track.sensor->LastRow();
    if (control_ != nullptr) {
      control_->OnReading(track.config->name(), track.sensor->CsvHeader(), row, valid);
    }
    if (track.altitude_column >= 0 && track.bottom_lock_column >= 0) {
      const bool locked = valid && row[static_cast<size_t>(track.bottom_lock_column)] > 0.5;
      altitude_m_ = locked ? row[static_cast<size_t>(track.altitude_column)]
                           : std::numeric_limits<double>::quiet_NaN();
      if (locked) {
        const double altitude = altitude_m_;
        ++track.locked_samples;
        track.altitude_sum_m += altitude;
        track.summary.min_range_m = track.locked_samples == 1
                                        ? altitude
                                        : std::min(track.summary.min_range_m, altitude);
        track.summary.max_range_m = std::max(track.summary.max_range_m, altitude);
        track.summary.mean_range_m =
            track.altitude_sum_m / static_cast<double>(track.locked_samples);
      }
    }
    if (track.collision_column >= 0 && valid &&
        row[static_cast<size_t>(track.collision_column)] > 0.5) {
      if (summary_.collisions == 0) summary_.first_collision_t_s = motion.t_s;
      ++summary_.collisions;
    }
  }

  const VehicleSetup& setup_;
  size_t index_;
  const EnvironmentModel& environment_;
  VehicleModel model_;
  VehiclePlant plant_;
  ControlHook* control_ = nullptr;  // first vehicle only
  ActuatorCommands commands_;
  std::map<std::string, size_t> thruster_index_;
  std::map<std::string, size_t> fin_index_;
  std::optional<MissionController> mission_;
  double altitude_m_ = std::numeric_limits<double>::quiet_NaN();
  size_t next_command_ = 0;
  std::unique_ptr<CsvWriter> trajectory_;
  std::vector<double> actuator_values_;
  std::vector<SensorSlot> sensor_slot_;  // per setup.sensors entry
  std::vector<RenderedTrack> rendered_;
  std::vector<InternalTrack> internal_;
  std::map<uint64_t, v1::RenderResult> stuck_results_;
  v1::RenderResult scratch_result_;
  uint64_t frames_faulted_ = 0;  // frames failed on purpose by scheduled faults
  VehicleSummary summary_;
};

// The run's scene as the frame lanes upload it to any server that lacks it. The id
// is the content hash every server computes, so no server is asked for it.
std::shared_ptr<const SceneBundle> MakeSceneBundle(const RunSetup& setup) {
  const std::string error = ValidateSceneDescription(setup.scene);
  if (!error.empty()) throw std::runtime_error("scene: " + error);
  auto bundle = std::make_shared<SceneBundle>();
  bundle->scene_id = ComputeSceneId(setup.scene);
  bundle->chunks = ChunkSceneBundle(setup.scene, bundle->scene_id);
  return bundle;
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
  json["frames_failed_by_faults"] = summary.frames_failed_by_faults;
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
    if (v.has_mission) vj["mission_finished"] = v.mission_finished;
    vj["collisions"] = v.collisions;
    if (v.collisions > 0) vj["first_collision_t_s"] = v.first_collision_t_s;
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
                      const std::string& out_dir, size_t lanes) {
  RunOptions options;
  options.lanes = lanes;
  return RunMission(setup, connection, out_dir, options);
}

RunSummary RunMission(const RunSetup& setup, RenderConnection& connection,
                      const std::string& out_dir, const RunOptions& options) {
  const auto wall_start = std::chrono::steady_clock::now();
  const v1::Scenario& scenario = setup.scenario;
  RunSummary summary;
  summary.scenario_name = scenario.name();
  const std::shared_ptr<const SceneBundle> scene = MakeSceneBundle(setup);
  summary.scene_id = scene->scene_id;
  connection.WaitUntilReachable(std::chrono::milliseconds(5000));

  const double dt_s = scenario.step_s() > 0.0 ? scenario.step_s() : kDefaultStepS;
  const auto steps = static_cast<uint64_t>(std::llround(scenario.duration_s() / dt_s));
  const double duration_s = static_cast<double>(steps) * dt_s;
  summary.duration_s = duration_s;
  summary.step_s = dt_s;
  const double trajectory_period_s =
      scenario.trajectory_rate_hz() > 0.0 ? 1.0 / scenario.trajectory_rate_hz() : 0.0;

  std::filesystem::create_directories(out_dir);
  const EnvironmentModel environment = MakeEnvironmentModel(scenario.environment());
  std::vector<std::unique_ptr<VehicleRunner>> vehicles;
  for (size_t i = 0; i < setup.vehicles.size(); ++i) {
    vehicles.push_back(
        std::make_unique<VehicleRunner>(setup.vehicles[i], i, scenario, environment, out_dir,
                                        options));
  }
  if (options.control != nullptr && !vehicles.empty()) {
    ControlVehicleInfo info = vehicles.front()->ControlInfo();
    info.scenario = scenario.name();
    info.step_s = dt_s;
    info.duration_s = duration_s;
    info.stop = options.stop;
    options.control->Start(info);
  }
  FaultSchedule faults(scenario.faults(), FaultTargets(setup));
  std::vector<FaultTransition> transitions;

  Pacer pacer(scenario.pacing());
  summary.pacing = pacer.real_time() ? "real_time x" + FormatDouble(pacer.speedup()) : "offline";
  FrameStreamOptions stream_options;
  // Offline, the dynamics wait for room in the window; in real time they never wait,
  // and a frame beyond a generous window fails rather than stalling the clock.
  stream_options.block_when_full = !pacer.real_time();
  stream_options.window = pacer.real_time() ? 1024 : 64;
  // Camera frames are megabytes each: keep fewer in flight.
  for (const VehicleSetup& v : setup.vehicles) {
    for (const v1::SensorConfig& sensor : v.sensors) {
      if (sensor.has_camera()) stream_options.window = pacer.real_time() ? 32 : 8;
    }
  }
  stream_options.scene = scene;
  stream_options.lanes = options.lanes;
  FrameStream stream(connection, stream_options);
  const bool wait_for_rays = !pacer.real_time();

  uint64_t sequence = 0;
  double next_trajectory_s = 0.0;
  for (uint64_t step = 0; step <= steps; ++step) {
    // Rounded to the nanosecond so that logs read 29.99, not 29.990000000000002.
    const double t_s = std::round(static_cast<double>(step) * dt_s * 1e9) / 1e9;
    pacer.WaitUntil(t_s);
    if (options.stop != nullptr && options.stop->load(std::memory_order_relaxed)) {
      stream.Abort();
      throw RunInterrupted();
    }
    if (!faults.empty()) {
      faults.Step(t_s, &transitions);
      for (const FaultTransition& transition : transitions) {
        const ResolvedFault& fault = faults.faults()[transition.fault_index];
        summary.faults.push_back(
            {t_s,
             fault.kind == FaultKind::kRenderServerLoss ? std::string()
                                                        : setup.vehicles[fault.vehicle_index].name,
             fault.description, transition.started});
      }
      if (!transitions.empty()) {
        for (size_t i = 0; i < vehicles.size(); ++i) vehicles[i]->ApplyFaults(faults, t_s);
      }
    }
    const bool server_down = !faults.empty() && faults.RenderServerLost(t_s);
    const bool write_trajectory = t_s + kTimeEpsilonS >= next_trajectory_s;
    if (write_trajectory) next_trajectory_s += trajectory_period_s;
    for (auto& vehicle : vehicles) {
      vehicle->RequestDueFrames(t_s, duration_s, summary.scene_id, server_down, &sequence,
                                &stream);
      vehicle->DrainFrames(&stream, pacer, /*wait=*/false, wait_for_rays, &summary);
      if (options.control != nullptr && vehicle == vehicles.front()) {
        options.control->BeforeCommands(t_s, step);
        pacer.Postpone(options.control->TakePausedWall());
      }
      vehicle->UpdateCommands(t_s, dt_s);
      if (options.control != nullptr && vehicle != vehicles.front()) {
        options.control->OnFleetState(vehicle->name(), t_s, vehicle->state());
      }
      if (write_trajectory) vehicle->WriteTrajectoryRow(t_s);
    }
    if (step == steps) break;
    for (auto& vehicle : vehicles) vehicle->Step(dt_s);
    ++summary.steps;
  }
  for (auto& vehicle : vehicles) {
    vehicle->DrainFrames(&stream, pacer, /*wait=*/true, wait_for_rays, &summary);
  }
  summary.frames_requested = sequence;
  for (const auto& vehicle : vehicles) summary.frames_failed_by_faults += vehicle->frames_faulted();
  summary.stream_reconnects = stream.reconnects();
  summary.frames_resent = stream.resent();
  summary.scene_uploads = stream.uploads();
  for (auto& vehicle : vehicles) summary.vehicles.push_back(vehicle->Finish());
  if (options.control != nullptr) options.control->Finish(duration_s);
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
  // Protobuf prints map entries in hash order, which differs from run to run: parse
  // into nlohmann::json, whose objects sort their keys, so the echo is the same bytes.
  json["scenario"] = nlohmann::json::parse(scenario_json);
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
