// The benchmark suite's acoustic workloads (bench_suite.h) with our renderers and with
// their ceiling, bare Embree rtcIntersect16 of the same rays through the same BVH, on
// every terrain size and thread count; plus the scene build (Embree BVH) time and the
// resident memory it adds, per terrain size. embree_fresh: bare Embree over eight pings'
// rays in rotation (fresh rays every ping, as the renderers trace), in the raw JSON only.
//
// Run by scripts/bench.sh; flags after Google Benchmark's: --cells=501,1001,2001
// --threads=1,2 --build_repetitions=3. One iteration is one ping (real time), so the
// rate is pings/s summed over threads.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <tuple>
#include <iostream>

#include "bench/bench_suite.h"

namespace bathyray::bench {
namespace {

// The terrain of the benchmark running now: one at a time, built on first use.
class SceneCache {
 public:
  const Scene& Get(int cells) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (cells_ != cells || !scene_) Rebuild(cells);
    return *scene_;
  }

  // Drops the current scene and builds the n-cell one; returns the build's time and RSS delta.
  std::pair<double, double> MeasuredBuild(int cells) {
    std::lock_guard<std::mutex> lock(mutex_);
    scene_.reset();
    TriangleMesh mesh = MakeTerrainMesh(cells);
    TrimHeap();
    const uint64_t rss0 = ResidentBytes();
    const auto t0 = std::chrono::steady_clock::now();
    scene_ = MakeTerrainScene(std::move(mesh));
    const auto t1 = std::chrono::steady_clock::now();
    const uint64_t rss1 = ResidentBytes();
    cells_ = cells;
    return {std::chrono::duration<double>(t1 - t0).count(),
            (static_cast<double>(rss1) - static_cast<double>(rss0)) / (1024.0 * 1024.0)};
  }

 private:
  void Rebuild(int cells) {
    scene_.reset();
    TrimHeap();
    scene_ = MakeTerrainScene(MakeTerrainMesh(cells));
    cells_ = cells;
  }

  std::mutex mutex_;
  int cells_ = 0;
  std::unique_ptr<Scene> scene_;
};

SceneCache& Scenes() {
  static SceneCache cache;
  return cache;
}

void SetPingCounters(benchmark::State& state, uint64_t rays_per_ping, int cells) {
  state.counters["rays_per_ping"] = ThreadAverage(static_cast<double>(rays_per_ping));
  state.counters["triangles"] = ThreadAverage(static_cast<double>(TriangleCount(cells)));
  state.counters["pings_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()),
                                                     benchmark::Counter::kIsRate);
}

void BuildScene(benchmark::State& state, int cells) {
  double build_s = 0.0, rss_mb = 0.0;
  for (auto _ : state) {
    std::tie(build_s, rss_mb) = Scenes().MeasuredBuild(cells);
    state.SetIterationTime(build_s);
  }
  state.counters["build_s"] = build_s;
  state.counters["rss_delta_mb"] = rss_mb;
  state.counters["triangles"] = ThreadAverage(static_cast<double>(TriangleCount(cells)));
}

void OursPing(benchmark::State& state, const Workload& w, int cells) {
  const Scene& scene = Scenes().Get(cells);
  const RigidTransform X_WB = SuitePose(cells);
  PingRenderer renderer(w);
  uint64_t seed = static_cast<uint64_t>(state.thread_index()) * 1000000ull, rays = 0;
  renderer.Render(scene, X_WB, ++seed);  // warm scratch
  for (auto _ : state) {
    rays = renderer.Render(scene, X_WB, ++seed);
    benchmark::ClobberMemory();
  }
  SetPingCounters(state, rays, cells);
}

// Every fan of one ping's rays through the bare BVH, into hits.
void TraceFans(const Scene& scene, const PingRays& rays, std::vector<RayHit>& hits) {
  size_t offset = 0;
  for (const RayFan& fan : rays.fans) {
    scene.bvh().IntersectFan(fan.origin_W, fan.directions_W, fan.max_range_m,
                             std::span<RayHit>(hits).subspan(offset, fan.directions_W.size()));
    offset += fan.directions_W.size();
  }
}

void BareEmbreePing(benchmark::State& state, const Workload& w, int cells) {
  const Scene& scene = Scenes().Get(cells);
  const PingRays rays = MakePingRays(scene, SuitePose(cells), w);
  std::vector<RayHit> hits(rays.ray_count());
  for (auto _ : state) {
    TraceFans(scene, rays, hits);
    benchmark::DoNotOptimize(hits.data());
  }
  SetPingCounters(state, rays.ray_count(), cells);
}

// Bare Embree on the rays of kFreshPings pings (seeds 1..kFreshPings) in rotation, as a
// renderer traces fresh seed-jittered rays every ping, whereas BareEmbreePing repeats one
// ping's rays (which the CPU's caches and branch predictors learn). Raw JSON only: the
// report's ratios stay against BareEmbreePing.
constexpr int kFreshPings = 8;

void BareEmbreeFreshPing(benchmark::State& state, const Workload& w, int cells) {
  const Scene& scene = Scenes().Get(cells);
  std::vector<PingRays> pings;
  for (int k = 0; k < kFreshPings; ++k) {
    pings.push_back(MakePingRays(scene, SuitePose(cells), w, static_cast<uint64_t>(k) + 1));
  }
  size_t most = 0;
  for (const PingRays& p : pings) most = std::max(most, p.ray_count());
  std::vector<RayHit> hits(most);
  size_t ping = 0;
  for (auto _ : state) {
    const PingRays& rays = pings[ping];
    ping = (ping + 1) % pings.size();
    TraceFans(scene, rays, hits);
    benchmark::DoNotOptimize(hits.data());
  }
  SetPingCounters(state, pings[0].ray_count(), cells);
}

void RegisterAll(const SuiteFlags& flags) {
  for (int cells : flags.cells) {
    benchmark::RegisterBenchmark(BenchName("build", "embree", cells).c_str(), BuildScene, cells)
        ->UseManualTime()
        ->Iterations(1)
        ->Repetitions(flags.build_repetitions)
        ->Unit(benchmark::kMillisecond);
    for (const Workload& w : kWorkloads) {
      for (int impl = 0; impl < 2; ++impl) {
        auto* b = impl == 0 ? benchmark::RegisterBenchmark(BenchName(w.name, "ours", cells).c_str(),
                                                           OursPing, w, cells)
                            : benchmark::RegisterBenchmark(
                                  BenchName(w.name, "embree", cells).c_str(), BareEmbreePing, w,
                                  cells);
        b->UseRealTime()->Unit(benchmark::kMicrosecond);
        for (int t : flags.threads) b->Threads(t);
      }
      auto* fresh = benchmark::RegisterBenchmark(BenchName(w.name, "embree_fresh", cells).c_str(),
                                                 BareEmbreeFreshPing, w, cells);
      fresh->UseRealTime()->Unit(benchmark::kMicrosecond);
      for (int t : flags.threads) fresh->Threads(t);
    }
  }
}

}  // namespace
}  // namespace bathyray::bench

int main(int argc, char** argv) {
  return bathyray::bench::SuiteMain(argc, argv, "acoustic_suite_bench", bathyray::bench::RegisterAll);
}
