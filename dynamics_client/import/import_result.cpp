#include "dynamics_client/import/import_result.h"

#include <cctype>
#include <filesystem>
#include <fstream>
#include <set>
#include <stdexcept>

#include <google/protobuf/util/json_util.h>

#include "proto/message_file.h"

namespace bathyray {
namespace {

void WriteText(const std::filesystem::path& path, const std::string& content) {
  std::filesystem::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary);
  out << content;
  out.close();
  if (!out) throw std::runtime_error(path.string() + ": cannot be written");
}

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

}  // namespace

std::string MessageJson(const google::protobuf::Message& message) {
  google::protobuf::util::JsonPrintOptions options;
  options.add_whitespace = true;
  options.preserve_proto_field_names = true;
  std::string json;
  const auto status = google::protobuf::util::MessageToJsonString(message, &json, options);
  if (!status.ok()) throw std::runtime_error("cannot print " + message.GetTypeName() + " as JSON");
  return json;
}

void WriteImport(const ImportResult& result, const std::string& dir) {
  const std::filesystem::path out(dir);
  std::filesystem::create_directories(out);
  for (size_t i = 0; i < result.vehicles.size(); ++i) {
    WriteText(out / result.vehicle_files[i], MessageJson(result.vehicles[i]));
  }
  v1::SceneDescription scene = result.scene;
  scene.mutable_terrain()->mutable_file()->clear_content();
  scene.mutable_terrain()->mutable_file()->clear_sidecar_content();
  for (auto& object : *scene.mutable_objects()) object.mutable_mesh()->clear_content();
  WriteText(out / result.scene_file, MessageJson(scene));
  for (const ImportedFile& f : result.files) WriteText(out / f.path, f.content);
  WriteText(out / "scenario.json", MessageJson(result.scenario));
  WriteText(out / "import_report.txt", result.report.Format());
}

ResolvedFile ReadReferencedFile(const std::string& base_dir, const std::string& name,
                                const std::string& referrer, int line, const std::string& field,
                                ImportReport* report) {
  std::string normal = name;
  for (char& c : normal) {
    if (c == '\\') c = '/';
  }
  const std::filesystem::path base(base_dir.empty() ? "." : base_dir);
  std::filesystem::path path = std::filesystem::path(normal).is_absolute()
                                   ? std::filesystem::path(normal)
                                   : (base / normal).lexically_normal();
  if (!std::filesystem::is_regular_file(path)) {
    // Match each missing component case-insensitively.
    std::filesystem::path found = path.is_absolute() ? path.root_path() : std::filesystem::path();
    const std::filesystem::path relative = path.is_absolute() ? path.relative_path() : path;
    bool ok = true;
    for (const auto& part : relative) {
      const std::filesystem::path probe = found.empty() ? part : found / part;
      if (std::filesystem::exists(probe)) {
        found = probe;
        continue;
      }
      bool matched = false;
      const std::filesystem::path parent = found.empty() ? std::filesystem::path(".") : found;
      std::error_code ec;
      for (const auto& entry : std::filesystem::directory_iterator(parent, ec)) {
        if (Lower(entry.path().filename().string()) == Lower(part.string())) {
          found = found.empty() ? entry.path().filename() : found / entry.path().filename();
          matched = true;
          break;
        }
      }
      if (!matched) {
        ok = false;
        break;
      }
    }
    if (!ok || !std::filesystem::is_regular_file(found)) {
      ThrowImportError(referrer, line, field, ": no file '", name, "' (looked in ", base.string(),
                       ")");
    }
    report->Assume(referrer, line, field,
                   Quoted(name) + " found as '" + found.string() + "' (names compared ignoring case)");
    path = found;
  }
  return {path.string(), ReadFileBytes(path.string())};
}

void AddImportedVehicles(const std::vector<std::pair<v1::VehicleSpec, v1::Pose>>& vehicles,
                         ImportResult* result) {
  std::set<std::string> used;
  for (const auto& [vehicle, pose] : vehicles) {
    std::string stem = SafeStem(vehicle.name());
    for (int k = 2; used.count(stem); ++k) stem = SafeStem(vehicle.name()) + "_" + std::to_string(k);
    used.insert(stem);
    result->vehicles.push_back(vehicle);
    result->vehicle_files.push_back("vehicles/" + stem + ".json");
    if (vehicles.size() == 1) {
      result->scenario.set_vehicle_file(result->vehicle_files.back());
      *result->scenario.mutable_initial_pose_ned() = pose;
    } else {
      v1::VehicleRun* run = result->scenario.add_vehicles();
      run->set_name(stem);
      run->set_vehicle_file(result->vehicle_files.back());
      *run->mutable_initial_pose_ned() = pose;
    }
  }
}

std::string SafeStem(const std::string& name) {
  std::string out;
  for (char c : name) {
    out += (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-') ? c : '_';
  }
  return out.empty() ? "unnamed" : out;
}

}  // namespace bathyray
