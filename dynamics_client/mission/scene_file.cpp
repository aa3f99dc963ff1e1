#include "dynamics_client/mission/scene_file.h"

#include <filesystem>
#include <stdexcept>

#include "proto/message_file.h"
#include "proto/text_scan.h"

namespace bathyray {
namespace {


void ReadInto(const std::filesystem::path& base_dir, v1::SceneFile* file, const std::string& field,
              const std::string& scene_path) {
  if (file->name().empty()) throw std::runtime_error(scene_path + ": " + field + ".name must be set");
  if (!file->content().empty()) return;
  const std::filesystem::path full = base_dir / file->name();
  file->set_content(ReadFileBytes(full.string()));
  if (LowercaseExtension(full.string()) == ".png" && file->sidecar_content().empty()) {
    file->set_sidecar_content(ReadFileBytes(full.string() + ".yaml"));
  }
  // Only the name (for its extension and messages) travels, not the client's path.
  file->set_name(full.filename().string());
}

}  // namespace

v1::SceneDescription LoadSceneFile(const std::string& path) {
  const std::filesystem::path scene_path(path);
  const std::string ext = LowercaseExtension(scene_path.string());
  v1::SceneDescription scene;
  if (ext == ".yaml" || ext == ".yml" || ext == ".json") {
    LoadMessageFile(path, &scene);
    const std::filesystem::path base = scene_path.parent_path();
    ReadInto(base, scene.mutable_terrain()->mutable_file(), "terrain.file", path);
    if (scene.terrain().has_material_map()) {
      ReadInto(base, scene.mutable_terrain()->mutable_material_map()->mutable_file(),
               "terrain.material_map.file", path);
    }
    for (int i = 0; i < scene.objects_size(); ++i) {
      ReadInto(base, scene.mutable_objects(i)->mutable_mesh(),
               "objects[" + std::to_string(i) + "].mesh", path);
    }
    if (scene.name().empty()) scene.set_name(scene_path.stem().string());
  } else {
    scene.set_name(scene_path.stem().string());
    v1::SceneFile* file = scene.mutable_terrain()->mutable_file();
    file->set_name(scene_path.filename().string());
    ReadInto(scene_path.parent_path(), file, "terrain.file", path);
  }
  return scene;
}

}  // namespace bathyray
