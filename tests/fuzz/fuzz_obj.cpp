// libFuzzer target: Wavefront OBJ object meshes through ParseObjectMesh, the entry point
// BuildScene uses. The reader must throw SceneError naming the file, or return a mesh
// that meets the TriangleMesh contract (fuzz_support.h).
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "render_server/scene/object_mesh.h"
#include "render_server/scene/scene_error.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view content(reinterpret_cast<const char*>(data), size);
  constexpr std::string_view kFileName = "fuzz.obj";
  bathyray::fuzz::RunGuarded<bathyray::SceneError>(kFileName, [&] {
    bathyray::fuzz::CheckMesh(bathyray::ParseObjectMesh(content, kFileName), kFileName);
  });
  return 0;
}
