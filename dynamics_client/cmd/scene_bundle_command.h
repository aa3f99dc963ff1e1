// `dynamics_client bundle --scene FILE --out BUNDLE`: the scene as a render service
// receives it, for clients that do not read scene files themselves (the Python package):
// the SceneDescription with every file's bytes inline (binary protobuf, as UploadScene's
// chunks carry it) and its content id (SHA-256, proto/scene_upload.h).
#pragma once

#include <string>

namespace bathyray {

struct SceneBundleFile {
  std::string scene_id;
  size_t bytes = 0;
};

// Reads scene_path (a scene file or a bare terrain) and writes its bundle to out_path.
// Throws std::invalid_argument naming the file and field for a bad scene,
// std::runtime_error when out_path cannot be written.
SceneBundleFile WriteSceneBundle(const std::string& scene_path, const std::string& out_path);

}  // namespace bathyray
