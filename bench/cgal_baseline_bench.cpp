// Baseline: what a plain CPU implementation does. CGAL's AABB tree
// (AABB_tree over AABB_triangle_primitive, Simple_cartesian<double>) over the same
// triangles as acoustic_suite_bench, and first_intersection of the same rays, one
// query per ray; hits beyond the sensor's maximum range count as misses, as in Embree.
// Also the tree's build time and resident memory per terrain size, to compare with the
// Embree BVH build. CGAL stays in this one translation unit.
//
// Flags after Google Benchmark's: --cells=LIST --threads=LIST --build_repetitions=N
// (bench_suite.h). One iteration is one ping (real time); queries are const and run
// concurrently on the built tree.
#include <benchmark/benchmark.h>

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>

#include <chrono>
#include <iostream>
#include <tuple>

#include "bench/bench_suite.h"

namespace bathyray::bench {
namespace {

using Kernel = CGAL::Simple_cartesian<double>;
using Triangle3 = Kernel::Triangle_3;
using TriangleIterator = std::vector<Triangle3>::const_iterator;
using Primitive = CGAL::AABB_triangle_primitive<Kernel, TriangleIterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;

struct CgalTerrain {
  std::vector<Triangle3> triangles;
  std::unique_ptr<Tree> tree;
  std::vector<PingRays> rays;  // per kWorkloads entry
};

// The terrain of the benchmark running now: one at a time.
class TerrainCache {
 public:
  const CgalTerrain& Get(int cells) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (cells_ != cells || !terrain_) Build(cells);
    return *terrain_;
  }

  // Rebuilds the tree; returns its build time (s) and RSS delta (MiB).
  std::pair<double, double> MeasuredBuild(int cells) {
    std::lock_guard<std::mutex> lock(mutex_);
    return Build(cells);
  }

 private:
  std::pair<double, double> Build(int cells) {
    terrain_.reset();
    TrimHeap();
    auto terrain = std::make_unique<CgalTerrain>();
    TriangleMesh mesh = MakeTerrainMesh(cells);
    {
      // Our renderers generate the rays (side-scan fans depend on the measured altitude).
      const std::unique_ptr<Scene> scene = MakeTerrainScene(mesh);
      for (const Workload& w : kWorkloads) {
        terrain->rays.push_back(MakePingRays(*scene, SuitePose(cells), w));
      }
    }
    TrimHeap();
    const uint64_t rss0 = ResidentBytes();
    const auto t0 = std::chrono::steady_clock::now();
    auto point = [&](uint32_t i) {
      const Eigen::Vector3f& p = mesh.vertices_m[i];
      return Kernel::Point_3(p.x(), p.y(), p.z());
    };
    terrain->triangles.reserve(mesh.triangles.size());
    for (const auto& t : mesh.triangles) {
      terrain->triangles.emplace_back(point(t[0]), point(t[1]), point(t[2]));
    }
    terrain->tree = std::make_unique<Tree>(terrain->triangles.cbegin(), terrain->triangles.cend());
    terrain->tree->build();
    const auto t1 = std::chrono::steady_clock::now();
    const uint64_t rss1 = ResidentBytes();
    terrain_ = std::move(terrain);
    cells_ = cells;
    return {std::chrono::duration<double>(t1 - t0).count(),
            (static_cast<double>(rss1) - static_cast<double>(rss0)) / (1024.0 * 1024.0)};
  }

  std::mutex mutex_;
  int cells_ = 0;
  std::unique_ptr<CgalTerrain> terrain_;
};

TerrainCache& Terrains() {
  static TerrainCache cache;
  return cache;
}

// Distance to the first hit along a unit direction within max_range_m, or infinity.
float FirstHitDistance(const Tree& tree, const Eigen::Vector3f& origin_W,
                       const Eigen::Vector3f& direction_W, float max_range_m) {
  const Kernel::Point_3 p(origin_W.x(), origin_W.y(), origin_W.z());
  const Kernel::Ray_3 ray(p, Kernel::Vector_3(direction_W.x(), direction_W.y(), direction_W.z()));
  const auto hit = tree.first_intersection(ray);
  if (!hit) return std::numeric_limits<float>::infinity();
  double d = 0.0;
  if (const auto* q = boost::get<Kernel::Point_3>(&hit->first)) {
    d = std::sqrt(CGAL::squared_distance(p, *q));
  } else if (const auto* s = boost::get<Kernel::Segment_3>(&hit->first)) {
    // The ray runs in the triangle's plane: the nearer end of the overlap.
    d = std::sqrt(std::min(CGAL::squared_distance(p, s->source()),
                           CGAL::squared_distance(p, s->target())));
  }
  return d <= max_range_m ? static_cast<float>(d) : std::numeric_limits<float>::infinity();
}

void BuildTree(benchmark::State& state, int cells) {
  double build_s = 0.0, rss_mb = 0.0;
  for (auto _ : state) {
    std::tie(build_s, rss_mb) = Terrains().MeasuredBuild(cells);
    state.SetIterationTime(build_s);
  }
  state.counters["build_s"] = build_s;
  state.counters["rss_delta_mb"] = rss_mb;
  state.counters["triangles"] = ThreadAverage(static_cast<double>(TriangleCount(cells)));
}

void CgalPing(benchmark::State& state, size_t workload_index, int cells) {
  const CgalTerrain& terrain = Terrains().Get(cells);
  const PingRays& rays = terrain.rays[workload_index];
  std::vector<float> distance_m(rays.ray_count());
  uint64_t hit_count = 0;
  for (auto _ : state) {
    size_t i = 0;
    hit_count = 0;
    for (const RayFan& fan : rays.fans) {
      for (const Eigen::Vector3f& d : fan.directions_W) {
        distance_m[i] = FirstHitDistance(*terrain.tree, fan.origin_W, d, fan.max_range_m);
        hit_count += std::isfinite(distance_m[i]) ? 1 : 0;
        ++i;
      }
    }
    benchmark::DoNotOptimize(distance_m.data());
  }
  const auto rays_per_ping = static_cast<double>(rays.ray_count());
  state.counters["rays_per_ping"] = ThreadAverage(rays_per_ping);
  state.counters["hit_fraction"] =
      ThreadAverage(static_cast<double>(hit_count) / std::max(1.0, rays_per_ping));
  state.counters["triangles"] = ThreadAverage(static_cast<double>(TriangleCount(cells)));
  state.counters["pings_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()),
                                                     benchmark::Counter::kIsRate);
}

void RegisterAll(const SuiteFlags& flags) {
  for (int cells : flags.cells) {
    benchmark::RegisterBenchmark(BenchName("build", "cgal", cells).c_str(), BuildTree, cells)
        ->UseManualTime()
        ->Iterations(1)
        ->Repetitions(flags.build_repetitions)
        ->Unit(benchmark::kMillisecond);
    for (size_t i = 0; i < kWorkloads.size(); ++i) {
      auto* b = benchmark::RegisterBenchmark(BenchName(kWorkloads[i].name, "cgal", cells).c_str(),
                                             CgalPing, i, cells);
      b->UseRealTime()->Unit(benchmark::kMicrosecond);
      for (int t : flags.threads) b->Threads(t);
    }
  }
}

}  // namespace
}  // namespace bathyray::bench

int main(int argc, char** argv) {
  return bathyray::bench::SuiteMain(argc, argv, "cgal_baseline_bench", bathyray::bench::RegisterAll);
}
