// Imaging sonars against the bare Embree intersection of the same rays, in the same run,
// on 1 and 2 threads (issue 20's goals: FLS >= 200 frames/s, MSIS >= 5000 pings/s on
// 2 cores):
//   FLS: 256 beams x 20 deg vertical aperture (64 elevation strata, 65 rays a beam) x 512
//        bins of 0.1 m, tilted 20 deg down;
//   MSIS: one 2 x 25 deg beam (65 rays) a ping, 0.9 deg steps, 1024 bins of 0.05 m.
// Terrain: the suite's rough grid of BATHYRAY_BENCH_CELLS^2 cells (default 2001: 8 M
// triangles), pose bench::SuitePose. Items are rays; frames_per_s / pings_per_s count
// frames (per thread x threads with UseRealTime).
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <numbers>

#include "bench/bench_suite.h"
#include "proto/proto_conversions.h"
#include "render_server/acoustic/imaging_sonar.h"
#include "render_server/acoustic/scanning_sonar.h"

namespace bathyray {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

int BenchCells() { return bench::EnvBenchCells(); }
const Scene& BenchScene() { return bench::EnvBenchScene(); }

RigidTransform Pose() { return bench::SuitePose(BenchCells()); }

v1::SonarSignalSpec Signal(double frequency_hz) {
  v1::SonarSignalSpec signal = bench::SuiteSignal();
  signal.set_frequency_hz(frequency_hz);
  signal.set_tvg("40log");
  signal.set_speckle(true);
  return signal;
}

ImagingSonarParams FlsCase() {
  v1::ImagingSonarSpec spec;
  *spec.mutable_mount_body() = MakePoseProto(Eigen::Vector3d::Zero(), {0.0, -20.0 * kDeg, 0.0});
  spec.set_beam_count(256);
  spec.set_horizontal_aperture_rad(130.0 * kDeg);
  spec.mutable_horizontal()->set_beamwidth_rad(1.0 * kDeg);
  spec.mutable_vertical()->set_beamwidth_rad(20.0 * kDeg);
  spec.set_elevation_rays(64);
  spec.set_max_range_m(51.2);
  spec.set_range_resolution_m(0.1);
  *spec.mutable_signal() = Signal(900e3);
  return MakeImagingSonarParams(spec);
}

ScanningSonarParams MsisCase() {
  v1::ScanningSonarSpec spec;
  *spec.mutable_mount_body() = MakePoseProto(Eigen::Vector3d::Zero(), {0.0, 0.0, 0.0});
  spec.set_step_angle_rad(0.9 * kDeg);
  spec.mutable_horizontal()->set_beamwidth_rad(2.0 * kDeg);
  spec.mutable_vertical()->set_beamwidth_rad(25.0 * kDeg);
  spec.set_beam_tilt_rad(20.0 * kDeg);
  spec.set_elevation_rays(64);
  spec.set_max_range_m(51.2);
  spec.set_range_resolution_m(0.05);
  *spec.mutable_signal() = Signal(750e3);
  return MakeScanningSonarParams(spec);
}

void BM_FlsFrame(benchmark::State& state) {
  const Scene& scene = BenchScene();
  const ImagingSonarParams params = FlsCase();
  ImagingScratch scratch;
  v1::ImagingSonarResult result;
  uint64_t seed = state.thread_index() * 1000000ull, rays = 0;
  for (auto _ : state) {
    RenderImagingSonar(scene, Pose(), params, ++seed, 0.0, &scratch, &result);
    rays += result.rays_traced();
  }
  state.SetItemsProcessed(static_cast<int64_t>(rays));
  state.counters["frames_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()),
                                                      benchmark::Counter::kIsRate);
}
BENCHMARK(BM_FlsFrame)->Threads(1)->Threads(2)->UseRealTime();

// The same rays through rtcIntersect16 and nothing else.
void BM_FlsBareEmbree(benchmark::State& state) {
  const Scene& scene = BenchScene();
  const ImagingSonarParams params = FlsCase();
  ImagingScratch scratch;
  v1::ImagingSonarResult result;
  RenderImagingSonar(scene, Pose(), params, 1, 0.0, &scratch, &result);
  const std::vector<Eigen::Vector3f> directions = scratch.directions_W;
  const Eigen::Vector3f origin = ToEigen(result.sensor_pose_ned().position_m()).cast<float>();
  std::vector<RayHit> hits(directions.size());
  for (auto _ : state) {
    scene.bvh().IntersectFan(origin, directions, static_cast<float>(params.beams.max_range_m), hits);
    benchmark::DoNotOptimize(hits.data());
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * directions.size()));
  state.counters["frames_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()),
                                                      benchmark::Counter::kIsRate);
}
BENCHMARK(BM_FlsBareEmbree)->Threads(1)->Threads(2)->UseRealTime();

void BM_MsisPing(benchmark::State& state) {
  const Scene& scene = BenchScene();
  const ScanningSonarParams params = MsisCase();
  ImagingScratch scratch;
  v1::ScanningSonarResult result;
  uint64_t ping = state.thread_index() * 1000000ull, rays = 0;
  for (auto _ : state) {
    RenderScanningSonar(scene, Pose(), params, ping, ping, 0.0, &scratch, &result);
    ++ping;
    rays += result.rays_traced();
  }
  state.SetItemsProcessed(static_cast<int64_t>(rays));
  state.counters["pings_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()),
                                                     benchmark::Counter::kIsRate);
}
BENCHMARK(BM_MsisPing)->Threads(1)->Threads(2)->UseRealTime();

// One ping's rays (ping 0's; every ping has as many) through rtcIntersect16 alone.
void BM_MsisBareEmbree(benchmark::State& state) {
  const Scene& scene = BenchScene();
  const ScanningSonarParams params = MsisCase();
  ImagingScratch scratch;
  v1::ScanningSonarResult result;
  RenderScanningSonar(scene, Pose(), params, 0, 1, 0.0, &scratch, &result);
  const std::vector<Eigen::Vector3f> directions = scratch.directions_W;
  const Eigen::Vector3f origin = ToEigen(result.sensor_pose_ned().position_m()).cast<float>();
  std::vector<RayHit> hits(directions.size());
  for (auto _ : state) {
    scene.bvh().IntersectFan(origin, directions, static_cast<float>(params.beam.max_range_m), hits);
    benchmark::DoNotOptimize(hits.data());
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * directions.size()));
  state.counters["pings_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()),
                                                     benchmark::Counter::kIsRate);
}
BENCHMARK(BM_MsisBareEmbree)->Threads(1)->Threads(2)->UseRealTime();

}  // namespace
}  // namespace bathyray

BENCHMARK_MAIN();
