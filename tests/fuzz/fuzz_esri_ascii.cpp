// libFuzzer target: ESRI ASCII grids (esri_ascii_grid.h) through LoadTerrainMesh, the entry point BuildScene uses.
// The loader must throw SceneError naming the file, or return a mesh that meets the
// TriangleMesh contract (fuzz_support.h).
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "render_server/scene/scene_error.h"
#include "render_server/scene/terrain_loader.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view content(reinterpret_cast<const char*>(data), size);
  constexpr std::string_view kFileName = "fuzz.asc";
  bathyray::fuzz::RunGuarded<bathyray::SceneError>(kFileName, [&] {
    bathyray::fuzz::CheckMesh(bathyray::LoadTerrainMesh(kFileName, content, "", bathyray::GridPlacement{}),
                              kFileName);
  });
  return 0;
}
