#include "dynamics_client/mission/run_summary.h"

#include <google/protobuf/util/json_util.h>

#include <fstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "dynamics_client/mission/run_seeds.h"

namespace bathyray {
namespace {

nlohmann::ordered_json Ned(const Eigen::Vector3d& p) { return {p.x(), p.y(), p.z()}; }

nlohmann::ordered_json VehicleJson(const VehicleSummary& v) {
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
  return vj;
}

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
  for (const VehicleSummary& v : summary.vehicles) vehicles.push_back(VehicleJson(v));
  json["vehicles"] = vehicles;
  nlohmann::ordered_json faults = nlohmann::ordered_json::array();
  for (const FaultRecord& f : summary.faults) {
    faults.push_back({{"t_s", f.t_s}, {"vehicle", f.vehicle}, {"event", f.started ? "start" : "end"},
                      {"fault", f.description}});
  }
  json["faults"] = faults;
  return json;
}

nlohmann::ordered_json SeedsJson(const RunSetup& setup) {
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
  return seeds;
}

void WriteJson(const nlohmann::ordered_json& json, const std::string& path) {
  std::ofstream out(path);
  out << json.dump(2) << '\n';
  if (!out) throw std::runtime_error(path + ": write failed");
}

}  // namespace

void CountFailedFrame(uint64_t sequence, std::string_view error_prefix,
                      std::string_view message, RunSummary* run) {
  ++run->frames_failed;
  if (sequence < run->first_error_sequence) {
    run->first_error_sequence = sequence;
    run->first_error.assign(error_prefix).append(message);
  }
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
  json["seeds"] = SeedsJson(setup);
  json["summary"] = SummaryJson(summary);
  if (!summary.crs_wkt.empty()) {
    json["geo"]["crs_wkt"] = summary.crs_wkt;
    json["geo"]["geo_origin"]["lat_deg"] = summary.geo_origin_lat_deg;
    json["geo"]["geo_origin"]["lon_deg"] = summary.geo_origin_lon_deg;
  }
  WriteJson(json, path);
}

}  // namespace bathyray
