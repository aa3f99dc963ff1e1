// From a scene description to a Scene: resolve file references, validate, hash,
// parse the terrain and object files, place the objects, build the BVH.
//
// Errors: SceneInputError (the description or a file is wrong: INVALID_ARGUMENT),
// SceneFileMissing (a named server-side file does not exist: NOT_FOUND). File
// parsers throw SceneError naming file and line; BuildScene passes them on.
#pragma once

#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>

#include "bathyray/v1/scene.pb.h"
#include "proto/scene_upload.h"
#include "render_server/scene/scene.h"

namespace bathyray {

class SceneInputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class SceneFileMissing : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Fills in the content of every file given by name only, read from terrains_dir.
// Names must be relative, stay inside terrains_dir and hold no control characters
// (SceneInputError otherwise). An empty terrains_dir means the server serves no files:
// every file must come with its content.
void ResolveSceneFiles(const std::filesystem::path& terrains_dir, v1::SceneDescription* scene);

// Parses and builds. `scene` must be resolved and valid. Throws SceneInputError naming
// the mesh file when an object's scale and pose put a vertex beyond the float range.
// With a material map the seabed becomes one mesh per material present
// (SplitSeabedByMaterial, material_map.h; SceneInputError for a bad map cell), else
// one mesh named after the terrain file. Seabed meshes come first, object id 0.
std::shared_ptr<const Scene> BuildScene(const v1::SceneDescription& scene);

}  // namespace bathyray
