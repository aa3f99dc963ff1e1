// libFuzzer target: a binary v1::SceneDescription (as LoadScene receives it), through what
// SceneStore::Load does before it caches: ResolveSceneFiles (no --terrains directory),
// ValidateSceneDescription, ComputeSceneId and, for a valid description, BuildScene.
//   - Validation returns "" or a message naming a field ("scene...."), in UTF-8.
//   - BuildScene throws SceneError or SceneInputError naming one of the scene's files
//     (SceneInputError for an unresolved file names the field "scene....") or builds a
//     scene whose meshes meet the TriangleMesh contract and whose bounds are finite.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <typeinfo>

#include <google/protobuf/stubs/logging.h>

#include "bathyray/v1/scene.pb.h"
#include "render_server/scene/scene_builder.h"
#include "render_server/scene/scene_error.h"
#include "tests/fuzz/fuzz_support.h"

namespace {

using bathyray::fuzz::Finding;

// The message must start with a file name of the scene or with "scene.".
void CheckBuildError(const bathyray::v1::SceneDescription& scene, std::string_view message) {
  if (!bathyray::fuzz::IsUtf8(message)) Finding("BuildScene error is not UTF-8: " + std::string(message));
  const auto starts_with = [&](std::string_view prefix) {
    return !prefix.empty() && message.substr(0, prefix.size()) == prefix;
  };
  if (starts_with("scene.") || starts_with(scene.terrain().file().name())) return;
  for (const bathyray::v1::SceneObject& object : scene.objects()) {
    if (starts_with(object.mesh().name())) return;
  }
  Finding("BuildScene error names no file of the scene: " + std::string(message));
}

void CheckScene(const bathyray::Scene& built) {
  for (const bathyray::SceneMesh& mesh : built.meshes()) bathyray::fuzz::CheckMesh(mesh.mesh_W, mesh.name);
  const bathyray::v1::SceneInfo& info = built.info();
  for (const bathyray::v1::Vector3* v : {&info.bounds_min_ned_m(), &info.bounds_max_ned_m()}) {
    if (!std::isfinite(v->x()) || !std::isfinite(v->y()) || !std::isfinite(v->z())) {
      Finding("scene bounds are not finite: " + info.ShortDebugString());
    }
  }
}

}  // namespace

// protobuf logs every string field that is not UTF-8 as it refuses the message; at
// thousands of inputs a second that is only noise.
extern "C" int LLVMFuzzerInitialize(int*, char***) {
  google::protobuf::SetLogHandler(nullptr);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  bathyray::v1::SceneDescription scene;
  if (!scene.ParseFromArray(data, static_cast<int>(size))) return 0;
  try {
    bathyray::ResolveSceneFiles({}, &scene);
  } catch (const bathyray::SceneInputError& e) {
    bathyray::fuzz::CheckErrorMessage(e.what(), "scene.");
    return 0;
  }
  const std::string error = bathyray::ValidateSceneDescription(scene);
  if (!error.empty()) {
    bathyray::fuzz::CheckErrorMessage(error, "scene.");
    return 0;
  }
  const std::string id = bathyray::ComputeSceneId(scene);
  if (id.size() != 64 || id.find_first_not_of("0123456789abcdef") != std::string::npos) {
    Finding("scene id is not 64 lower-case hex digits: " + id);
  }
  try {
    const std::shared_ptr<const bathyray::Scene> built = bathyray::BuildScene(scene);
    CheckScene(*built);
  } catch (const bathyray::SceneError& e) {
    CheckBuildError(scene, e.what());
  } catch (const bathyray::SceneInputError& e) {
    CheckBuildError(scene, e.what());
  } catch (const std::exception& e) {
    Finding(std::string("BuildScene threw an undocumented ") + typeid(e).name() + ": " + e.what());
  }
  return 0;
}
