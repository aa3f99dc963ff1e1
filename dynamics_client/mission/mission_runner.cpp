#include "dynamics_client/mission/mission_runner.h"

#include <chrono>
#include <filesystem>
#include <memory>
#include <optional>
#include <vector>

#include "dynamics_client/control/control_hook.h"
#include "dynamics_client/environment/environment_model.h"
#include "dynamics_client/mission/fault_schedule.h"
#include "dynamics_client/mission/geo_inputs.h"
#include "dynamics_client/mission/pacer.h"
#include "dynamics_client/mission/run_clock.h"
#include "dynamics_client/mission/vehicle_runner.h"
#include "dynamics_client/transport/frame_stream.h"
#include "dynamics_client/transport/scene_calls.h"
#include "proto/geodesy.h"
#include "proto/number_text.h"
#include "proto/scene_upload.h"

namespace bathyray {
namespace {

using Fleet = std::vector<std::unique_ptr<VehicleRunner>>;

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

FrameStreamOptions MakeStreamOptions(const RunSetup& setup, const Pacer& pacer,
                                     std::shared_ptr<const SceneBundle> scene, size_t lanes) {
  FrameStreamOptions options;
  // Offline, the dynamics wait for room in the window; in real time they never wait,
  // and a frame beyond a generous window fails rather than stalling the clock.
  options.block_when_full = !pacer.real_time();
  options.window = pacer.real_time() ? 1024 : 64;
  // Camera frames are megabytes each: keep fewer in flight.
  for (const VehicleSetup& v : setup.vehicles) {
    for (const v1::SensorConfig& sensor : v.sensors) {
      if (sensor.has_camera()) options.window = pacer.real_time() ? 32 : 8;
    }
  }
  options.scene = std::move(scene);
  options.lanes = lanes;
  return options;
}

// W of the run's scene when it is georeferenced, as the server reads it (only the
// server knows a raster's CRS and the default geo_origin): for a terrain GDAL reads, the
// bundle is uploaded once before the run (the lanes then find the scene loaded) and the
// frame is built from SceneInfo's geo_origin. Other scenes ask the server nothing, so
// their runs stay as they were.
std::optional<SceneGeo> SceneGeoFrame(const RunSetup& setup, const SceneBundle& scene,
                                      RenderConnection& connection, RunSummary* summary) {
  if (!ReadsTerrainWithGdal(setup.scene.terrain())) return std::nullopt;
  v1::SceneInfo info;
  const grpc::Status status = UploadSceneBundle(connection, scene.chunks, &info);
  if (!status.ok()) {
    throw std::runtime_error("scene " + setup.scenario.scene_file() + ": UploadScene failed (" +
                             std::to_string(static_cast<int>(status.error_code())) + "): " +
                             status.error_message());
  }
  if (info.crs_wkt().empty() || !info.has_geo_origin()) return std::nullopt;
  if (summary != nullptr) {
    summary->crs_wkt = info.crs_wkt();
    summary->geo_origin_lat_deg = info.geo_origin().lat_deg();
    summary->geo_origin_lon_deg = info.geo_origin().lon_deg();
  }
  return SceneGeo{LocalTangentFrame(info.geo_origin()),
                  Eigen::Vector2d(info.bounds_min_ned_m().x(), info.bounds_min_ned_m().y()),
                  Eigen::Vector2d(info.bounds_max_ned_m().x(), info.bounds_max_ned_m().y())};
}

Fleet MakeFleet(const RunSetup& setup, const EnvironmentModel& environment,
                const std::string& out_dir, const RunOptions& options,
                const LocalTangentFrame* geo_frame) {
  Fleet vehicles;
  for (size_t i = 0; i < setup.vehicles.size(); ++i) {
    vehicles.push_back(std::make_unique<VehicleRunner>(setup.vehicles[i], i, setup.scenario,
                                                       environment, out_dir, options, geo_frame));
  }
  return vehicles;
}

void StartControl(const RunOptions& options, const v1::Scenario& scenario,
                  const RunClock& clock, const Fleet& vehicles) {
  if (options.control == nullptr || vehicles.empty()) return;
  ControlVehicleInfo info = vehicles.front()->ControlInfo();
  info.scenario = scenario.name();
  info.step_s = clock.step_s;
  info.duration_s = clock.duration_s;
  info.stop = options.stop;
  options.control->Start(info);
}

// The step loop of a run, over vehicles, schedule, pacer and stream set up by
// RunMission. Per step: faults, then per vehicle its frames, the control port's turn,
// its commands and its trajectory row; then every plant steps.
class StepLoop {
 public:
  StepLoop(const RunSetup& setup, const RunOptions& options, const RunClock& clock,
           const Fleet& vehicles, FaultSchedule& faults, Pacer& pacer, FrameStream& stream,
           RunSummary& summary)
      : setup_(setup),
        options_(options),
        clock_(clock),
        vehicles_(vehicles),
        faults_(faults),
        pacer_(pacer),
        stream_(stream),
        summary_(summary),
        wait_for_rays_(!pacer.real_time()),
        trajectory_period_s_(setup.scenario.trajectory_rate_hz() > 0.0
                                 ? 1.0 / setup.scenario.trajectory_rate_hz()
                                 : 0.0) {}

  // Flies steps 0 to clock.steps (the last one without a plant step). Throws
  // RunInterrupted once options.stop is set.
  void Fly() {
    for (uint64_t step = 0; step <= clock_.steps; ++step) {
      const double t_s = StepTime(clock_, step);
      pacer_.WaitUntil(t_s);
      if (options_.stop != nullptr && options_.stop->load(std::memory_order_relaxed)) {
        stream_.Abort();
        throw RunInterrupted();
      }
      if (!faults_.empty()) StepFaults(t_s);
      const bool server_down = !faults_.empty() && faults_.RenderServerLost(t_s);
      const bool write_trajectory = t_s + kTimeEpsilonS >= next_trajectory_s_;
      if (write_trajectory) next_trajectory_s_ += trajectory_period_s_;
      for (const auto& vehicle : vehicles_) {
        PrepareStep(*vehicle, step, t_s, server_down, write_trajectory);
      }
      if (step == clock_.steps) break;
      for (const auto& vehicle : vehicles_) vehicle->Step(clock_.step_s);
      ++summary_.steps;
    }
  }

  // Waits for every frame still in flight and totals the run's frames.
  void Finish() {
    for (const auto& vehicle : vehicles_) {
      vehicle->DrainFrames(&stream_, pacer_, /*wait=*/true, wait_for_rays_, &summary_);
    }
    summary_.frames_requested = sequence_;
    for (const auto& vehicle : vehicles_) {
      summary_.frames_failed_by_faults += vehicle->frames_faulted();
    }
    summary_.stream_reconnects = stream_.reconnects();
    summary_.frames_resent = stream_.resent();
    summary_.scene_uploads = stream_.uploads();
  }

 private:
  // Steps the schedule to t_s, records what started or ended and, when anything did,
  // applies the schedule to every vehicle.
  void StepFaults(double t_s) {
    faults_.Step(t_s, &transitions_);
    for (const FaultTransition& transition : transitions_) {
      const ResolvedFault& fault = faults_.faults()[transition.fault_index];
      summary_.faults.push_back(
          {t_s,
           fault.kind == FaultKind::kRenderServerLoss ? std::string()
                                                      : setup_.vehicles[fault.vehicle_index].name,
           fault.description, transition.started});
    }
    if (!transitions_.empty()) {
      for (const auto& vehicle : vehicles_) vehicle->ApplyFaults(faults_, t_s);
    }
  }

  // One vehicle at t_s up to its plant step: frames due requested, results in written,
  // the control port's turn (it drives the first vehicle and watches the others), the
  // commands and, when due, the trajectory row.
  void PrepareStep(VehicleRunner& vehicle, uint64_t step, double t_s, bool server_down,
                   bool write_trajectory) {
    vehicle.RequestDueFrames(t_s, clock_.duration_s, summary_.scene_id, server_down,
                             &sequence_, &stream_);
    vehicle.DrainFrames(&stream_, pacer_, /*wait=*/options_.wait_for_frames, wait_for_rays_,
                        &summary_);
    const bool controlled = &vehicle == vehicles_.front().get();
    if (options_.control != nullptr && controlled) {
      options_.control->BeforeCommands(t_s, step);
      pacer_.Postpone(options_.control->TakePausedWall());
    }
    vehicle.UpdateCommands(t_s, clock_.step_s);
    if (options_.control != nullptr && !controlled) {
      options_.control->OnFleetState(vehicle.name(), t_s, vehicle.state());
    }
    if (write_trajectory) vehicle.WriteTrajectoryRow(t_s);
  }

  const RunSetup& setup_;
  const RunOptions& options_;
  const RunClock& clock_;
  const Fleet& vehicles_;
  FaultSchedule& faults_;
  Pacer& pacer_;
  FrameStream& stream_;
  RunSummary& summary_;
  const bool wait_for_rays_;
  const double trajectory_period_s_;
  std::vector<FaultTransition> transitions_;
  uint64_t sequence_ = 0;  // the next request's
  double next_trajectory_s_ = 0.0;
};

}  // namespace

RunSummary RunMission(const RunSetup& setup, RenderConnection& connection,
                      const std::string& out_dir, size_t lanes) {
  RunOptions options;
  options.lanes = lanes;
  return RunMission(setup, connection, out_dir, options);
}

void ResolveRunGeoInputs(RunSetup* setup, RenderConnection& connection) {
  if (!HasGeoInputs(*setup)) return;
  const std::shared_ptr<const SceneBundle> scene = MakeSceneBundle(*setup);
  connection.WaitUntilReachable(std::chrono::milliseconds(5000));
  ResolveGeoInputs(SceneGeoFrame(*setup, *scene, connection, nullptr), setup->scenario.name(), setup);
}

RunSummary RunMission(const RunSetup& given, RenderConnection& connection,
                      const std::string& out_dir, const RunOptions& options) {
  const auto wall_start = std::chrono::steady_clock::now();
  RunSummary summary;
  summary.scenario_name = given.scenario.name();
  const std::shared_ptr<const SceneBundle> scene = MakeSceneBundle(given);
  summary.scene_id = scene->scene_id;
  connection.WaitUntilReachable(std::chrono::milliseconds(5000));
  const std::optional<SceneGeo> scene_geo = SceneGeoFrame(given, *scene, connection, &summary);
  const LocalTangentFrame* geo_frame = scene_geo ? &scene_geo->frame : nullptr;
  // Lat/lon inputs the caller left unresolved: on a copy (the scene is the same).
  std::optional<RunSetup> resolved;
  if (HasGeoInputs(given)) {
    resolved = given;
    ResolveGeoInputs(scene_geo, given.scenario.name(), &*resolved);
  }
  const RunSetup& setup = resolved ? *resolved : given;
  const v1::Scenario& scenario = setup.scenario;

  const RunClock clock = MakeRunClock(scenario);
  summary.duration_s = clock.duration_s;
  summary.step_s = clock.step_s;

  std::filesystem::create_directories(out_dir);
  const EnvironmentModel environment = MakeEnvironmentModel(scenario.environment());
  const Fleet vehicles =
      MakeFleet(setup, environment, out_dir, options, geo_frame);
  StartControl(options, scenario, clock, vehicles);
  FaultSchedule faults(scenario.faults(), FaultTargets(setup));

  Pacer pacer(scenario.pacing());
  summary.pacing = pacer.real_time() ? "real_time x" + ExactNumber(pacer.speedup()) : "offline";
  FrameStream stream(connection, MakeStreamOptions(setup, pacer, scene, options.lanes));

  StepLoop loop(setup, options, clock, vehicles, faults, pacer, stream, summary);
  loop.Fly();
  loop.Finish();
  for (const auto& vehicle : vehicles) summary.vehicles.push_back(vehicle->Finish());
  if (options.control != nullptr) options.control->Finish(clock.duration_s);
  summary.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return summary;
}

}  // namespace bathyray
