// ConsoleModel keeps the interfaces' live values and states, queues updates and drives the
// pieces that own one concept each: console_description (fields from the vehicle),
// console_commands (the operator's commands), console_history (what a late browser gets),
// console_log (the black box CSV), console_coverage and console_camera (sensor views).
#include "dynamics_client/ui/console_model.h"

#include <google/protobuf/util/json_util.h>

#include <algorithm>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <initializer_list>
#include <map>
#include <mutex>
#include <utility>

#include "bathyray/v1/console.pb.h"
#include "dynamics_client/control/control_messages.h"
#include "dynamics_client/mission/fault_schedule.h"
#include "dynamics_client/mission/operating_area.h"
#include "dynamics_client/output/side_scan_waterfall.h"
#include "dynamics_client/ui/console_camera.h"
#include "dynamics_client/ui/console_commands.h"
#include "dynamics_client/ui/console_coverage.h"
#include "dynamics_client/ui/console_description.h"
#include "dynamics_client/ui/console_history.h"
#include "dynamics_client/ui/console_log.h"

namespace bathyray {
namespace {

using Clock = std::chrono::steady_clock;

// Data is stale after this many periods, and at least kStaleMinS of simulation time (in
// real time, rendered readings such as the DVL's arrive a few steps late).
constexpr double kStalePeriods = 3.0;
constexpr double kStaleMinS = 1.0;
constexpr double kStateLogHoldoffS = 5.0;

double WallUnixS() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

std::string ToJson(const google::protobuf::Message& message) {
  google::protobuf::util::JsonPrintOptions options;
  options.preserve_proto_field_names = true;
  std::string json;
  (void)google::protobuf::util::MessageToJsonString(message, &json, options);
  return json;
}

const char* StateName(v1::InterfaceState state) {
  switch (state) {
    case v1::INTERFACE_STATE_OK: return "ok";
    case v1::INTERFACE_STATE_WARNING: return "warning";
    case v1::INTERFACE_STATE_ERROR: return "error";
    default: return "off";
  }
}

// Replaces the interface's values (t_s, valid and the values in field order).
void SetValues(double t_s, bool valid, std::initializer_list<double> values, v1::FieldValues* out) {
  out->set_t_s(t_s);
  out->set_valid(valid);
  out->clear_values();
  for (double v : values) out->add_values(v);
}

}  // namespace

struct ConsoleModel::Impl {
  Impl(const RunSetup& run, ConsoleModelOptions opts)
      : options(std::move(opts)),
        setup(run),
        faults(run.scenario.faults(), FaultTargets(run)),
        history(options.history_states, options.history_waterfall_rows) {}

  ConsoleModelOptions options;
  RunSetup setup;
  BathymetryMap map;
  FaultSchedule faults;

  mutable std::mutex mu;
  std::condition_variable cv;

  v1::ConsoleDescription description;
  bool started = false;
  bool finished = false;
  const std::atomic<bool>* stop = nullptr;

  // One per interface of the description, in its order.
  struct Slot {
    v1::ConsoleInterface* info = nullptr;  // into description.interfaces
    v1::FieldValues values;
    v1::InterfaceState state = v1::INTERFACE_STATE_OFF;
    std::string detail;
    double last_t_s = -1.0;
    double period_s = 0.0;
    bool rendered = false;
    bool internal = false;
    uint64_t frames = 0, late = 0, failed = 0;
    v1::InterfaceState logged_state = v1::INTERFACE_STATE_OFF;
    double logged_t_s = -1e9;
    LiveWaterfallRows waterfall_levels;
    v1::WaterfallRows pending_rows;  // not yet queued
    SwathCoverage coverage;
    Clock::time_point last_camera_wall{};
  };
  std::vector<Slot> slots;
  std::map<std::string, size_t> slot_index;
  size_t navigation = 0, thrusters = 0, fins = 0, mission = 0, faults_slot = 0;

  // The run's other vehicles: watched only.
  struct FleetSlot {
    std::string name;
    v1::TrueState truth;
    bool have_truth = false;
    double next_track_s = 0.0;
  };
  std::vector<FleetSlot> fleet;

  // Live.
  double t_s = 0.0;
  v1::TrueState truth;
  bool have_truth = false;
  double distance_m = 0.0;
  double coverage_m2 = 0.0;
  double next_track_s = 0.0;
  bool area_broken = false;
  std::string area_which;   // the areas broken now (BreaksOperatingAreas), reused
  std::string area_detail;  // "outside the operating areas: NAMES", set on a change
  std::vector<FaultTransition> transitions;
  bool faults_counted = false;  // faults_active/detail are recounted at each transition
  int faults_active = 0;
  std::string faults_detail;

  ConsoleCommands commands;
  Clock::duration paused_wall{};  // run thread

  // Queued (sent and kept by TakeUpdates).
  std::vector<v1::ConsoleUpdate> pending;
  bool description_dirty = false;
  Clock::time_point next_state_wall{};
  ConsoleHistory history;
  ConsoleLogFile log_file;

  // --- mu held below ---

  Slot& AddSlot(const std::string& name, const std::string& kind, const std::string& type,
                double rate_hz) {
    v1::ConsoleInterface* info = description.add_interfaces();
    info->set_name(name);
    info->set_kind(kind);
    info->set_sensor_type(type);
    info->set_rate_hz(rate_hz);
    slot_index[name] = slots.size();
    history.AddInterface(name);
    Slot& slot = slots.emplace_back();
    slot.info = info;  // RepeatedPtrField elements never move
    slot.values.set_interface(name);
    slot.period_s = rate_hz > 0.0 ? 1.0 / rate_hz : 0.0;
    return slot;
  }

  Slot* FindSlot(const std::string& name) {
    const auto it = slot_index.find(name);
    return it == slot_index.end() ? nullptr : &slots[it->second];
  }

  void Log(const std::string& kind, const std::string& message, uint32_t comment_on = 0) {
    v1::ConsoleUpdate update;
    v1::LogEntry* entry = update.mutable_log();
    entry->set_id(static_cast<uint32_t>(LogSize() + 1));
    entry->set_t_s(t_s);
    entry->set_wall_unix_s(WallUnixS());
    entry->set_kind(kind);
    entry->set_message(message);
    entry->set_comment_on(comment_on);
    log_file.Append(*entry);
    pending.push_back(std::move(update));
  }

  // Entries kept and queued.
  size_t LogSize() const {
    return history.log().size() +
           static_cast<size_t>(std::count_if(pending.begin(), pending.end(),
                                             [](const v1::ConsoleUpdate& u) { return u.has_log(); }));
  }

  // Sets an interface's state; logs changes into or out of WARNING/ERROR.
  // No allocation when nothing changed (it runs every step).
  void SetState(Slot& slot, v1::InterfaceState state, std::string_view detail) {
    slot.state = state;
    if (slot.detail != detail) slot.detail.assign(detail);
    if (state == slot.logged_state || state == v1::INTERFACE_STATE_OFF) return;
    const bool noteworthy = state != v1::INTERFACE_STATE_OK ||
                            slot.logged_state != v1::INTERFACE_STATE_OFF;
    if (!noteworthy) {
      slot.logged_state = state;
      return;
    }
    if (t_s - slot.logged_t_s < kStateLogHoldoffS && state != v1::INTERFACE_STATE_ERROR) return;
    slot.logged_state = state;
    slot.logged_t_s = t_s;
    Log("event", slot.info->name() + ": " + StateName(state) +
                     (detail.empty() ? std::string() : ": " + std::string(detail)));
  }

  // A track point of `vehicle` ("" = the commanded one) every track_period_s.
  void MaybeTrackPoint(const v1::TrueState& at, const std::string& vehicle, double* next_s) {
    if (at.t_s() + 1e-9 < *next_s) return;
    *next_s = at.t_s() + options.track_period_s;
    v1::ConsoleUpdate update;
    v1::TrackPoint* point = update.mutable_track();
    point->set_t_s(at.t_s());
    point->set_north_m(at.x_m());
    point->set_east_m(at.y_m());
    point->set_depth_m(at.z_m());
    point->set_vehicle(vehicle);
    pending.push_back(std::move(update));
  }

  void BumpDescription() {
    description.set_version(description.version() + 1);
    description_dirty = true;
  }

  v1::ConsoleState BuildState() {
    v1::ConsoleState state;
    state.set_t_s(t_s);
    state.set_paused(commands.paused());
    state.set_finished(finished);
    state.set_driver(commands.driver(options.control_port));
    if (have_truth) *state.mutable_state() = truth;
    for (Slot& slot : slots) {
      if (slot.internal && slot.state != v1::INTERFACE_STATE_OFF && slot.period_s > 0.0 &&
          t_s - slot.last_t_s > std::max(kStaleMinS, kStalePeriods * slot.period_s) + 1e-9 &&
          !finished) {
        char detail[64];
        std::snprintf(detail, sizeof(detail), "no reading for %.2f s", t_s - slot.last_t_s);
        SetState(slot, v1::INTERFACE_STATE_WARNING, detail);
      }
      if (slot.values.values_size() > 0) *state.add_values() = slot.values;
      v1::InterfaceStatus* status = state.add_interfaces();
      status->set_name(slot.info->name());
      status->set_state(slot.state);
      status->set_detail(slot.detail);
    }
    for (const FleetSlot& other : fleet) {
      if (!other.have_truth) continue;
      v1::FleetVehicle* vehicle = state.add_fleet();
      vehicle->set_name(other.name);
      *vehicle->mutable_state() = other.truth;
    }
    state.set_last_command_id(commands.applied_command_id());
    state.set_coverage_m2(coverage_m2);
    state.set_distance_m(distance_m);
    return state;
  }

  void MissionValues() {
    Slot& slot = slots[mission];
    SetValues(t_s, true,
              {distance_m, coverage_m2, std::max(0.0, description.vehicle().duration_s() - t_s)},
              &slot.values);
    v1::InterfaceState state = v1::INTERFACE_STATE_OK;
    std::string_view detail = finished ? "finished" : "mission";
    if (commands.aborted()) {
      state = v1::INTERFACE_STATE_ERROR;
      detail = "aborted: failsafe";
    } else if (area_broken) {
      state = v1::INTERFACE_STATE_ERROR;
      detail = area_detail;  // "outside the operating areas: NAMES"
    } else if (commands.paused()) {
      state = v1::INTERFACE_STATE_WARNING;
      detail = "paused";
    } else if (commands.operator_driving()) {
      state = v1::INTERFACE_STATE_WARNING;
      detail = "operator driving";
    } else if (options.control_port && !finished) {
      detail = "control port";
    }
    SetState(slot, state, detail);
  }

  // Run thread: swath edges of one side-scan ping.
  void AddCoverage(Slot& slot, double ping_t_s, const v1::SideScanResult& ping) {
    if (!have_truth) return;
    v1::ConsoleUpdate update;
    if (!slot.coverage.AddPing(ping_t_s, slot.period_s, ping, truth, map, &coverage_m2,
                               update.mutable_coverage())) {
      return;
    }
    pending.push_back(std::move(update));
  }

  // Run thread: one waterfall row (output/side_scan_waterfall.h).
  void AddWaterfallRow(Slot& slot, double ping_t_s, const v1::SideScanResult& ping) {
    const std::span<const uint8_t> row = slot.waterfall_levels.AddPing(
        {ping.port().data(), static_cast<size_t>(ping.port_size())},
        {ping.starboard().data(), static_cast<size_t>(ping.starboard_size())},
        options.waterfall_samples);
    if (row.empty()) return;
    const int width = static_cast<int>(row.size() / 2);
    if (slot.pending_rows.samples() != 0 && slot.pending_rows.samples() != static_cast<uint32_t>(width)) {
      FlushWaterfall(slot);
    }
    slot.pending_rows.set_sensor(slot.info->name());
    slot.pending_rows.set_samples(static_cast<uint32_t>(width));
    slot.pending_rows.add_t_s(ping_t_s);
    slot.pending_rows.mutable_rows()->append(reinterpret_cast<const char*>(row.data()), row.size());
  }

  void FlushWaterfall(Slot& slot) {
    if (slot.pending_rows.t_s_size() == 0) return;
    v1::ConsoleUpdate update;
    *update.mutable_waterfall() = std::move(slot.pending_rows);
    slot.pending_rows.Clear();
    pending.push_back(std::move(update));
  }

  // Run thread: the step's true state into navigation, track and distance.
  void NavigationValues(double step_t_s, const VehicleState& state) {
    const double last_north = truth.x_m(), last_east = truth.y_m(), last_down = truth.z_m();
    FillTrueState(step_t_s, state, &truth);
    if (have_truth) {
      distance_m += std::sqrt((truth.x_m() - last_north) * (truth.x_m() - last_north) +
                              (truth.y_m() - last_east) * (truth.y_m() - last_east) +
                              (truth.z_m() - last_down) * (truth.z_m() - last_down));
    }
    have_truth = true;
    Slot& nav = slots[navigation];
    SetValues(step_t_s, true,
              {truth.x_m(), truth.y_m(), truth.z_m(), truth.roll_rad(), truth.pitch_rad(),
               truth.yaw_rad()},
              &nav.values);
    for (double v : truth.nu_b()) nav.values.add_values(v);
    nav.last_t_s = step_t_s;
    SetState(nav, v1::INTERFACE_STATE_OK, "");
    MaybeTrackPoint(truth, "", &next_track_s);
  }

  // Run thread: the commands applied, per actuator kind.
  void ActuatorValues(double step_t_s, const ConsoleCommands::Step& step,
                      const ActuatorCommands& applied) {
    const bool operator_driving = step.drive != ConsoleCommands::Drive::kMission;
    for (auto [index, values] : {std::pair{thrusters, &applied.thruster},
                                 std::pair{fins, &applied.fin_angle_rad}}) {
      Slot& slot = slots[index];
      slot.values.set_t_s(step_t_s);
      slot.values.set_valid(true);
      slot.values.clear_values();
      for (double v : *values) slot.values.add_values(v);
      slot.last_t_s = step_t_s;
      SetState(slot,
               step.aborted ? v1::INTERFACE_STATE_ERROR
               : operator_driving ? v1::INTERFACE_STATE_WARNING
                                  : v1::INTERFACE_STATE_OK,
               step.aborted ? "failsafe" : operator_driving ? "operator driving" : "");
    }
  }

  // Run thread: logs leaving and re-entering the operating areas.
  void CheckOperatingAreas() {
    const bool broken =
        BreaksOperatingAreas(setup.scenario.areas(), truth.x_m(), truth.y_m(), &area_which);
    if (broken != area_broken) {
      area_detail = "outside the operating areas: " + area_which;
      Log("event", broken ? "vehicle " + area_detail : "vehicle back inside the operating areas");
    }
    area_broken = broken;
  }

  // Run thread: faults of this vehicle (and render server loss) into the faults interface.
  void FaultValues(double step_t_s) {
    if (!faults.empty()) {
      faults.Step(step_t_s, &transitions);
      for (const FaultTransition& transition : transitions) {
        const ResolvedFault& fault = faults.faults()[transition.fault_index];
        Log("event", std::string(transition.started ? "fault started: " : "fault ended: ") +
                         fault.description);
      }
    }
    if (!transitions.empty() || !faults_counted) {
      faults_counted = true;
      faults_active = 0;
      faults_detail.clear();
      for (size_t i = 0; i < faults.faults().size(); ++i) {
        const ResolvedFault& fault = faults.faults()[i];
        if ((fault.kind == FaultKind::kRenderServerLoss || fault.vehicle_index == 0) &&
            faults.IsActive(i, step_t_s)) {
          ++faults_active;
          if (!faults_detail.empty()) faults_detail += "; ";
          faults_detail += fault.description;
        }
      }
    }
    Slot& slot = slots[faults_slot];
    SetValues(step_t_s, true, {static_cast<double>(faults_active)}, &slot.values);
    SetState(slot, faults_active > 0 ? v1::INTERFACE_STATE_ERROR : v1::INTERFACE_STATE_OK,
             faults_detail);
  }

  // TakeUpdates: a state every 1/state_rate_hz of wall time (or at once after a command).
  void MaybeQueueState() {
    const Clock::time_point now = Clock::now();
    if (!started || now < next_state_wall) return;
    next_state_wall = now + std::chrono::duration_cast<Clock::duration>(
                                std::chrono::duration<double>(1.0 / options.state_rate_hz));
    v1::ConsoleUpdate update;
    *update.mutable_state() = BuildState();
    pending.push_back(std::move(update));
  }
};

ConsoleModel::ConsoleModel(const RunSetup& setup, BathymetryMap map, ConsoleModelOptions options)
    : impl_(std::make_unique<Impl>(setup, options)) {
  Impl& d = *impl_;
  bathymetry_png_ = BathymetryPng(map);
  DescribeMap(map, setup.scenario, d.description.mutable_map());
  d.map = std::move(map);
  d.description.set_control_port(options.control_port);
  for (size_t i = 1; i < setup.vehicles.size(); ++i) {
    d.description.add_fleet(setup.vehicles[i].name);
    d.fleet.push_back({setup.vehicles[i].name, {}, false, 0.0});
  }
  const v1::Pacing& pacing = setup.scenario.pacing();
  d.description.set_speedup(pacing.speedup() > 0.0 ? pacing.speedup() : 1.0);
  if (!options.log_csv_path.empty()) d.log_file = ConsoleLogFile(options.log_csv_path);
}

ConsoleModel::~ConsoleModel() = default;

void ConsoleModel::Start(const ControlVehicleInfo& info) {
  Impl& d = *impl_;
  std::lock_guard lock(d.mu);
  d.stop = info.stop;
  FillHello(info, d.description.mutable_vehicle());
  d.description.mutable_vehicle()->set_mode(d.setup.scenario.pacing().mode() == v1::Pacing::REAL_TIME
                                                ? "real-time"
                                                : "offline");
  d.description.clear_interfaces();
  d.slots.clear();
  d.history.ClearInterfaces();
  d.slots.reserve(info.sensors.size() + 5);
  AddNavigationFields(d.AddSlot("navigation", "navigation", "", 1.0 / info.step_s).info);
  d.navigation = 0;
  const VehicleSetup& vehicle = d.setup.vehicles.front();
  for (const std::string& name : info.sensors) {
    const auto config = std::find_if(vehicle.sensors.begin(), vehicle.sensors.end(),
                                     [&](const v1::SensorConfig& c) { return c.name() == name; });
    const bool known = config != vehicle.sensors.end();
    const bool rendered = known && IsRenderedSensor(*config);
    Impl::Slot& slot = d.AddSlot(name, rendered ? "rendered_sensor" : "internal_sensor",
                                 known ? SensorTypeName(*config) : std::string(),
                                 known ? config->rate_hz() : 0.0);
    slot.rendered = rendered;
    slot.internal = !rendered;
    if (rendered) AddRenderedSensorFields(slot.info);
  }
  AddThrusterFields(*info.model, d.AddSlot("thrusters", "thrusters", "", 1.0 / info.step_s).info);
  d.thrusters = d.slots.size() - 1;
  AddFinFields(*info.model, d.AddSlot("fins", "fins", "", 1.0 / info.step_s).info);
  d.fins = d.slots.size() - 1;
  AddMissionFields(d.AddSlot("mission", "mission", "", 0.0).info);
  d.mission = d.slots.size() - 1;
  AddFaultFields(d.AddSlot("faults", "faults", "", 0.0).info);
  d.faults_slot = d.slots.size() - 1;
  const std::string no_path =
      DescribePlannedPath(vehicle, info, d.description.mutable_map());
  if (!no_path.empty()) d.Log("event", "planned path unavailable: " + no_path);
  d.commands.Start(*info.model, info.water_density_kgpm3);
  d.started = true;
  d.BumpDescription();
  d.Log("event", "run started: " + info.scenario + ", vehicle " + info.vehicle + ", " +
                     std::to_string(info.duration_s) + " s");
}

void ConsoleModel::OnReading(const std::string& sensor, std::string_view csv_header,
                             std::span<const double> row, bool valid) {
  Impl& d = *impl_;
  std::lock_guard lock(d.mu);
  Impl::Slot* slot = d.FindSlot(sensor);
  if (slot == nullptr) return;
  if (slot->info->fields_size() == 0) {
    AddReadingFields(csv_header, slot->info);
    d.BumpDescription();
  }
  const double reading_t_s = row.empty() ? d.t_s : row[0];
  slot->last_t_s = reading_t_s;
  slot->values.set_t_s(reading_t_s);
  slot->values.set_valid(valid);
  slot->values.clear_values();
  for (size_t i = 2; i < row.size(); ++i) slot->values.add_values(row[i]);
  d.SetState(*slot, valid ? v1::INTERFACE_STATE_OK : v1::INTERFACE_STATE_WARNING,
             valid ? "" : "invalid reading");
}

void ConsoleModel::OnFrame(const std::string& sensor, double t_s, uint64_t /*sequence*/, bool late,
                           const v1::RenderResult& result) {
  Impl& d = *impl_;
  {
    std::lock_guard lock(d.mu);
    Impl::Slot* slot = d.FindSlot(sensor);
    if (slot == nullptr) return;
    ++slot->frames;
    if (late) ++slot->late;
    const bool ok = result.status_code() == 0;
    if (!ok) ++slot->failed;
    slot->last_t_s = t_s;
    SetValues(t_s, ok,
              {static_cast<double>(slot->frames), static_cast<double>(slot->late),
               static_cast<double>(slot->failed)},
              &slot->values);
    if (!ok) {
      d.SetState(*slot, v1::INTERFACE_STATE_ERROR,
                 "frame failed (" + std::to_string(result.status_code()) + "): " +
                     result.status_message());
      return;
    }
    d.SetState(*slot, late ? v1::INTERFACE_STATE_WARNING : v1::INTERFACE_STATE_OK,
               late ? "late frame" : "");
    if (result.has_side_scan()) {
      d.AddWaterfallRow(*slot, t_s, result.side_scan());
      d.AddCoverage(*slot, t_s, result.side_scan());
      return;
    }
    if (!result.has_camera()) return;
    const Clock::time_point now = Clock::now();
    if (now - slot->last_camera_wall <
        std::chrono::duration<double>(d.options.camera_period_wall_s)) {
      return;
    }
    slot->last_camera_wall = now;
  }
  CameraPreview preview = MakeCameraPreview(result.camera(), d.options.camera_max_width_px);
  if (preview.jpeg.empty()) return;
  std::lock_guard lock(d.mu);
  v1::ConsoleUpdate update;
  v1::CameraImage* image = update.mutable_camera();
  image->set_sensor(sensor);
  image->set_t_s(t_s);
  image->set_width_px(preview.width_px);
  image->set_height_px(preview.height_px);
  image->set_jpeg(std::move(preview.jpeg));
  // Only the newest frame of a camera waits to be sent.
  std::erase_if(d.pending, [&](const v1::ConsoleUpdate& u) {
    return u.has_camera() && u.camera().sensor() == sensor;
  });
  d.pending.push_back(std::move(update));
}

void ConsoleModel::BeforeCommands(double t_s, uint64_t /*step*/) {
  Impl& d = *impl_;
  std::unique_lock lock(d.mu);
  d.t_s = t_s;
  if (!d.commands.paused()) return;
  const Clock::time_point start = Clock::now();
  while (d.commands.paused() && !(d.stop != nullptr && d.stop->load())) {
    d.cv.wait_for(lock, std::chrono::milliseconds(50));
  }
  d.paused_wall += Clock::now() - start;
}

std::chrono::steady_clock::duration ConsoleModel::TakePausedWall() {
  std::lock_guard lock(impl_->mu);
  return std::exchange(impl_->paused_wall, {});
}

void ConsoleModel::ApplyCommands(double t_s, double dt_s, const VehicleState& state,
                                 ActuatorCommands* commands) {
  Impl& d = *impl_;
  std::unique_lock lock(d.mu);
  d.t_s = t_s;
  const ConsoleCommands::Step step = d.commands.TakeReceived(*commands);
  if (step.newly_applied) d.next_state_wall = {};  // browsers see the command applied at once
  lock.unlock();

  const std::string refused = d.commands.Steer(step, t_s, dt_s, state, commands);

  lock.lock();
  if (!refused.empty()) {
    d.Log("event", "autopilot refused: " + refused);
    d.commands.RefuseAutopilot();
  }
  d.NavigationValues(t_s, state);
  d.ActuatorValues(t_s, step, *commands);
  d.CheckOperatingAreas();
  d.FaultValues(t_s);
  d.MissionValues();
}

void ConsoleModel::OnFleetState(const std::string& vehicle, double t_s, const VehicleState& state) {
  Impl& d = *impl_;
  std::lock_guard lock(d.mu);
  for (Impl::FleetSlot& other : d.fleet) {
    if (other.name != vehicle) continue;
    FillTrueState(t_s, state, &other.truth);
    other.have_truth = true;
    d.MaybeTrackPoint(other.truth, vehicle, &other.next_track_s);
    return;
  }
}

void ConsoleModel::Finish(double t_s) {
  Impl& d = *impl_;
  std::lock_guard lock(d.mu);
  d.t_s = t_s;
  d.finished = true;
  if (!d.slots.empty()) d.MissionValues();
  d.Log("event", "run finished at t = " + std::to_string(t_s) + " s");
  d.next_state_wall = {};  // the final state goes out with the next updates
}

bool ConsoleModel::finished() const {
  std::lock_guard lock(impl_->mu);
  return impl_->finished;
}

size_t ConsoleModel::log_size() const {
  std::lock_guard lock(impl_->mu);
  return impl_->LogSize();
}

std::string ConsoleModel::DescriptionJson() const {
  std::lock_guard lock(impl_->mu);
  v1::ConsoleUpdate update;
  *update.mutable_description() = impl_->description;
  return ToJson(update);
}

std::string ConsoleModel::HistoryJson() const {
  std::lock_guard lock(impl_->mu);
  v1::ConsoleUpdate update;
  impl_->history.Fill(update.mutable_history());
  return ToJson(update);
}

std::string ConsoleModel::StateJson() const {
  std::lock_guard lock(impl_->mu);
  const v1::ConsoleState* state = impl_->history.last_state();
  return state == nullptr ? "{}" : ToJson(*state);
}

void ConsoleModel::TakeUpdates(std::vector<std::string>* out) {
  Impl& d = *impl_;
  std::lock_guard lock(d.mu);
  if (d.description_dirty) {
    v1::ConsoleUpdate update;
    *update.mutable_description() = d.description;
    out->push_back(ToJson(update));
    d.description_dirty = false;
  }
  for (Impl::Slot& slot : d.slots) d.FlushWaterfall(slot);
  d.MaybeQueueState();
  for (const v1::ConsoleUpdate& update : d.pending) {
    out->push_back(ToJson(update));
    d.history.Keep(update);
  }
  d.pending.clear();
}

std::string ConsoleModel::HandleCommand(std::string_view json, const std::string& source) {
  Impl& d = *impl_;
  v1::ConsoleCommand command;
  google::protobuf::util::JsonParseOptions parse;
  parse.ignore_unknown_fields = false;
  const auto error_json = [&](const std::string& message) {
    v1::ConsoleUpdate update;
    update.mutable_error()->set_command_id(command.command_id());
    update.mutable_error()->set_message(message);
    return ToJson(update);
  };
  const auto status = google::protobuf::util::JsonStringToMessage(
      google::protobuf::StringPiece(json.data(), json.size()), &command, parse);
  if (!status.ok()) {
    return error_json("ConsoleCommand: " + std::string(status.message()));
  }
  std::lock_guard lock(d.mu);
  if (!d.started) return error_json("ConsoleCommand: the run has not started yet");
  if (d.finished && command.command_case() != v1::ConsoleCommand::kComment) {
    return error_json("ConsoleCommand: the run has finished");
  }
  const ConsoleCommands::Accepted accepted = d.commands.Accept(
      command, source, d.options.control_port,
      [&d](uint32_t id) { return id >= 1 && id <= d.LogSize(); },
      [&d](const std::string& kind, const std::string& message, uint32_t comment_on) {
        d.Log(kind, message, comment_on);
      });
  if (!accepted.error.empty()) return error_json(accepted.error);
  if (accepted.applied_now) {
    d.cv.notify_all();  // a paused run thread re-checks
    d.next_state_wall = {};
  }
  return {};
}

std::string ConsoleModel::LogCsv() const {
  std::lock_guard lock(impl_->mu);
  std::string csv = kConsoleLogCsvHeader;
  for (const v1::LogEntry& entry : impl_->history.log()) csv += ConsoleLogCsvRow(entry);
  return csv;
}

}  // namespace bathyray
