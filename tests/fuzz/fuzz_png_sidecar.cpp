// libFuzzer target: the YAML sidecar of a PNG heightmap, through LoadTerrainMesh with a
// fixed, valid 16-bit 5 x 4 PNG. The loader must throw SceneError naming the sidecar (or
// the PNG), or return a mesh that meets the TriangleMesh contract (fuzz_support.h).
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "render_server/scene/scene_error.h"
#include "render_server/scene/terrain_loader.h"
#include "tests/fuzz/fuzz_support.h"

namespace {

std::string MakePng() {
  cv::Mat counts(4, 5, CV_16UC1);
  for (int r = 0; r < counts.rows; ++r) {
    for (int c = 0; c < counts.cols; ++c) counts.at<uint16_t>(r, c) = static_cast<uint16_t>(1000 * r + 7 * c);
  }
  std::vector<uchar> bytes;
  if (!cv::imencode(".png", counts, bytes)) bathyray::fuzz::Finding("cv::imencode failed for the fixed PNG");
  return std::string(bytes.begin(), bytes.end());
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string kPng = MakePng();
  const std::string_view sidecar(reinterpret_cast<const char*>(data), size);
  constexpr std::string_view kFileName = "fuzz.png";
  bathyray::fuzz::RunGuarded<bathyray::SceneError>(kFileName, [&] {
    bathyray::fuzz::CheckMesh(bathyray::LoadTerrainMesh(kFileName, kPng, sidecar, bathyray::GridPlacement{}),
                              kFileName);
  });
  return 0;
}
