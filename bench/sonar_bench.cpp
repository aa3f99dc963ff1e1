// Side-scan and multibeam pings against the bare Embree intersection of the same rays,
// in the same run, on 1 and 2 threads:
//   side-scan: 2 x 2048 samples at 75 m range;
//   multibeam: 512 beams x 114 rays at 60 m range (DAVE's heaviest published case).
// Terrain: a rough grid of BATHYRAY_BENCH_CELLS^2 cells (default 2001: 8 M triangles).
// Items are rays; the ratio ours / bare shows the cost of the sonar model.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdlib>

#include "proto/frames.h"
#include "proto/proto_conversions.h"
#include "render_server/acoustic/multibeam.h"
#include "render_server/acoustic/side_scan.h"
#include "bench/bench_suite.h"

namespace bathyray {
namespace {

int BenchCells() { return bench::EnvBenchCells(); }
const Scene& BenchScene() { return bench::EnvBenchScene(); }

RigidTransform Pose() { return bench::SuitePose(BenchCells()); }

// The suite's side-scan case and its 512-beam x 114-ray multibeam (bench_suite.h).
SideScanParams SideScanCase() { return bench::SideScanCase(bench::kWorkloads[1]); }

MultibeamParams MultibeamCase() {
  return bench::MultibeamCase({"mbes_512x114_60m", bench::Workload::kMultibeam, 512, 114});
}

void BM_SideScanPing(benchmark::State& state) {
  const Scene& scene = BenchScene();
  const SideScanParams params = SideScanCase();
  SideScanScratch scratch;
  v1::SideScanResult result;
  uint64_t seed = state.thread_index() * 1000000ull, rays = 0;
  for (auto _ : state) {
    RenderSideScan(scene, Pose(), params, ++seed, 0.0, &scratch, &result);
    rays += result.rays_traced();
  }
  state.SetItemsProcessed(static_cast<int64_t>(rays));
  state.counters["pings_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()),
                                                     benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SideScanPing)->Threads(1)->Threads(2)->UseRealTime();

// The same rays (one channel's, twice) through rtcIntersect16 and nothing else.
void BM_SideScanBareEmbree(benchmark::State& state) {
  const Scene& scene = BenchScene();
  const SideScanParams params = SideScanCase();
  SideScanScratch scratch;
  v1::SideScanResult result;
  RenderSideScan(scene, Pose(), params, 1, 0.0, &scratch, &result);
  const std::vector<Eigen::Vector3f> directions = scratch.directions_W;
  const Eigen::Vector3f origin = ToEigen(result.starboard_pose_ned().position_m()).cast<float>();
  std::vector<RayHit> hits(directions.size());
  for (auto _ : state) {
    for (int channel = 0; channel < 2; ++channel) {
      scene.bvh().IntersectFan(origin, directions, 75.0f, hits);
    }
    benchmark::DoNotOptimize(hits.data());
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * 2 * directions.size()));
  state.counters["pings_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()),
                                                     benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SideScanBareEmbree)->Threads(1)->Threads(2)->UseRealTime();

void BM_MultibeamPing(benchmark::State& state) {
  const Scene& scene = BenchScene();
  const MultibeamParams params = MultibeamCase();
  MultibeamScratch scratch;
  v1::MultibeamResult result;
  uint64_t seed = state.thread_index() * 1000000ull;
  for (auto _ : state) RenderMultibeam(scene, Pose(), params, ++seed, 0.0, &scratch, &result);
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * 512 * 114));
  state.counters["pings_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()),
                                                     benchmark::Counter::kIsRate);
}
BENCHMARK(BM_MultibeamPing)->Threads(1)->Threads(2)->UseRealTime();

void BM_MultibeamBareEmbree(benchmark::State& state) {
  const Scene& scene = BenchScene();
  const MultibeamParams params = MultibeamCase();
  MultibeamScratch scratch;
  v1::MultibeamResult result;
  RenderMultibeam(scene, Pose(), params, 1, 0.0, &scratch, &result);
  const std::vector<Eigen::Vector3f> directions = scratch.directions_W;
  const Eigen::Vector3f origin = ToEigen(result.sensor_pose_ned().position_m()).cast<float>();
  std::vector<RayHit> hits(directions.size());
  for (auto _ : state) {
    scene.bvh().IntersectFan(origin, directions, 60.0f, hits);
    benchmark::DoNotOptimize(hits.data());
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * directions.size()));
  state.counters["pings_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()),
                                                     benchmark::Counter::kIsRate);
}
BENCHMARK(BM_MultibeamBareEmbree)->Threads(1)->Threads(2)->UseRealTime();

}  // namespace
}  // namespace bathyray

BENCHMARK_MAIN();
