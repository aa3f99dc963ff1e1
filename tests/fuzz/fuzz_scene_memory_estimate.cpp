// libFuzzer target: the scene memory estimate against what a build really allocates.
// The first byte picks the file's format (ESRI ASCII, PNG + fixed sidecar, XYZ, or an
// OBJ/PLY/OFF object on a small fixed seabed); the rest is the file. As the scene store
// does, the scene is estimated first and built only when its estimate is admitted (here:
// at most kBudgetBytes). For every accepted input:
//   - the estimate's vertex and triangle counts are >= the built scene's;
//   - its held bytes are >= what the scene reports holding (Scene::memory_bytes);
//   - its build bytes are >= the peak of heap bytes live during the build, measured with
//     the sanitizer allocator's hooks, less kSlackBytes (4 KiB: a few small fixed-size
//     allocations; what the libraries allocate once per process, about 600 KiB, is paid
//     by a warm-up build of each format before the first measurement). Embree builds
//     its BVH in memory it maps itself, which the hooks do not see: this checks the
//     readers', CGAL's and the meshes' share (Embree's is measured in scene.h);
//   - and within kFactor of that peak (plus kSlackBytes): the estimate counts every grid
//     cell as data and every polygon corner as a triangle, so a grid that is mostly holes
//     is estimated far above its mesh, but its build still allocates every cell (grid,
//     vertex index, decoded image: about 10 of the estimate's ~300 B per cell).
// Full files are checked much tighter (within 25 %) by scene_memory_estimate_test.cpp.
#include <sanitizer/allocator_interface.h>

#include <atomic>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "render_server/scene/scene_builder.h"
#include "render_server/scene/scene_error.h"
#include "render_server/scene/scene_memory_estimate.h"
#include "tests/fuzz/fuzz_support.h"

namespace {

constexpr uint64_t kBudgetBytes = 256ull << 20;
constexpr uint64_t kSlackBytes = 4u << 10;
constexpr double kFactor = 64.0;

std::atomic<int64_t> live_bytes{0};
std::atomic<int64_t> peak_bytes{0};

void OnMalloc(const volatile void*, size_t size) {
  const int64_t now = live_bytes.fetch_add(static_cast<int64_t>(size)) + static_cast<int64_t>(size);
  int64_t peak = peak_bytes.load();
  while (now > peak && !peak_bytes.compare_exchange_weak(peak, now)) {
  }
}

void OnFree(const volatile void* pointer) {
  live_bytes.fetch_sub(static_cast<int64_t>(__sanitizer_get_allocated_size(const_cast<const void*>(pointer))));
}

const bool kHooksInstalled = [] {
  __sanitizer_install_malloc_and_free_hooks(OnMalloc, OnFree);
  return true;
}();

constexpr std::string_view kSidecar = "cell_size_m: 2\nelevation_scale_m: -0.01\nnodata_value: 0\n";
constexpr std::string_view kSeabed = "ncols 3\nnrows 3\nxllcenter 0\nyllcenter 0\ncellsize 4\n-20 -20 -20\n-20 -20 -20\n-20 -20 -20\n";

bathyray::v1::SceneDescription SceneFor(uint8_t format, std::string_view content, std::string* name) {
  static constexpr const char* kTerrainNames[] = {"fuzz.asc", "fuzz.png", "fuzz.xyz"};
  static constexpr const char* kObjectNames[] = {"fuzz.obj", "fuzz.ply", "fuzz.off"};
  bathyray::v1::SceneDescription scene;
  bathyray::v1::SceneFile* terrain = scene.mutable_terrain()->mutable_file();
  const int kind = format % 6;
  if (kind < 3) {
    *name = kTerrainNames[kind];
    terrain->set_name(*name);
    terrain->set_content(std::string(content));
    if (kind == 1) terrain->set_sidecar_content(std::string(kSidecar));
  } else {
    *name = kObjectNames[kind - 3];
    terrain->set_name("seabed.asc");
    terrain->set_content(std::string(kSeabed));
    bathyray::v1::SceneObject* object = scene.add_objects();
    object->set_id(1);
    object->mutable_mesh()->set_name(*name);
    object->mutable_mesh()->set_content(std::string(content));
    object->mutable_pose_ned()->mutable_orientation()->set_w(1.0);
  }
  return scene;
}

// A small valid file of each format, for the warm-up.
std::string WarmUpContent(uint8_t format) {
  static const std::string kPng = [] {
    std::vector<uchar> bytes;
    cv::imencode(".png", cv::Mat(2, 2, CV_16UC1, cv::Scalar(1000)), bytes);
    return std::string(bytes.begin(), bytes.end());
  }();
  switch (format % 6) {
    case 0: return std::string(kSeabed);
    case 1: return kPng;
    case 2: return "0 0 -20\n10 0 -20\n0 10 -20\n10 10 -21\n";
    case 3: return "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
    case 4: return "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                   "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
    default: return "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1 || !kHooksInstalled) return 0;
  std::string name;
  const bathyray::v1::SceneDescription scene =
      SceneFor(data[0], std::string_view(reinterpret_cast<const char*>(data) + 1, size - 1), &name);
  if (!bathyray::ValidateSceneDescription(scene).empty()) return 0;
  bathyray::SceneMemoryEstimate estimate;
  try {
    estimate = bathyray::EstimateSceneMemory(scene, 0);
  } catch (const bathyray::SceneError& e) {
    bathyray::fuzz::CheckErrorMessage(e.what(), name);
    return 0;
  }
  if (std::max(estimate.build_bytes, estimate.held_bytes) > kBudgetBytes) return 0;  // refused

  static const bool warmed_up = [] {
    // What the readers and Embree allocate once per process is not the scene's.
    for (uint8_t format = 0; format < 6; ++format) {
      std::string ignored;
      try {
        bathyray::BuildScene(SceneFor(format, WarmUpContent(format), &ignored));
      } catch (const std::exception&) {
      }
    }
    return true;
  }();
  (void)warmed_up;
  std::shared_ptr<const bathyray::Scene> built;
  const int64_t before = live_bytes.load();
  peak_bytes.store(before);
  try {
    built = bathyray::BuildScene(scene);
  } catch (const bathyray::SceneError&) {
    return 0;
  } catch (const bathyray::SceneInputError&) {
    return 0;
  }
  const double actual_peak = static_cast<double>(peak_bytes.load() - before);
  const auto& info = built->info();
  if (estimate.vertices < info.vertex_count() || estimate.triangles < info.triangle_count()) {
    bathyray::fuzz::Finding("estimate of " + std::to_string(estimate.vertices) + " vertices, " +
                            std::to_string(estimate.triangles) + " triangles is below the built " +
                            std::to_string(info.vertex_count()) + ", " + std::to_string(info.triangle_count()));
  }
  if (estimate.held_bytes < built->memory_bytes()) {
    bathyray::fuzz::Finding("held estimate " + std::to_string(estimate.held_bytes) + " B is below the scene's " +
                            std::to_string(built->memory_bytes()) + " B");
  }
  if (static_cast<double>(estimate.build_bytes) + static_cast<double>(kSlackBytes) < actual_peak) {
    bathyray::fuzz::Finding("build estimate " + std::to_string(estimate.build_bytes) + " B is below the build's peak " +
                            std::to_string(static_cast<uint64_t>(actual_peak)) + " B");
  }
  if (static_cast<double>(estimate.build_bytes) > kFactor * actual_peak + static_cast<double>(kSlackBytes)) {
    bathyray::fuzz::Finding("build estimate " + std::to_string(estimate.build_bytes) + " B is over " +
                            std::to_string(kFactor) + " x the build's peak " +
                            std::to_string(static_cast<uint64_t>(actual_peak)) + " B");
  }
  return 0;
}
