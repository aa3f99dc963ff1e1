#include "dynamics_client/import/import_run.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>

#include "dynamics_client/import/neptune_import.h"
#include "dynamics_client/import/subsim_import.h"
#include "dynamics_client/mission/imported_run.h"
#include "proto/text_scan.h"

namespace bathyray {
namespace {

void PrintReport(const std::string& source, const ImportReport& report) {
  std::fprintf(stderr, "dynamics_client: imported %s\n%s", source.c_str(), report.Format().c_str());
}

}  // namespace

v1::ImportedRun ImportedRunFromResult(const ImportResult& result) {
  v1::ImportedRun imported;
  *imported.mutable_scenario() = result.scenario;
  for (const v1::VehicleSpec& vehicle : result.vehicles) *imported.add_vehicles() = vehicle;
  if (!result.scene_file.empty()) {
    *imported.mutable_scene() = result.scene;
  }
  return imported;
}

RunSetup RunSetupFromImport(const ImportResult& result, const std::string& source) {
  return RunSetupFromImportedRun(ImportedRunFromResult(result), source);
}

// A .MON flies with the robots (.UUV) beside it; a folder is a whole project.
static std::vector<std::string> NeptuneInputs(const std::string& path) {
  std::vector<std::string> inputs{path};
  const std::filesystem::path p(path);
  if (LowercaseExtension(path) != ".mon") return inputs;
  std::vector<std::string> robots;
  const std::filesystem::path dir = p.parent_path().empty() ? "." : p.parent_path();
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.is_regular_file() && LowercaseExtension(entry.path().string()) == ".uuv") {
      robots.push_back(entry.path().string());
    }
  }
  std::sort(robots.begin(), robots.end());
  inputs.insert(inputs.end(), robots.begin(), robots.end());
  return inputs;
}

v1::ImportedRun ImportForRun(const std::string& path) {
  const ImportResult result =
      IsSubSimFile(path) ? ImportSubSim(path) : ImportNeptune(NeptuneInputs(path), {});
  PrintReport(path, result.report);
  return ImportedRunFromResult(result);
}

v1::VehicleSpec ImportVehicleForRun(const std::string& path) {
  ImportReport report;
  v1::VehicleSpec vehicle = ImportNeptuneVehicleFile(path, {}, &report);
  PrintReport(path, report);
  return vehicle;
}

}  // namespace bathyray
