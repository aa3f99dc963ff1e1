// Echo-sounder ping cost against its ceiling: bare Embree intersection of the same
// rays (rtcIntersect16 packets over the same directions and the same BVH), in the same run.
// Report: ours_per_s vs bare_embree_per_s and their ratio (items = rays).
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>
#include <sstream>

#include "proto/frames.h"
#include "render_server/acoustic/cone_rays.h"
#include "render_server/acoustic/echo_sounder.h"
#include "render_server/scene/scene_builder.h"

namespace bathyray {
namespace {

// A rough 401 x 401 grid (320 k triangles), 2 m cells, 30 m +- 3 m deep.
const Scene& BenchScene() {
  static const std::shared_ptr<const Scene> scene = [] {
    const int cells = 401;
    std::ostringstream os;
    os << "ncols " << cells << "\nnrows " << cells << "\nxllcenter 0\nyllcenter 0\ncellsize 2\n";
    for (int r = 0; r < cells; ++r) {
      for (int c = 0; c < cells; ++c) {
        os << (c ? " " : "") << -30.0 + 3.0 * std::sin(0.05 * r) * std::cos(0.07 * c);
      }
      os << "\n";
    }
    v1::SceneDescription description;
    description.mutable_terrain()->mutable_file()->set_name("bench.asc");
    description.mutable_terrain()->mutable_file()->set_content(os.str());
    return BuildScene(description);
  }();
  return *scene;
}

EchoSounderParams Params(uint32_t rays) {
  EchoSounderParams p;
  p.X_BS = MakeTransform(Eigen::Vector3d::Zero(),
                         QuaternionFromRollPitchYaw({0, -std::numbers::pi / 2, 0}));
  p.cone_half_angle_rad = 10.0 * std::numbers::pi / 180.0;
  p.max_range_m = 100.0;
  p.range_resolution_m = 0.05;
  p.ray_count = rays;
  return p;
}

const RigidTransform kX_WB = MakeTransform({400.0, 400.0, 5.0}, Eigen::Quaterniond::Identity());

void BM_EchoSounderPing(benchmark::State& state) {
  const Scene& scene = BenchScene();
  const EchoSounderParams params = Params(static_cast<uint32_t>(state.range(0)));
  EchoSounderScratch scratch;
  v1::EchoSounderResult result;
  uint64_t seed = 0;
  for (auto _ : state) {
    RenderEchoSounder(scene, kX_WB, params, ++seed, 0.0, &scratch, &result);
    benchmark::DoNotOptimize(result.range_m());
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_EchoSounderPing)->Arg(256)->Arg(1024)->Arg(4096);

// The ceiling: the same rays through the same BVH, nothing else.
void BM_BareEmbreeSameRays(benchmark::State& state) {
  const Scene& scene = BenchScene();
  const EchoSounderParams params = Params(static_cast<uint32_t>(state.range(0)));
  const RigidTransform X_WS = kX_WB * params.X_BS;
  std::vector<Eigen::Vector3f> directions_S;
  GenerateConeRays(params.cone_half_angle_rad, params.ray_count, 1, &directions_S);
  std::vector<Eigen::Vector3f> directions_W;
  for (const auto& d : directions_S) directions_W.push_back(X_WS.linear().cast<float>() * d);
  const Eigen::Vector3f origin = X_WS.translation().cast<float>();
  std::vector<RayHit> hits(directions_W.size());
  for (auto _ : state) {
    scene.bvh().IntersectFan(origin, directions_W, 100.0f, hits);
    benchmark::DoNotOptimize(hits.data());
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_BareEmbreeSameRays)->Arg(256)->Arg(1024)->Arg(4096);

}  // namespace
}  // namespace bathyray

BENCHMARK_MAIN();
