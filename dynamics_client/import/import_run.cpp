#include "dynamics_client/import/import_run.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>

#include "dynamics_client/import/neptune_import.h"
#include "dynamics_client/import/subsim_import.h"
#include "dynamics_client/mission/scene_file.h"
#include "proto/message_file.h"
#include "render_server/scene/text_scan.h"

namespace bathyray {
namespace {

void PrintReport(const std::string& source, const ImportReport& report) {
  std::fprintf(stderr, "dynamics_client: imported %s\n%s", source.c_str(), report.Format().c_str());
}

std::string FileName(const std::string& path) {
  return std::filesystem::path(path).filename().string();
}

}  // namespace

bool IsImportableScenario(const std::string& path) {
  return IsSubSimFile(path) || IsNeptunePath(path);
}

RunSetup RunSetupFromImport(const ImportResult& result, const std::string& source) {
  RunSetup setup;
  setup.scenario = result.scenario;
  const v1::Scenario& s = setup.scenario;
  for (size_t i = 0; i < result.vehicles.size(); ++i) {
    VehicleSetup v;
    v.vehicle = result.vehicles[i];
    if (s.vehicles_size() == 0) {
      v.name = v.vehicle.name();
      v.initial_pose_ned = s.has_initial_pose_ned() ? s.initial_pose_ned() : DefaultStartPose();
    } else {
      const v1::VehicleRun& run = s.vehicles(static_cast<int>(i));
      v.name = run.name();
      v.out_subdir = "vehicles/" + run.name();
      v.initial_pose_ned = run.initial_pose_ned();
    }
    v.sensors.assign(v.vehicle.sensors().begin(), v.vehicle.sensors().end());
    setup.vehicles.push_back(std::move(v));
  }
  if (result.scene_file.empty()) {
    setup.scene = LoadSceneFile(DefaultScenePath());
  } else {
    setup.scene = result.scene;
    // As LoadSceneFile sends them: only the file name travels.
    v1::SceneFile* terrain = setup.scene.mutable_terrain()->mutable_file();
    terrain->set_name(FileName(terrain->name()));
    for (auto& object : *setup.scene.mutable_objects()) {
      object.mutable_mesh()->set_name(FileName(object.mesh().name()));
    }
  }
  ValidateRunSetup(setup, source);
  return setup;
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

RunSetup LoadImportedRun(const std::string& path) {
  const ImportResult result =
      IsSubSimFile(path) ? ImportSubSim(path) : ImportNeptune(NeptuneInputs(path), {});
  PrintReport(path, result.report);
  return RunSetupFromImport(result, path);
}

v1::VehicleSpec LoadVehicleFileOrImport(const std::string& path) {
  v1::VehicleSpec vehicle;
  if (IsNeptuneVehicleFile(path)) {
    ImportReport report;
    vehicle = ImportNeptuneVehicleFile(path, {}, &report);
    PrintReport(path, report);
  } else {
    LoadMessageFile(path, &vehicle);
  }
  return vehicle;
}

}  // namespace bathyray
