#include "dynamics_client/mission/imported_run.h"

#include <filesystem>
#include <stdexcept>

#include "dynamics_client/mission/scene_file.h"
#include "proto/message_file.h"
#include "proto/sibling_tool.h"
#include "proto/text_scan.h"

namespace bathyray {
namespace {

constexpr const char* kImportTool = "dynamics_client-import";

std::string FileName(const std::string& path) {
  return std::filesystem::path(path).filename().string();
}

// The tool's serialized answer to `mode PATH`.
std::string AskImportTool(const std::string& mode, const std::string& path) {
  const std::string tool = RequireSiblingTool(kImportTool, "run on " + path);
  std::string answer;
  const int code = RunToolCapture(tool, {tool, "import", mode, path}, &answer);
  if (code != 0) {
    throw std::runtime_error(path + ": " + kImportTool + " ended with code " +
                             std::to_string(code) + " before answering");
  }
  return answer;
}

}  // namespace

bool IsSubSimFile(const std::string& path) { return LowercaseExtension(path) == ".sub"; }

bool IsNeptuneVehicleFile(const std::string& path) {
  const std::string ext = LowercaseExtension(path);
  return ext == ".dyn" || ext == ".uuv";
}

bool IsNeptunePath(const std::string& path) {
  return std::filesystem::is_directory(path) || IsNeptuneVehicleFile(path) ||
         LowercaseExtension(path) == ".mon";
}

bool IsImportableScenario(const std::string& path) {
  return IsSubSimFile(path) || IsNeptunePath(path);
}

void ThrowImportFailure(const v1::ImportFailure& failure) {
  if (failure.invalid_argument()) throw std::invalid_argument(failure.message());
  throw std::runtime_error(failure.message());
}

RunSetup RunSetupFromImportedRun(const v1::ImportedRun& imported, const std::string& source) {
  RunSetup setup;
  setup.scenario = imported.scenario();
  const v1::Scenario& s = setup.scenario;
  for (int i = 0; i < imported.vehicles_size(); ++i) {
    VehicleSetup v;
    v.vehicle = imported.vehicles(i);
    if (s.vehicles_size() == 0) {
      v.name = v.vehicle.name();
      v.initial_pose_ned = s.has_initial_pose_ned() ? s.initial_pose_ned() : DefaultStartPose();
    } else {
      const v1::VehicleRun& run = s.vehicles(i);
      v.name = run.name();
      v.out_subdir = "vehicles/" + run.name();
      v.initial_pose_ned = run.initial_pose_ned();
    }
    v.sensors.assign(v.vehicle.sensors().begin(), v.vehicle.sensors().end());
    setup.vehicles.push_back(std::move(v));
  }
  if (!imported.has_scene()) {
    setup.scene = LoadSceneFile(DefaultScenePath());
  } else {
    setup.scene = imported.scene();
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

RunSetup LoadImportedRun(const std::string& path) {
  v1::ImportedRun imported;
  if (!imported.ParseFromString(AskImportTool("--emit-run", path))) {
    throw std::runtime_error(path + ": " + kImportTool + " gave an answer that is not an ImportedRun");
  }
  if (imported.has_failure()) ThrowImportFailure(imported.failure());
  return RunSetupFromImportedRun(imported, path);
}

v1::VehicleSpec LoadVehicleFileOrImport(const std::string& path) {
  if (!IsNeptuneVehicleFile(path)) {
    v1::VehicleSpec vehicle;
    LoadMessageFile(path, &vehicle);
    return vehicle;
  }
  v1::ImportedVehicle imported;
  if (!imported.ParseFromString(AskImportTool("--emit-vehicle", path))) {
    throw std::runtime_error(path + ": " + kImportTool + " gave an answer that is not an ImportedVehicle");
  }
  if (imported.has_failure()) ThrowImportFailure(imported.failure());
  return imported.vehicle();
}

}  // namespace bathyray
