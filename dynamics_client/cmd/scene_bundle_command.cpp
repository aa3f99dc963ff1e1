#include "dynamics_client/cmd/scene_bundle_command.h"

#include <fstream>
#include <stdexcept>

#include "dynamics_client/mission/scene_file.h"
#include "proto/scene_upload.h"

namespace bathyray {

SceneBundleFile WriteSceneBundle(const std::string& scene_path, const std::string& out_path) {
  const v1::SceneDescription scene = LoadSceneFile(scene_path);
  if (std::string error = FindFileWithoutContent(scene); !error.empty()) {
    throw std::invalid_argument(scene_path + ": " + error);
  }
  SceneBundleFile bundle;
  bundle.scene_id = ComputeSceneId(scene);
  const std::string bytes = scene.SerializeAsString();
  bundle.bytes = bytes.size();
  std::ofstream out(out_path, std::ios::binary);
  out << bytes;
  out.close();
  if (!out) throw std::runtime_error("--out " + out_path + ": cannot write");
  return bundle;
}

}  // namespace bathyray
