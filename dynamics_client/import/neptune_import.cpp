#include "dynamics_client/import/neptune_import.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <map>
#include <numbers>
#include <set>
#include <stdexcept>

#include "dynamics_client/import/import_report.h"
#include "dynamics_client/import/mesh_export.h"
#include "dynamics_client/import/neptune_text.h"
#include "dynamics_client/import/import_mesh.h"
#include "dynamics_client/import/y_up_frame.h"
#include "proto/message_file.h"
#include "proto/number_text.h"
#include "proto/proto_conversions.h"
#include "proto/text_scan.h"
#include "proto/units.h"

namespace bathyray {
namespace {

v1::Pose BodyPose(const std::vector<double>& v) {
  return MakePoseProto({v[0], v[1], v[2]},
                       RollPitchYaw{v[3] * kDegToRad, v[4] * kDegToRad, v[5] * kDegToRad});
}

std::string Stem(const std::string& path) { return std::filesystem::path(path).stem().string(); }

v1::SensorConfig ImportSensor(const NeptuneEntry& e, const std::string& file,
                              const NeptuneOptions& options, ImportReport* report) {
  if (!e.has_block) ThrowImportError(file, e.line, "sensor: needs a block 'sensor <NAME><...>'");
  v1::SensorConfig sensor;
  sensor.set_name(SafeStem(NeptuneWord(e, file)));
  const std::string where = "sensor " + sensor.name();
  std::map<std::string, const NeptuneEntry*> keys;
  for (const NeptuneEntry& s : e.block) {
    CheckNeptuneKey(s, {"x_max", "beta", "inc_x", "inc_z", "position"}, where, file);
    if (!keys.emplace(s.key, &s).second) {
      ThrowImportError(file, s.line, where + ": " + s.key + " is given twice");
    }
  }
  for (const char* required : {"x_max", "beta", "position"}) {
    if (!keys.count(required)) {
      ThrowImportError(file, e.line, where + ": missing '" + std::string(required) + " <...>'");
    }
  }
  sensor.set_rate_hz(options.sonar_rate_hz);
  report->Assume(file, e.line, where + ".rate",
                 "the .UUV gives no rate: " + ExactNumber(options.sonar_rate_hz) + " Hz");
  v1::EchoSounderSpec* echo = sensor.mutable_echo_sounder();
  const double x_max = NeptuneNumber(*keys["x_max"], file);
  if (!(x_max > 0.0)) ThrowImportError(file, keys["x_max"]->line, where + ": x_max must be > 0 m");
  echo->set_max_range_m(x_max);
  const double beta = NeptuneNumber(*keys["beta"], file);
  if (!(beta > 0.0 && beta < std::numbers::pi)) {
    ThrowImportError(file, keys["beta"]->line,
                     where + ": beta must be in (0, pi) rad, got " + ExactNumber(beta));
  }
  echo->set_cone_half_angle_rad(beta / 2.0);
  report->Assume(file, keys["beta"]->line, where + ".beta",
                 ExactNumber(beta) + " read as the cone's full aperture in radians: "
                 "cone_half_angle_rad = " + ExactNumber(beta / 2.0));
  if (keys.count("inc_x")) {
    const double inc_x = NeptuneNumber(*keys["inc_x"], file);
    if (!(inc_x > 0.0)) {
      ThrowImportError(file, keys["inc_x"]->line, where + ": inc_x must be > 0 m");
    }
    echo->set_range_resolution_m(inc_x);
    report->Assume(file, keys["inc_x"]->line, where + ".inc_x",
                   ExactNumber(inc_x) + " read as the step along the beam: range_resolution_m");
  } else {
    echo->set_range_resolution_m(0.05);
    report->Assume(file, e.line, where + ".inc_x", "not given: range_resolution_m = 0.05 m");
  }
  if (keys.count("inc_z")) {
    report->NotMapped(file, keys["inc_z"]->line, where + ".inc_z",
                      ExactNumber(NeptuneNumber(*keys["inc_z"], file)) +
                          " (the cone's cross step): Bathyray fills the cone with rays "
                          "(ray_count chosen from the cone and resolution)");
  }
  *echo->mutable_mount_body() = BodyPose(NeptuneNumbers(*keys["position"], 6, file));
  return sensor;
}

void ImportMon(const std::string& path, const NeptuneOptions& options, ImportResult* result) {
  ImportReport* report = &result->report;
  const std::string text = ReadFileBytes(path);
  const std::vector<NeptuneEntry> entries = ParseNeptuneText(text, path);
  const std::string base = std::filesystem::path(path).parent_path().string();
  bool have_world = false;
  int object_count = 0;
  std::set<std::string> mesh_names;
  for (const NeptuneEntry& e : entries) {
    CheckNeptuneKey(e, {"world", "object"}, "a .MON file", path);
    if (!e.has_block) {
      ThrowImportError(path, e.line, e.key + ": needs a block '" + e.key + "< <FILE.wrl> ... >'");
    }
    std::string file_name;
    int file_line = e.line;
    std::map<std::string, const NeptuneEntry*> keys;
    const std::vector<std::string> known =
        e.key == "world" ? std::vector<std::string>{"scale", "resolution"}
                         : std::vector<std::string>{"scale", "radius", "position"};
    for (const NeptuneEntry& s : e.block) {
      if (s.key.empty()) {
        if (!file_name.empty()) ThrowImportError(path, s.line, e.key + ": a second file name");
        file_name = NeptuneWord(s, path);
        file_line = s.line;
        continue;
      }
      CheckNeptuneKey(s, known, e.key, path);
      if (!keys.emplace(s.key, &s).second) {
        ThrowImportError(path, s.line, e.key + ": " + s.key + " is given twice");
      }
    }
    if (file_name.empty()) {
      ThrowImportError(path, e.line, e.key + ": missing its VRML file '<FILE.wrl>'");
    }
    const ResolvedFile wrl = ReadReferencedFile(base, file_name, path, file_line, e.key + ".file", report);
    double scale = 1.0;
    if (keys.count("scale")) {
      scale = NeptuneNumber(*keys["scale"], path);
      if (!(scale > 0.0)) {
        ThrowImportError(path, keys["scale"]->line,
                         e.key + ": scale must be > 0, got " + ExactNumber(scale));
      }
    } else {
      report->Assume(path, e.line, e.key + ".scale", "not given: 1");
    }
    const TriangleMesh mesh_file = ReadImportMesh(wrl.content, wrl.path);
    if (e.key == "world") {
      if (have_world) {
        ThrowImportError(path, e.line, "a second world block (one topography per .MON)");
      }
      have_world = true;
      if (!keys.count("resolution")) {
        ThrowImportError(path, e.line, "world: missing 'resolution <METRES>'");
      }
      const double cell_m = NeptuneNumber(*keys["resolution"], path);
      if (!(cell_m > 0.0)) {
        ThrowImportError(path, keys["resolution"]->line,
                         "world: resolution must be > 0 m, got " + ExactNumber(cell_m));
      }
      const TriangleMesh mesh_W = TransformedMesh(mesh_file, NedFromYUp(), scale);
      ElevationGrid grid;
      try {
        grid = RasteriseTopography(mesh_W, cell_m, options.max_grid_cells_per_axis);
      } catch (const std::runtime_error& err) {
        ThrowImportError(path, keys["resolution"]->line, std::string("world: ") + err.what());
      }
      report->Assume(path, keys["resolution"]->line, "world.resolution",
                     "the topography (" + std::to_string(mesh_W.triangles.size()) +
                         " triangles after scale " + ExactNumber(scale) +
                         ") sampled into a bathymetry grid of " + ExactNumber(cell_m) +
                         " m cells (" + std::to_string(grid.rows) + " x " +
                         std::to_string(grid.cols) + "), highest surface per cell; VRML y = 0 "
                         "is the water surface");
      const std::string name = "terrain/" + SafeStem(Stem(file_name)) + ".asc";
      const std::string asc = EsriAsciiText(grid);
      result->files.push_back({name, asc});
      v1::Terrain* terrain = result->scene.mutable_terrain();
      terrain->mutable_file()->set_name(name);
      terrain->mutable_file()->set_content(asc);
    } else {
      ++object_count;
      std::string stem = SafeStem(Stem(file_name));
      for (int k = 2; mesh_names.count(stem); ++k) stem = SafeStem(Stem(file_name)) + "_" + std::to_string(k);
      mesh_names.insert(stem);
      const std::string name = "meshes/" + stem + ".obj";
      const std::string obj =
          ObjText(TransformedMesh(mesh_file, NedFromYUp(), 1.0),
                  "From " + file_name + " (VRML, y up) by dynamics_client import neptune:\n"
                  "axes turned to NED (north = x, east = z, down = -y), metres of the file.");
      result->files.push_back({name, obj});
      v1::SceneObject* object = result->scene.add_objects();
      object->set_id(static_cast<uint32_t>(object_count));
      object->set_name(stem);
      object->mutable_mesh()->set_name(name);
      object->mutable_mesh()->set_content(obj);
      object->set_scale(scale);
      object->set_material("object");
      if (keys.count("position")) {
        *object->mutable_pose_ned() = NeptuneWorldPose(NeptuneNumbers(*keys["position"], 6, path));
        report->Assume(path, keys["position"]->line, "object " + stem + ".position",
                       "x y z in NEPTUNE's world (VRML, y up: north = x, east = z, down = -y), "
                       "angles in degrees as roll, pitch, yaw in NED");
      } else {
        *object->mutable_pose_ned() = MakePoseProto({0, 0, 0}, RollPitchYaw{});
        report->Assume(path, e.line, "object " + stem + ".position", "not given: at the origin");
      }
      if (keys.count("radius")) {
        report->NotMapped(path, keys["radius"]->line, "object " + stem + ".radius",
                          ExactNumber(NeptuneNumber(*keys["radius"], path)) +
                              " (NEPTUNE's sphere of influence for obstacle detection): "
                              "Bathyray's sensors hit the mesh itself");
      }
    }
  }
  if (!have_world) ThrowImportError(path, 0, "no 'world< <FILE.wrl> ... >' block");
  result->scene.set_name(Stem(path));
}

}  // namespace

v1::Pose NeptuneWorldPose(const std::vector<double>& v) {
  const Eigen::Vector3d p_W = NedFromYUp(Eigen::Vector3d(v[0], v[1], v[2]));
  // + 0.0 turns -0 (from down = -y at y = 0) into 0 in the files.
  return MakePoseProto(p_W + Eigen::Vector3d::Zero(),
                       RollPitchYaw{v[3] * kDegToRad, v[4] * kDegToRad, v[5] * kDegToRad});
}

NeptuneUuv ImportNeptuneUuv(const std::string& path, const NeptuneOptions& options,
                            ImportReport* report) {
  const std::string text = ReadFileBytes(path);
  const std::vector<NeptuneEntry> entries = ParseNeptuneText(text, path);
  NeptuneUuv out;
  const NeptuneEntry* dynamic = nullptr;
  std::vector<v1::SensorConfig> sensors;
  std::set<std::string> seen;
  bool have_position = false;
  for (const NeptuneEntry& e : entries) {
    CheckNeptuneKey(e, {"dynamic", "model", "scale", "radius", "position", "sensor"},
                    "a .UUV file", path);
    if (e.key != "sensor" && !seen.insert(e.key).second) {
      ThrowImportError(path, e.line, e.key + " is given twice");
    }
    if (e.key == "dynamic") {
      dynamic = &e;
    } else if (e.key == "model") {
      report->NotMapped(path, e.line, "model",
                        Quoted(NeptuneWord(e, path)) + " (the robot's graphics): Bathyray's "
                        "VehicleSpec has no visual model");
    } else if (e.key == "scale") {
      report->NotMapped(path, e.line, "scale",
                        ExactNumber(NeptuneNumber(e, path)) + " (of the robot's graphics)");
    } else if (e.key == "radius") {
      report->NotMapped(path, e.line, "radius",
                        ExactNumber(NeptuneNumber(e, path)) + " (the robot's bounding sphere): "
                        "Bathyray's sensors use the scene's geometry");
    } else if (e.key == "position") {
      out.initial_pose_ned = NeptuneWorldPose(NeptuneNumbers(e, 6, path));
      have_position = true;
      report->Assume(path, e.line, "position",
                     "initial pose: x y z in NEPTUNE's world (VRML, y up: north = x, east = z, "
                     "down = -y), angles in degrees as roll, pitch, yaw in NED");
    } else {
      v1::SensorConfig sensor = ImportSensor(e, path, options, report);
      for (const auto& other : sensors) {
        if (other.name() == sensor.name()) {
          ThrowImportError(path, e.line, "sensor " + sensor.name() + " is defined twice");
        }
      }
      sensors.push_back(std::move(sensor));
    }
  }
  if (dynamic == nullptr) ThrowImportError(path, 0, "missing 'dynamic <FILE.dyn>'");
  const ResolvedFile dyn = ReadReferencedFile(std::filesystem::path(path).parent_path().string(),
                                              NeptuneWord(*dynamic, path), path, dynamic->line,
                                              "dynamic", report);
  out.vehicle = ImportNeptuneDyn(dyn.content, dyn.path, Stem(path), options, report);
  for (auto& s : sensors) *out.vehicle.add_sensors() = std::move(s);
  if (!have_position) {
    out.initial_pose_ned = MakePoseProto({0, 0, 0}, RollPitchYaw{});
    report->Assume(path, 0, "position", "not given: at the origin, level, heading north");
  }
  return out;
}

v1::VehicleSpec ImportNeptuneVehicleFile(const std::string& path, const NeptuneOptions& options,
                                         ImportReport* report) {
  if (LowercaseExtension(path) == ".uuv") return ImportNeptuneUuv(path, options, report).vehicle;
  return ImportNeptuneDyn(ReadFileBytes(path), path, Stem(path), options, report);
}

ImportResult ImportNeptune(const std::vector<std::string>& paths, const NeptuneOptions& options) {
  std::vector<std::string> files;
  for (const std::string& p : paths) {
    if (std::filesystem::is_directory(p)) {
      std::vector<std::string> found;
      for (const auto& entry : std::filesystem::directory_iterator(p)) {
        const std::string ext = LowercaseExtension(entry.path().string());
        if (entry.is_regular_file() && (ext == ".mon" || ext == ".uuv")) found.push_back(entry.path().string());
      }
      std::sort(found.begin(), found.end());
      if (found.empty()) throw std::invalid_argument(p + ": no .MON or .UUV file in this folder");
      files.insert(files.end(), found.begin(), found.end());
    } else {
      files.push_back(p);
    }
  }
  ImportResult result;
  std::string mon;
  std::vector<std::pair<v1::VehicleSpec, v1::Pose>> robots;
  for (const std::string& f : files) {
    const std::string ext = LowercaseExtension(f);
    if (ext == ".mon") {
      if (!mon.empty()) throw std::invalid_argument("two NEPTUNE worlds: " + mon + " and " + f);
      mon = f;
    } else if (ext == ".uuv") {
      NeptuneUuv uuv = ImportNeptuneUuv(f, options, &result.report);
      robots.emplace_back(std::move(uuv.vehicle), uuv.initial_pose_ned);
    } else if (ext == ".dyn") {
      robots.emplace_back(ImportNeptuneDyn(ReadFileBytes(f), f, Stem(f), options, &result.report),
                          MakePoseProto({0, 0, 0}, RollPitchYaw{}));
      result.report.Assume(f, 0, "position",
                           "a bare .DYN has no pose: the robot starts at the origin");
    } else {
      throw std::invalid_argument(f + ": not a NEPTUNE file (.MON, .UUV, .DYN or a project folder)");
    }
  }
  if (robots.empty()) throw std::invalid_argument("no NEPTUNE robot (.UUV or .DYN) among the inputs");
  result.scenario.set_name(mon.empty() ? robots.front().first.name() : Stem(mon));
  result.scenario.set_duration_s(kImportedDurationS);
  result.report.Assume(files.front(), 0, "duration",
                       "NEPTUNE runs until stopped: scenario duration_s = " +
                           ExactNumber(kImportedDurationS) + " s, no thruster commands");
  AddImportedVehicles(robots, &result);
  if (!mon.empty()) {
    ImportMon(mon, options, &result);
    result.scenario.set_scene_file(result.scene_file);
  } else {
    result.scene_file.clear();
  }
  return result;
}

}  // namespace bathyray
