#include "dynamics_client/ui/console_model.h"

#include <google/protobuf/util/json_util.h>

#include <algorithm>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <fstream>
#include <map>
#include <mutex>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "bathyray/v1/console.pb.h"
#include "dynamics_client/actuators/thruster.h"
#include "dynamics_client/control/control_messages.h"
#include "dynamics_client/control/setpoint_pilot.h"
#include "dynamics_client/guidance/mission_controller.h"
#include "dynamics_client/mission/fault_schedule.h"
#include "dynamics_client/mission/operating_area.h"
#include "dynamics_client/output/image_codec.h"
#include "dynamics_client/output/side_scan_waterfall.h"
#include "dynamics_client/ui/name_units.h"

namespace bathyray {
namespace {

using Clock = std::chrono::steady_clock;

constexpr const char* kNavigationFields[] = {"x_m",     "y_m",     "z_m",     "roll_rad",
                                             "pitch_rad", "yaw_rad", "u_mps",   "v_mps",
                                             "w_mps",   "p_radps", "q_radps", "r_radps"};
// Data is stale after this many periods, and at least kStaleMinS of simulation time (in
// real time, rendered readings such as the DVL's arrive a few steps late).
constexpr double kStalePeriods = 3.0;
constexpr double kStaleMinS = 1.0;
constexpr double kStateLogHoldoffS = 5.0;
constexpr size_t kMaxTrackPoints = 20000;
constexpr size_t kMaxCommentChars = 2000;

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

std::string SensorType(const v1::SensorConfig& config) {
  const google::protobuf::FieldDescriptor* field =
      config.GetDescriptor()->FindFieldByNumber(static_cast<int>(config.spec_case()));
  return field == nullptr ? std::string() : field->name();
}

bool IsRendered(const v1::SensorConfig& config) {
  return config.has_echo_sounder() || config.has_side_scan() || config.has_multibeam() ||
         config.has_camera();
}

v1::ConsoleField Field(const std::string& name, std::string_view unit) {
  v1::ConsoleField field;
  field.set_name(name);
  field.set_unit(std::string(unit));
  return field;
}

const char* StateName(v1::InterfaceState state) {
  switch (state) {
    case v1::INTERFACE_STATE_OK: return "ok";
    case v1::INTERFACE_STATE_WARNING: return "warning";
    case v1::INTERFACE_STATE_ERROR: return "error";
    default: return "off";
  }
}

// CSV field: quoted, inner quotes doubled.
std::string CsvQuoted(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"') out += '"';
    out += (c == '\n' || c == '\r') ? ' ' : c;
  }
  out += '"';
  return out;
}

}  // namespace

struct ConsoleModel::Impl {
  ConsoleModelOptions options;
  RunSetup setup;
  BathymetryMap map;
  FaultSchedule faults;

  mutable std::mutex mu;
  std::condition_variable cv;

  // Description.
  v1::ConsoleDescription description;
  bool started = false;
  bool finished = false;
  const VehicleModel* model = nullptr;
  const std::atomic<bool>* stop = nullptr;
  std::vector<std::string> thruster_names, fin_names;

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
    // Side-scan waterfall.
    bool side_scan = false;
    bool camera = false;
    LiveWaterfallRows waterfall_levels;
    std::deque<std::vector<uint8_t>> waterfall_rows;  // history
    std::deque<double> waterfall_t_s;
    std::optional<v1::CameraImage> last_camera;  // history
    v1::WaterfallRows pending_rows;
    Clock::time_point last_camera_wall{};
    bool have_coverage = false;
    double coverage_t_s = 0.0;
    v1::PolygonVertex coverage_port, coverage_starboard;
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

  // Commands (received under mu; applied by the run thread).
  enum class Drive { kMission, kHold, kActuators, kAutopilot } drive = Drive::kMission;
  bool aborted = false;
  bool paused = false;
  uint32_t pending_command_id = 0;  // received, not yet applied
  uint32_t applied_command_id = 0;
  bool pending_take = false;
  v1::ActuatorSetpoint pending_actuators;
  bool have_pending_actuators = false;
  v1::AutopilotSetpoint autopilot;
  bool have_pending_autopilot = false;
  v1::AutopilotSetpoint last_logged_autopilot;
  v1::ActuatorSetpoint last_logged_actuators;
  // Run-thread state.
  ActuatorCommands held;
  std::optional<SetpointPilot> pilot;
  Clock::duration paused_wall{};

  // Queued and history.
  std::vector<v1::ConsoleUpdate> pending;
  bool description_dirty = false;
  std::vector<v1::TrackPoint> track;
  std::vector<v1::CoverageSegment> coverage;
  std::vector<v1::LogEntry> log;
  std::deque<v1::ConsoleState> states;
  Clock::time_point next_state_wall{};
  std::ofstream log_file;

  // --- mu held below ---

  Slot& AddSlot(const std::string& name, const std::string& kind, const std::string& type,
                double rate_hz) {
    v1::ConsoleInterface* info = description.add_interfaces();
    info->set_name(name);
    info->set_kind(kind);
    info->set_sensor_type(type);
    info->set_rate_hz(rate_hz);
    slot_index[name] = slots.size();
    Slot& slot = slots.emplace_back();
    slot.info = info;  // RepeatedPtrField elements never move
    slot.values.set_interface(name);
    slot.period_s = rate_hz > 0.0 ? 1.0 / rate_hz : 0.0;
    return slot;
  }

  void Log(const std::string& kind, const std::string& message, uint32_t comment_on = 0) {
    v1::ConsoleUpdate update;
    v1::LogEntry* entry = update.mutable_log();
    entry->set_id(static_cast<uint32_t>(log.size() + 1 + CountPendingLogs()));
    entry->set_t_s(t_s);
    entry->set_wall_unix_s(WallUnixS());
    entry->set_kind(kind);
    entry->set_message(message);
    entry->set_comment_on(comment_on);
    if (log_file.is_open()) {
      char head[96];
      std::snprintf(head, sizeof(head), "%.3f,%.3f,%u,", entry->t_s(), entry->wall_unix_s(),
                    entry->id());
      log_file << head << kind << ',' << comment_on << ',' << CsvQuoted(message) << '\n';
      log_file.flush();
    }
    pending.push_back(std::move(update));
  }

  size_t CountPendingLogs() const {
    return static_cast<size_t>(std::count_if(pending.begin(), pending.end(),
                                             [](const v1::ConsoleUpdate& u) { return u.has_log(); }));
  }

  bool LogEntryExists(uint32_t id) const { return id >= 1 && id <= log.size() + CountPendingLogs(); }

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
    state.set_paused(paused);
    state.set_finished(finished);
    state.set_driver(aborted ? "failsafe"
                     : drive != Drive::kMission ? "console"
                     : options.control_port ? "controller"
                                            : "mission");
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
    state.set_last_command_id(applied_command_id);
    state.set_coverage_m2(coverage_m2);
    state.set_distance_m(distance_m);
    return state;
  }

  void MissionValues() {
    Slot& slot = slots[mission];
    slot.values.set_t_s(t_s);
    slot.values.set_valid(true);
    slot.values.clear_values();
    slot.values.add_values(distance_m);
    slot.values.add_values(coverage_m2);
    slot.values.add_values(std::max(0.0, description.vehicle().duration_s() - t_s));
    v1::InterfaceState state = v1::INTERFACE_STATE_OK;
    std::string_view detail = finished ? "finished" : "mission";
    if (aborted) {
      state = v1::INTERFACE_STATE_ERROR;
      detail = "aborted: failsafe";
    } else if (area_broken) {
      state = v1::INTERFACE_STATE_ERROR;
      detail = area_detail;  // "outside the operating areas: NAMES"
    } else if (paused) {
      state = v1::INTERFACE_STATE_WARNING;
      detail = "paused";
    } else if (drive != Drive::kMission) {
      state = v1::INTERFACE_STATE_WARNING;
      detail = "operator driving";
    } else if (options.control_port && !finished) {
      detail = "control port";
    }
    SetState(slot, state, detail);
  }

  // Run thread, mu held: swath edges of one side-scan ping.
  void AddCoverage(Slot& slot, double ping_t_s, const v1::SideScanResult& ping) {
    if (!have_truth) return;
    const double range_m = ping.sample_spacing_m() * std::max(ping.port_size(), ping.starboard_size());
    const double seabed_m = map.DepthAt(truth.x_m(), truth.y_m());
    const double altitude_m = seabed_m - truth.z_m();
    if (!(altitude_m > 0.0) || !(range_m > altitude_m)) {
      slot.have_coverage = false;
      return;
    }
    const double half_m = std::sqrt(range_m * range_m - altitude_m * altitude_m);
    const double yaw = truth.yaw_rad();
    v1::PolygonVertex port, starboard;
    // Port is body -y: heading - 90 degrees.
    port.set_north_m(truth.x_m() + half_m * std::sin(yaw));
    port.set_east_m(truth.y_m() - half_m * std::cos(yaw));
    starboard.set_north_m(truth.x_m() - half_m * std::sin(yaw));
    starboard.set_east_m(truth.y_m() + half_m * std::cos(yaw));
    if (slot.have_coverage && ping_t_s - slot.coverage_t_s <= 2.5 * slot.period_s + 1e-9) {
      // Shoelace area of the quadrilateral port0, starboard0, starboard1, port1.
      const v1::PolygonVertex* q[4] = {&slot.coverage_port, &slot.coverage_starboard, &starboard,
                                       &port};
      double twice = 0.0;
      for (int i = 0; i < 4; ++i) {
        const v1::PolygonVertex& a = *q[i];
        const v1::PolygonVertex& b = *q[(i + 1) % 4];
        twice += a.north_m() * b.east_m() - b.north_m() * a.east_m();
      }
      coverage_m2 += 0.5 * std::abs(twice);
    }
    slot.have_coverage = true;
    slot.coverage_t_s = ping_t_s;
    slot.coverage_port = port;
    slot.coverage_starboard = starboard;
    v1::ConsoleUpdate update;
    v1::CoverageSegment* segment = update.mutable_coverage();
    segment->set_t_s(ping_t_s);
    *segment->mutable_port() = port;
    *segment->mutable_starboard() = starboard;
    pending.push_back(std::move(update));
  }

  // Run thread, mu held: one waterfall row (output/side_scan_waterfall.h).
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

  // TakeUpdates: rows sent become history.
  void KeepWaterfall(const v1::WaterfallRows& rows) {
    const auto it = slot_index.find(rows.sensor());
    if (it == slot_index.end()) return;
    Slot& slot = slots[it->second];
    const size_t width = 2 * static_cast<size_t>(rows.samples());
    if (!slot.waterfall_rows.empty() && slot.waterfall_rows.back().size() != width) {
      slot.waterfall_rows.clear();
      slot.waterfall_t_s.clear();
    }
    for (int r = 0; r < rows.t_s_size(); ++r) {
      const char* bytes = rows.rows().data() + static_cast<size_t>(r) * width;
      slot.waterfall_rows.emplace_back(bytes, bytes + width);
      slot.waterfall_t_s.push_back(rows.t_s(r));
    }
    while (slot.waterfall_rows.size() > options.history_waterfall_rows) {
      slot.waterfall_rows.pop_front();
      slot.waterfall_t_s.pop_front();
    }
  }

  void FlushWaterfall(Slot& slot) {
    if (slot.pending_rows.t_s_size() == 0) return;
    v1::ConsoleUpdate update;
    *update.mutable_waterfall() = std::move(slot.pending_rows);
    slot.pending_rows.Clear();
    pending.push_back(std::move(update));
  }

  // Run thread, mu NOT held: the camera frame as a small JPEG (empty when undecodable).
  std::string CameraJpeg(const v1::CameraResult& camera, int* width, int* height) const {
    Rgb8Image rgb;
    const uint64_t pixels = uint64_t{camera.width_px()} * camera.height_px();
    if (camera.encoding() == v1::IMAGE_ENCODING_RAW) {
      if (camera.image().size() != pixels * 3) return {};
      rgb.width = camera.width_px();
      rgb.height = camera.height_px();
      rgb.rgb.assign(camera.image().begin(), camera.image().end());
    } else {
      try {
        rgb = DecodeToRgb8({reinterpret_cast<const uint8_t*>(camera.image().data()),
                            camera.image().size()},
                           pixels);
      } catch (const std::exception&) {
        return {};  // undecodable, or larger than the camera's spec
      }
    }
    if (rgb.width == 0 || rgb.height == 0) return {};
    if (rgb.width > static_cast<uint32_t>(options.camera_max_width_px)) {
      // OpenCV's resize with a scale factor: each side rounded half to even.
      const double scale = static_cast<double>(options.camera_max_width_px) / rgb.width;
      const auto side = [scale](uint32_t n) {
        return static_cast<uint32_t>(std::max(1.0, std::nearbyint(n * scale)));
      };
      rgb = DownscaleArea(rgb, side(rgb.width), side(rgb.height));
    }
    const std::vector<uint8_t> jpeg = EncodeJpeg(rgb, 75);
    *width = static_cast<int>(rgb.width);
    *height = static_cast<int>(rgb.height);
    return std::string(jpeg.begin(), jpeg.end());
  }
};

ConsoleModel::ConsoleModel(const RunSetup& setup, BathymetryMap map, ConsoleModelOptions options)
    : impl_(std::make_unique<Impl>()) {
  Impl& d = *impl_;
  d.options = options;
  d.setup = setup;
  d.faults = FaultSchedule(setup.scenario.faults(), FaultTargets(setup));
  bathymetry_png_ = BathymetryPng(map);
  v1::ConsoleMap* console_map = d.description.mutable_map();
  console_map->set_north_min_m(map.north_min_m);
  console_map->set_north_max_m(map.north_max_m);
  console_map->set_east_min_m(map.east_min_m);
  console_map->set_east_max_m(map.east_max_m);
  console_map->set_depth_min_m(map.depth_min_m);
  console_map->set_depth_max_m(map.depth_max_m);
  *console_map->mutable_areas() = setup.scenario.areas();
  d.map = std::move(map);
  d.description.set_control_port(options.control_port);
  for (size_t i = 1; i < setup.vehicles.size(); ++i) {
    d.description.add_fleet(setup.vehicles[i].name);
    d.fleet.push_back({setup.vehicles[i].name, {}, false, 0.0});
  }
  const v1::Pacing& pacing = setup.scenario.pacing();
  d.description.set_speedup(pacing.speedup() > 0.0 ? pacing.speedup() : 1.0);
  if (!options.log_csv_path.empty()) {
    d.log_file.open(options.log_csv_path);
    if (!d.log_file) throw std::runtime_error(options.log_csv_path + ": cannot write");
    d.log_file << "t_s,wall_unix_s,id,kind,comment_on,message\n";
  }
}

ConsoleModel::~ConsoleModel() = default;

void ConsoleModel::Start(const ControlVehicleInfo& info) {
  Impl& d = *impl_;
  std::lock_guard lock(d.mu);
  d.model = info.model;
  d.stop = info.stop;
  FillHello(info, d.description.mutable_vehicle());
  d.description.mutable_vehicle()->set_mode(d.setup.scenario.pacing().mode() == v1::Pacing::REAL_TIME
                                                ? "real-time"
                                                : "offline");
  d.description.clear_interfaces();
  d.slots.clear();
  d.slots.reserve(info.sensors.size() + 5);
  Impl::Slot& nav = d.AddSlot("navigation", "navigation", "", 1.0 / info.step_s);
  for (const char* name : kNavigationFields) *nav.info->add_fields() = Field(name, UnitOfName(name));
  d.navigation = 0;
  const VehicleSetup& vehicle = d.setup.vehicles.front();
  for (const std::string& name : info.sensors) {
    const auto config = std::find_if(vehicle.sensors.begin(), vehicle.sensors.end(),
                                     [&](const v1::SensorConfig& c) { return c.name() == name; });
    const bool rendered = config != vehicle.sensors.end() && IsRendered(*config);
    Impl::Slot& slot =
        d.AddSlot(name, rendered ? "rendered_sensor" : "internal_sensor",
                  config == vehicle.sensors.end() ? std::string() : SensorType(*config),
                  config == vehicle.sensors.end() ? 0.0 : config->rate_hz());
    slot.rendered = rendered;
    slot.internal = !rendered;
    if (rendered) {
      slot.side_scan = config->has_side_scan();
      slot.camera = config->has_camera();
      for (const char* field : {"frames", "late", "failed"}) *slot.info->add_fields() = Field(field, "");
    }
  }
  Impl::Slot& thrusters = d.AddSlot("thrusters", "thrusters", "", 1.0 / info.step_s);
  d.thrusters = d.slots.size() - 1;
  for (const ThrusterModel& thruster : info.model->thrusters) {
    v1::ConsoleField field = Field(thruster.name, ThrusterCommandUnit(thruster));
    if (thruster.max_rpm > 0.0 && field.unit() == "rpm") {
      field.set_has_range(true);
      field.set_min(-thruster.max_rpm);
      field.set_max(thruster.max_rpm);
    }
    *thrusters.info->add_fields() = field;
    d.thruster_names.push_back(thruster.name);
  }
  Impl::Slot& fins = d.AddSlot("fins", "fins", "", 1.0 / info.step_s);
  d.fins = d.slots.size() - 1;
  for (const FinModel& fin : info.model->fins) {
    v1::ConsoleField field = Field(fin.name, "rad");
    if (fin.max_angle_rad > 0.0) {
      field.set_has_range(true);
      field.set_min(-fin.max_angle_rad);
      field.set_max(fin.max_angle_rad);
    }
    *fins.info->add_fields() = field;
    d.fin_names.push_back(fin.name);
  }
  Impl::Slot& mission = d.AddSlot("mission", "mission", "", 0.0);
  d.mission = d.slots.size() - 1;
  for (const char* field : {"distance_m", "coverage_m2", "remaining_s"}) {
    *mission.info->add_fields() = Field(field, UnitOfName(field));
  }
  Impl::Slot& faults = d.AddSlot("faults", "faults", "", 0.0);
  d.faults_slot = d.slots.size() - 1;
  *faults.info->add_fields() = Field("active", "");
  // The planned path: the mission's waypoints from the start position.
  v1::ConsoleMap* console_map = d.description.mutable_map();
  console_map->clear_planned_path();
  const v1::Vector3& start = vehicle.initial_pose_ned.position_m();
  v1::PolygonVertex* first = console_map->add_planned_path();
  first->set_north_m(start.x());
  first->set_east_m(start.y());
  if (vehicle.mission) {
    try {
      const MissionController controller(*vehicle.mission, *info.model, "mission",
                                         info.water_density_kgpm3);
      for (const MissionWaypoint& waypoint : controller.waypoints()) {
        v1::PolygonVertex* vertex = console_map->add_planned_path();
        vertex->set_north_m(waypoint.north_m);
        vertex->set_east_m(waypoint.east_m);
      }
    } catch (const std::exception& e) {
      d.Log("event", std::string("planned path unavailable: ") + e.what());
    }
  }
  d.held.thruster.assign(info.model->thrusters.size(), 0.0);
  d.held.fin_angle_rad.assign(info.model->fins.size(), 0.0);
  d.pilot.emplace(*info.model, info.water_density_kgpm3);
  d.started = true;
  d.BumpDescription();
  d.Log("event", "run started: " + info.scenario + ", vehicle " + info.vehicle + ", " +
                     std::to_string(info.duration_s) + " s");
}

void ConsoleModel::OnReading(const std::string& sensor, std::string_view csv_header,
                             std::span<const double> row, bool valid) {
  Impl& d = *impl_;
  std::lock_guard lock(d.mu);
  const auto it = d.slot_index.find(sensor);
  if (it == d.slot_index.end()) return;
  Impl::Slot& slot = d.slots[it->second];
  if (slot.info->fields_size() == 0) {
    const std::vector<std::string> columns = SplitCsvColumns(csv_header);
    for (size_t i = 2; i < columns.size(); ++i) {
      *slot.info->add_fields() = Field(columns[i], UnitOfName(columns[i]));
    }
    d.BumpDescription();
  }
  const double reading_t_s = row.empty() ? d.t_s : row[0];
  slot.last_t_s = reading_t_s;
  slot.values.set_t_s(reading_t_s);
  slot.values.set_valid(valid);
  slot.values.clear_values();
  for (size_t i = 2; i < row.size(); ++i) slot.values.add_values(row[i]);
  d.SetState(slot, valid ? v1::INTERFACE_STATE_OK : v1::INTERFACE_STATE_WARNING,
             valid ? "" : "invalid reading");
}

void ConsoleModel::OnFrame(const std::string& sensor, double t_s, uint64_t /*sequence*/, bool late,
                           const v1::RenderResult& result) {
  Impl& d = *impl_;
  std::string jpeg;
  int width = 0, height = 0;
  {
    std::lock_guard lock(d.mu);
    const auto it = d.slot_index.find(sensor);
    if (it == d.slot_index.end()) return;
    Impl::Slot& slot = d.slots[it->second];
    ++slot.frames;
    if (late) ++slot.late;
    slot.last_t_s = t_s;
    slot.values.set_t_s(t_s);
    slot.values.set_valid(result.status_code() == 0);
    slot.values.clear_values();
    slot.values.add_values(static_cast<double>(slot.frames));
    slot.values.add_values(static_cast<double>(slot.late));
    if (result.status_code() != 0) {
      ++slot.failed;
      slot.values.add_values(static_cast<double>(slot.failed));
      d.SetState(slot, v1::INTERFACE_STATE_ERROR,
                 "frame failed (" + std::to_string(result.status_code()) + "): " +
                     result.status_message());
      return;
    }
    slot.values.add_values(static_cast<double>(slot.failed));
    d.SetState(slot, late ? v1::INTERFACE_STATE_WARNING : v1::INTERFACE_STATE_OK,
               late ? "late frame" : "");
    if (result.has_side_scan()) {
      d.AddWaterfallRow(slot, t_s, result.side_scan());
      d.AddCoverage(slot, t_s, result.side_scan());
      return;
    }
    if (!result.has_camera()) return;
    const Clock::time_point now = Clock::now();
    if (now - slot.last_camera_wall <
        std::chrono::duration<double>(d.options.camera_period_wall_s)) {
      return;
    }
    slot.last_camera_wall = now;
  }
  jpeg = d.CameraJpeg(result.camera(), &width, &height);
  if (jpeg.empty()) return;
  std::lock_guard lock(d.mu);
  v1::ConsoleUpdate update;
  v1::CameraImage* image = update.mutable_camera();
  image->set_sensor(sensor);
  image->set_t_s(t_s);
  image->set_width_px(static_cast<uint32_t>(width));
  image->set_height_px(static_cast<uint32_t>(height));
  image->set_jpeg(std::move(jpeg));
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
  if (!d.paused) return;
  const Clock::time_point start = Clock::now();
  while (d.paused && !(d.stop != nullptr && d.stop->load())) {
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
  // Commands received since the last step.
  std::optional<v1::AutopilotSetpoint> autopilot;
  if (d.pending_take) {
    d.held.thruster = commands->thruster;
    d.held.fin_angle_rad = commands->fin_angle_rad;
    d.pending_take = false;
  }
  if (d.have_pending_actuators) {
    for (const auto& [name, value] : d.pending_actuators.thruster_command()) {
      const size_t i = static_cast<size_t>(
          std::find(d.thruster_names.begin(), d.thruster_names.end(), name) - d.thruster_names.begin());
      d.held.thruster[i] = value;
    }
    for (const auto& [name, value] : d.pending_actuators.fin_angle_rad()) {
      const size_t i = static_cast<size_t>(
          std::find(d.fin_names.begin(), d.fin_names.end(), name) - d.fin_names.begin());
      d.held.fin_angle_rad[i] = value;
    }
    d.have_pending_actuators = false;
  }
  if (d.have_pending_autopilot) {
    autopilot = d.autopilot;
    d.have_pending_autopilot = false;
  }
  if (d.applied_command_id != d.pending_command_id) {
    d.applied_command_id = d.pending_command_id;
    d.next_state_wall = {};  // browsers see the command applied at once
  }
  const Impl::Drive drive = d.drive;
  const bool aborted = d.aborted;
  lock.unlock();

  if (drive == Impl::Drive::kMission && d.pilot->active()) d.pilot->Reset();
  if (autopilot) {
    const std::string error = d.pilot->Set(*autopilot, state);
    if (!error.empty()) {
      lock.lock();
      d.Log("event", "autopilot refused: " + error);
      d.drive = Impl::Drive::kHold;
      lock.unlock();
    }
  }
  if (aborted) {
    std::fill(commands->thruster.begin(), commands->thruster.end(), 0.0);
    std::fill(commands->fin_angle_rad.begin(), commands->fin_angle_rad.end(), 0.0);
    commands->body_velocity_B.setZero();
  } else if (drive == Impl::Drive::kAutopilot && d.pilot->active()) {
    d.pilot->Update(t_s, dt_s, state, commands);
  } else if (drive != Impl::Drive::kMission) {
    commands->thruster = d.held.thruster;
    commands->fin_angle_rad = d.held.fin_angle_rad;
  }

  lock.lock();
  // Navigation, track, distance.
  const double last_north = d.truth.x_m(), last_east = d.truth.y_m(), last_down = d.truth.z_m();
  FillTrueState(t_s, state, &d.truth);
  if (d.have_truth) {
    d.distance_m += std::sqrt((d.truth.x_m() - last_north) * (d.truth.x_m() - last_north) +
                              (d.truth.y_m() - last_east) * (d.truth.y_m() - last_east) +
                              (d.truth.z_m() - last_down) * (d.truth.z_m() - last_down));
  }
  d.have_truth = true;
  Impl::Slot& nav = d.slots[d.navigation];
  nav.values.set_t_s(t_s);
  nav.values.set_valid(true);
  nav.values.clear_values();
  for (double v : {d.truth.x_m(), d.truth.y_m(), d.truth.z_m(), d.truth.roll_rad(),
                   d.truth.pitch_rad(), d.truth.yaw_rad()}) {
    nav.values.add_values(v);
  }
  for (double v : d.truth.nu_b()) nav.values.add_values(v);
  nav.last_t_s = t_s;
  d.SetState(nav, v1::INTERFACE_STATE_OK, "");
  d.MaybeTrackPoint(d.truth, "", &d.next_track_s);
  // Actuators.
  for (auto [slot_index, values] : {std::pair{d.thrusters, &commands->thruster},
                                    std::pair{d.fins, &commands->fin_angle_rad}}) {
    Impl::Slot& slot = d.slots[slot_index];
    slot.values.set_t_s(t_s);
    slot.values.set_valid(true);
    slot.values.clear_values();
    for (double v : *values) slot.values.add_values(v);
    slot.last_t_s = t_s;
    d.SetState(slot,
               aborted ? v1::INTERFACE_STATE_ERROR
               : drive != Impl::Drive::kMission ? v1::INTERFACE_STATE_WARNING
                                                : v1::INTERFACE_STATE_OK,
               aborted ? "failsafe" : drive != Impl::Drive::kMission ? "operator driving" : "");
  }
  // Operating areas.
  const bool broken =
      BreaksOperatingAreas(d.setup.scenario.areas(), d.truth.x_m(), d.truth.y_m(), &d.area_which);
  if (broken != d.area_broken) {
    d.area_detail = "outside the operating areas: " + d.area_which;
    d.Log("event", broken ? "vehicle " + d.area_detail : "vehicle back inside the operating areas");
  }
  d.area_broken = broken;
  // Faults of this vehicle (and render server loss).
  if (!d.faults.empty()) {
    d.faults.Step(t_s, &d.transitions);
    for (const FaultTransition& transition : d.transitions) {
      const ResolvedFault& fault = d.faults.faults()[transition.fault_index];
      d.Log("event", std::string(transition.started ? "fault started: " : "fault ended: ") +
                         fault.description);
    }
  }
  if (!d.transitions.empty() || !d.faults_counted) {
    d.faults_counted = true;
    d.faults_active = 0;
    d.faults_detail.clear();
    for (size_t i = 0; i < d.faults.faults().size(); ++i) {
      const ResolvedFault& fault = d.faults.faults()[i];
      if ((fault.kind == FaultKind::kRenderServerLoss || fault.vehicle_index == 0) &&
          d.faults.IsActive(i, t_s)) {
        ++d.faults_active;
        if (!d.faults_detail.empty()) d.faults_detail += "; ";
        d.faults_detail += fault.description;
      }
    }
  }
  Impl::Slot& faults = d.slots[d.faults_slot];
  faults.values.set_t_s(t_s);
  faults.values.set_valid(true);
  faults.values.clear_values();
  faults.values.add_values(d.faults_active);
  d.SetState(faults, d.faults_active > 0 ? v1::INTERFACE_STATE_ERROR : v1::INTERFACE_STATE_OK,
             d.faults_detail);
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
  return impl_->log.size() + impl_->CountPendingLogs();
}

std::string ConsoleModel::DescriptionJson() const {
  std::lock_guard lock(impl_->mu);
  v1::ConsoleUpdate update;
  *update.mutable_description() = impl_->description;
  return ToJson(update);
}

std::string ConsoleModel::HistoryJson() const {
  const Impl& d = *impl_;
  std::lock_guard lock(d.mu);
  v1::ConsoleUpdate update;
  v1::ConsoleHistory* history = update.mutable_history();
  for (const v1::TrackPoint& point : d.track) *history->add_track() = point;
  for (const v1::CoverageSegment& segment : d.coverage) *history->add_coverage() = segment;
  for (const v1::LogEntry& entry : d.log) *history->add_log() = entry;
  for (const v1::ConsoleState& state : d.states) *history->add_states() = state;
  for (const Impl::Slot& slot : d.slots) {
    if (!slot.waterfall_rows.empty()) {
      v1::WaterfallRows* rows = history->add_waterfall();
      rows->set_sensor(slot.info->name());
      rows->set_samples(static_cast<uint32_t>(slot.waterfall_rows.back().size() / 2));
      for (size_t r = 0; r < slot.waterfall_rows.size(); ++r) {
        rows->add_t_s(slot.waterfall_t_s[r]);
        rows->mutable_rows()->append(reinterpret_cast<const char*>(slot.waterfall_rows[r].data()),
                                     slot.waterfall_rows[r].size());
      }
    }
    if (slot.last_camera) *history->add_cameras() = *slot.last_camera;
  }
  std::string json = ToJson(update);
  return json;
}

std::string ConsoleModel::StateJson() const {
  std::lock_guard lock(impl_->mu);
  if (impl_->states.empty()) return "{}";
  return ToJson(impl_->states.back());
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
  const Clock::time_point now = Clock::now();
  if (d.started && now >= d.next_state_wall) {
    d.next_state_wall = now + std::chrono::duration_cast<Clock::duration>(
                                  std::chrono::duration<double>(1.0 / d.options.state_rate_hz));
    v1::ConsoleUpdate update;
    *update.mutable_state() = d.BuildState();
    d.states.push_back(update.state());
    while (d.states.size() > d.options.history_states) d.states.pop_front();
    d.pending.push_back(std::move(update));
  }
  for (v1::ConsoleUpdate& update : d.pending) {
    out->push_back(ToJson(update));
    switch (update.update_case()) {
      case v1::ConsoleUpdate::kTrack:
        d.track.push_back(update.track());
        if (d.track.size() > kMaxTrackPoints) {
          // Keep every other point of the older half: the whole run stays on the map.
          std::vector<v1::TrackPoint> thinned;
          for (size_t i = 0; i < d.track.size(); ++i) {
            if (i >= d.track.size() / 2 || i % 2 == 0) thinned.push_back(d.track[i]);
          }
          d.track = std::move(thinned);
        }
        break;
      case v1::ConsoleUpdate::kCoverage:
        d.coverage.push_back(update.coverage());
        break;
      case v1::ConsoleUpdate::kLog:
        d.log.push_back(update.log());
        break;
      case v1::ConsoleUpdate::kWaterfall:
        d.KeepWaterfall(update.waterfall());
        break;
      case v1::ConsoleUpdate::kCamera: {
        const auto it = d.slot_index.find(update.camera().sensor());
        if (it != d.slot_index.end()) d.slots[it->second].last_camera = update.camera();
        break;
      }
      default:
        break;
    }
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
  const uint32_t id = command.command_id();
  const std::string from = " (" + source + ")";
  switch (command.command_case()) {
    case v1::ConsoleCommand::kTakeControl:
      d.drive = Impl::Drive::kHold;
      d.pending_take = true;
      d.Log("command", "take control" + from);
      break;
    case v1::ConsoleCommand::kReleaseControl:
      d.drive = Impl::Drive::kMission;
      d.Log("command", "release control to the " +
                           std::string(d.options.control_port ? "controller" : "mission") + from);
      break;
    case v1::ConsoleCommand::kPause:
      if (!d.paused) d.Log("command", "pause" + from);
      d.paused = true;
      d.cv.notify_all();
      d.applied_command_id = id;
      d.next_state_wall = {};
      return {};
    case v1::ConsoleCommand::kResume:
      if (d.paused) d.Log("command", "resume" + from);
      d.paused = false;
      d.cv.notify_all();
      d.applied_command_id = id;
      d.next_state_wall = {};
      return {};
    case v1::ConsoleCommand::kAbort:
      if (!d.aborted) d.Log("command", "abort: failsafe, thrusters 0 and fins 0 until the end" + from);
      d.aborted = true;
      break;
    case v1::ConsoleCommand::kActuators: {
      const std::string error = CheckActuatorSetpoint(command.actuators(), *d.model);
      if (!error.empty()) return error_json(error);
      if (d.drive != Impl::Drive::kActuators && d.drive != Impl::Drive::kHold) d.pending_take = true;
      d.drive = Impl::Drive::kActuators;
      for (const auto& [name, value] : command.actuators().thruster_command()) {
        (*d.pending_actuators.mutable_thruster_command())[name] = value;
      }
      for (const auto& [name, value] : command.actuators().fin_angle_rad()) {
        (*d.pending_actuators.mutable_fin_angle_rad())[name] = value;
      }
      d.have_pending_actuators = true;
      std::string text;
      for (const auto& [name, value] : command.actuators().thruster_command()) {
        const auto& logged = d.last_logged_actuators.thruster_command();
        if (logged.count(name) && logged.at(name) == value) continue;
        text += " " + name + "=" + std::to_string(value);
        (*d.last_logged_actuators.mutable_thruster_command())[name] = value;
      }
      for (const auto& [name, value] : command.actuators().fin_angle_rad()) {
        const auto& logged = d.last_logged_actuators.fin_angle_rad();
        if (logged.count(name) && logged.at(name) == value) continue;
        text += " " + name + "=" + std::to_string(value) + " rad";
        (*d.last_logged_actuators.mutable_fin_angle_rad())[name] = value;
      }
      if (!text.empty()) d.Log("command", "actuators" + text + from);
      break;
    }
    case v1::ConsoleCommand::kAutopilot: {
      const std::string error = CheckAutopilotSetpoint(command.autopilot());
      if (!error.empty()) return error_json(error);
      d.drive = Impl::Drive::kAutopilot;
      d.autopilot = command.autopilot();
      d.have_pending_autopilot = true;
      const v1::AutopilotSetpoint& s = command.autopilot();
      const v1::AutopilotSetpoint& l = d.last_logged_autopilot;
      if (s.depth_m() != l.depth_m() || s.heading_rad() != l.heading_rad() ||
          s.speed_mps() != l.speed_mps()) {
        char text[160];
        std::snprintf(text, sizeof(text), "autopilot depth %.2f m, heading %.1f deg, speed %.2f m/s",
                      s.depth_m(), s.heading_rad() * 180.0 / M_PI, s.speed_mps());
        d.Log("command", text + from);
        d.last_logged_autopilot = s;
      }
      break;
    }
    case v1::ConsoleCommand::kComment: {
      const v1::OperatorComment& comment = command.comment();
      if (comment.text().empty()) return error_json("comment.text is empty");
      if (comment.text().size() > kMaxCommentChars) {
        return error_json("comment.text has " + std::to_string(comment.text().size()) +
                          " characters, more than " + std::to_string(kMaxCommentChars));
      }
      if (comment.entry_id() != 0 && !d.LogEntryExists(comment.entry_id())) {
        return error_json("comment.entry_id " + std::to_string(comment.entry_id()) +
                          ": no such log entry");
      }
      d.Log("comment", comment.text(), comment.entry_id());
      d.applied_command_id = id;
      d.next_state_wall = {};
      return {};
    }
    case v1::ConsoleCommand::COMMAND_NOT_SET:
      return error_json("ConsoleCommand: no command set (one of take_control, release_control, "
                        "pause, resume, abort, actuators, autopilot, comment)");
  }
  d.pending_command_id = id;
  return {};
}

std::string ConsoleModel::LogCsv() const {
  const Impl& d = *impl_;
  std::lock_guard lock(d.mu);
  std::ostringstream csv;
  csv << "t_s,wall_unix_s,id,kind,comment_on,message\n";
  char head[96];
  for (const v1::LogEntry& entry : d.log) {
    std::snprintf(head, sizeof(head), "%.3f,%.3f,%u,", entry.t_s(), entry.wall_unix_s(), entry.id());
    csv << head << entry.kind() << ',' << entry.comment_on() << ',' << CsvQuoted(entry.message())
        << '\n';
  }
  return csv.str();
}

}  // namespace bathyray
