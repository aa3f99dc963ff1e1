// The outcome of importing a NEPTUNE project or a SubSim simulation: Bathyray vehicle,
// scene and scenario messages, the terrain and mesh files the scene names, and the
// report of everything that did not map. WriteImport puts it in a folder; the run setup
// (import_run.h) flies it straight from memory.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "bathyray/v1/scenario.pb.h"
#include "bathyray/v1/scene.pb.h"
#include "bathyray/v1/vehicle.pb.h"
#include "dynamics_client/import/import_report.h"

namespace bathyray {

struct ImportedFile {
  std::string path;  // relative to the output folder, '/' separated
  std::string content;
};

struct ImportResult {
  // Names the vehicle files (vehicle_files) and the scene file (scene_file), relative
  // to the output folder; one vehicle uses the single-vehicle fields, several vehicles[].
  v1::Scenario scenario;
  std::vector<v1::VehicleSpec> vehicles;
  std::vector<std::string> vehicle_files;
  // Scene with every SceneFile's content filled and its name relative to the output
  // folder (terrain and meshes are also in files).
  v1::SceneDescription scene;
  std::string scene_file = "scene.json";
  std::vector<ImportedFile> files;
  ImportReport report;
};

// Writes DIR/scenario.json, the vehicle files, DIR/scene.json (file names only), the
// terrain and mesh files, and DIR/import_report.txt. Creates DIR. Throws
// std::runtime_error naming the path that cannot be written.
void WriteImport(const ImportResult& result, const std::string& dir);

// Protobuf JSON (proto field names, indented) of a message, as the files are written.
std::string MessageJson(const google::protobuf::Message& message);

// Reads `name` relative to `base_dir`; on a case-sensitive file system a name that
// differs only in case from one file there (NEPTUNE and SubSim ran on Windows: uris.dyn
// for URIS.DYN) is taken, with a note. Throws std::runtime_error "REFERRER:LINE: FIELD:
// no file NAME (looked in DIR)".
struct ResolvedFile {
  std::string path;
  std::string content;
};
ResolvedFile ReadReferencedFile(const std::string& base_dir, const std::string& name,
                                const std::string& referrer, int line, const std::string& field,
                                ImportReport* report);

// Adds the vehicles (with their start poses) to result: vehicles/STEM.json each, the
// single-vehicle scenario fields for one, vehicles[] (named by unique stems) for several.
void AddImportedVehicles(const std::vector<std::pair<v1::VehicleSpec, v1::Pose>>& vehicles,
                         ImportResult* result);

// "name" made safe as a file stem: letters, digits, '_' and '-' kept, others '_'.
std::string SafeStem(const std::string& name);

}  // namespace bathyray
