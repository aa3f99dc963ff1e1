// The benchmark suite's shared workloads (scripts/bench.sh runs them; bench/README-less:
// see README.md "Benchmark suite"). One definition of the terrains, the sonar pose, the
// sensor cases and their ray sets, used by the suite's three binaries so that every
// implementation measures the same rays on the same triangles:
//   acoustic_suite_bench  ours (the renderers) and bare Embree (rtcIntersect16, same rays);
//   cgal_baseline_bench   CGAL AABB tree ray shooting (first_intersection, same rays);
//   raster_baseline_bench the GPU simulators' raster approach on OSMesa (depth/normal image).
//
// Terrain: a rough grid of n x n vertices, 0.5 m apart, 40 m +- 2.3 m deep (the formula of
// sonar_bench.cpp), 2 (n - 1)^2 triangles: n = 501, 1001, 2001 give 0.5 M, 2 M, 8 M.
// The sonar flies 20 m below the surface (about 20 m altitude) over the terrain's centre,
// rolled 0.01, pitched 0.02, yawed 0.3 rad; at n = 2001 this is sonar_bench's scene and pose.
//
// Workloads (one iteration = one ping; rays per ping in parentheses):
//   echo_1024            echo-sounder, 3 deg cone half-angle, 200 m, 1024 rays (the default spec);
//   sidescan_2x2048_75m  side-scan 2 x 2048 samples at 75 m, 4 rays/sample (~28 k);
//   mbes_{256,512}x{11,114}_60m  multibeam, 256 or 512 beams over 2.0 rad, 1 x 1 deg beams,
//                        11 or 114 rays per beam, 60 m (DAVE's published cases).
//
// Benchmark names: suite/<workload>/<impl>/cells:<n>[/lp_threads:<k>], plus Google
// Benchmark's own /real_time, /manual_time and /threads:<k>; scripts/bench_report.py parses them.
#pragma once

#include <benchmark/benchmark.h>
#include <malloc.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <mutex>
#include <numbers>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "proto/frames.h"
#include "proto/proto_conversions.h"
#include "render_server/acoustic/echo_sounder.h"
#include "render_server/acoustic/multibeam.h"
#include "render_server/acoustic/side_scan.h"
#include "render_server/scene/scene.h"

namespace bathyray::bench {

inline constexpr double kCellSizeM = 0.5;

struct Workload {
  const char* name;
  enum Kind { kEcho, kSideScan, kMultibeam } kind;
  uint32_t beams;          // multibeam beams (1 otherwise)
  uint32_t rays_per_beam;  // multibeam rays per beam, echo rays, side-scan rays per sample
};

inline constexpr std::array<Workload, 6> kWorkloads = {{
    {"echo_1024", Workload::kEcho, 1, 1024},
    {"sidescan_2x2048_75m", Workload::kSideScan, 1, 4},
    {"mbes_256x11_60m", Workload::kMultibeam, 256, 11},
    {"mbes_256x114_60m", Workload::kMultibeam, 256, 114},
    {"mbes_512x11_60m", Workload::kMultibeam, 512, 11},
    {"mbes_512x114_60m", Workload::kMultibeam, 512, 114},
}};

inline uint64_t TriangleCount(int cells) { return 2ull * (cells - 1) * (cells - 1); }

// Seabed depth at grid vertex (r, c), metres (x = kCellSizeM r north, y = kCellSizeM c east).
inline double TerrainDepthM(int r, int c) {
  return 40.0 + 2.0 * std::sin(0.05 * r) * std::cos(0.07 * c) + 0.3 * std::sin(1.3 * r + 0.7 * c);
}

inline TriangleMesh MakeTerrainMesh(int cells) {
  TriangleMesh mesh;
  const auto n = static_cast<size_t>(cells);
  mesh.vertices_m.reserve(n * n);
  for (int r = 0; r < cells; ++r) {
    for (int c = 0; c < cells; ++c) {
      const double depth_m = TerrainDepthM(r, c);
      mesh.vertices_m.emplace_back(static_cast<float>(kCellSizeM * r),
                                   static_cast<float>(kCellSizeM * c),
                                   static_cast<float>(depth_m));
    }
  }
  mesh.triangles.reserve(TriangleCount(cells));
  for (uint32_t r = 0; r + 1 < n; ++r) {
    for (uint32_t c = 0; c + 1 < n; ++c) {
      const uint32_t a = r * static_cast<uint32_t>(n) + c, b = a + 1,
                     d = a + static_cast<uint32_t>(n), e = d + 1;
      mesh.triangles.push_back({a, d, b});
      mesh.triangles.push_back({b, d, e});
    }
  }
  return mesh;
}

// id: the scene id (caches such as the camera's GL uploads are keyed by it).
inline std::unique_ptr<Scene> MakeTerrainScene(TriangleMesh mesh_W, std::string id = "bench") {
  SceneMesh seabed;
  seabed.material = "sand";
  seabed.mesh_W = std::move(mesh_W);
  std::vector<SceneMesh> meshes;
  meshes.push_back(std::move(seabed));
  return std::make_unique<Scene>(std::move(id), "bench", std::move(meshes), 0.0);
}

// The cells of the single-binary benchmarks' terrain: $BATHYRAY_BENCH_CELLS (at least
// 16), default 2001 (8 M triangles); and that terrain, built once.
inline int EnvBenchCells() {
  const char* env = std::getenv("BATHYRAY_BENCH_CELLS");
  return env ? std::max(16, std::atoi(env)) : 2001;
}
inline const Scene& EnvBenchScene() {
  static const std::unique_ptr<Scene> scene = MakeTerrainScene(MakeTerrainMesh(EnvBenchCells()));
  return *scene;
}

// X_WB of the sonar's vehicle over the centre of an n-cell terrain.
inline RigidTransform SuitePose(int cells) {
  const double centre_m = 0.5 * kCellSizeM * (cells - 1);
  return MakeTransform({centre_m, centre_m, 20.0}, QuaternionFromRollPitchYaw({0.01, 0.02, 0.3}));
}

inline v1::SonarSignalSpec SuiteSignal() {
  v1::SonarSignalSpec s;
  s.set_frequency_hz(400e3);
  s.set_source_level_db(210.0);
  s.set_tvg("40log");
  s.set_noise_floor_db(50.0);
  s.set_speckle(true);
  s.set_quantisation_min_db(80.0);
  s.set_quantisation_max_db(200.0);
  return s;
}

// The workloads' specs as a client sends them (load_bench); the *Case functions below
// turn them into renderer parameters.
inline v1::EchoSounderSpec EchoSpecCase(const Workload& w) {
  v1::EchoSounderSpec spec;
  *spec.mutable_mount_body() =
      MakePoseProto(Eigen::Vector3d::Zero(), {0.0, -std::numbers::pi / 2, 0.0});
  spec.set_cone_half_angle_rad(3.0 * std::numbers::pi / 180.0);
  spec.set_max_range_m(200.0);
  spec.set_range_resolution_m(0.05);
  spec.set_ray_count(w.rays_per_beam);
  return spec;
}

inline EchoSounderParams EchoCase(const Workload& w) {
  return MakeEchoSounderParams(EchoSpecCase(w));
}

inline v1::SideScanSpec SideScanSpecCase(const Workload& w) {
  v1::SideScanSpec spec;
  spec.mutable_port()->set_depression_angle_rad(0.26);
  spec.mutable_starboard()->set_depression_angle_rad(0.26);
  spec.set_max_range_m(75.0);
  spec.set_samples_per_channel(2048);
  spec.mutable_along_track()->set_beamwidth_rad(0.0175);
  spec.mutable_across_track()->set_beamwidth_rad(0.87);
  spec.set_rays_per_sample(w.rays_per_beam);
  *spec.mutable_signal() = SuiteSignal();
  return spec;
}

inline SideScanParams SideScanCase(const Workload& w) {
  return MakeSideScanParams(SideScanSpecCase(w));
}

inline v1::MultibeamSpec MultibeamSpecCase(const Workload& w) {
  v1::MultibeamSpec spec;
  *spec.mutable_mount_body() =
      MakePoseProto(Eigen::Vector3d::Zero(), {0.0, -std::numbers::pi / 2, 0.0});
  spec.set_beam_count(w.beams);
  spec.set_swath_angle_rad(2.0);
  spec.mutable_along_track()->set_beamwidth_rad(0.0175);
  spec.mutable_across_track()->set_beamwidth_rad(0.0175);
  spec.set_rays_per_beam(w.rays_per_beam);
  spec.set_max_range_m(60.0);
  spec.set_range_resolution_m(0.05);
  *spec.mutable_signal() = SuiteSignal();
  return spec;
}

inline MultibeamParams MultibeamCase(const Workload& w) {
  return MakeMultibeamParams(MultibeamSpecCase(w));
}

// Renders one ping of the workload with our renderer; returns the rays it traced.
// One PingRenderer per thread.
class PingRenderer {
 public:
  explicit PingRenderer(const Workload& w) : workload_(w) {
    switch (w.kind) {
      case Workload::kEcho: echo_ = EchoCase(w); break;
      case Workload::kSideScan: side_scan_ = SideScanCase(w); break;
      case Workload::kMultibeam: multibeam_ = MultibeamCase(w); break;
    }
  }

  uint64_t Render(const Scene& scene, const RigidTransform& X_WB, uint64_t seed) {
    switch (workload_.kind) {
      case Workload::kEcho:
        RenderEchoSounder(scene, X_WB, echo_, seed, 0.0, &echo_scratch_, &echo_result_);
        return echo_result_.rays_traced();
      case Workload::kSideScan:
        RenderSideScan(scene, X_WB, side_scan_, seed, 0.0, &side_scan_scratch_, &side_scan_result_);
        return side_scan_result_.rays_traced();
      case Workload::kMultibeam:
        RenderMultibeam(scene, X_WB, multibeam_, seed, 0.0, &multibeam_scratch_,
                        &multibeam_result_);
        return multibeam_result_.rays_traced();
    }
    return 0;
  }

  const EchoSounderScratch& echo_scratch() const { return echo_scratch_; }
  const SideScanScratch& side_scan_scratch() const { return side_scan_scratch_; }
  const MultibeamScratch& multibeam_scratch() const { return multibeam_scratch_; }
  const v1::EchoSounderResult& echo_result() const { return echo_result_; }
  const v1::SideScanResult& side_scan_result() const { return side_scan_result_; }
  const v1::MultibeamResult& multibeam_result() const { return multibeam_result_; }
  SideScanParams* mutable_side_scan() { return &side_scan_; }

 private:
  Workload workload_;
  EchoSounderParams echo_;
  SideScanParams side_scan_;
  MultibeamParams multibeam_;
  EchoSounderScratch echo_scratch_;
  SideScanScratch side_scan_scratch_;
  MultibeamScratch multibeam_scratch_;
  v1::EchoSounderResult echo_result_;
  v1::SideScanResult side_scan_result_;
  v1::MultibeamResult multibeam_result_;
};

// One transducer's rays of a ping, in W.
struct RayFan {
  Eigen::Vector3f origin_W = Eigen::Vector3f::Zero();
  std::vector<Eigen::Vector3f> directions_W;
  float max_range_m = 0.0f;
};

// The rays of one ping (seed 1 unless given) as our renderer generates them: the
// baselines trace these.
// beam_count and range_resolution_m tell the raster baseline how to form beams and bins.
struct PingRays {
  std::vector<RayFan> fans;
  uint32_t beam_count = 1;
  double swath_angle_rad = 0.0;  // multibeam only
  double range_resolution_m = 0.05;
  size_t ray_count() const {
    size_t n = 0;
    for (const RayFan& f : fans) n += f.directions_W.size();
    return n;
  }
};

inline PingRays MakePingRays(const Scene& scene, const RigidTransform& X_WB, const Workload& w,
                             uint64_t seed = 1) {
  PingRays out;
  PingRenderer renderer(w);
  switch (w.kind) {
    case Workload::kEcho: {
      renderer.Render(scene, X_WB, seed);
      const EchoSounderParams p = EchoCase(w);
      out.fans.push_back({(X_WB * p.X_BS).translation().cast<float>(),
                          renderer.echo_scratch().directions_W, static_cast<float>(p.max_range_m)});
      out.range_resolution_m = p.range_resolution_m;
      break;
    }
    case Workload::kSideScan: {
      // The starboard channel renders last, so its rays stay in the scratch; the port
      // fan is taken by rendering the port channel in the starboard slot.
      const SideScanParams p = SideScanCase(w);
      for (const SideScanChannelParams& channel : {p.port, p.starboard}) {
        renderer.mutable_side_scan()->starboard = channel;
        renderer.Render(scene, X_WB, seed);
        out.fans.push_back(
            {ToEigen(renderer.side_scan_result().starboard_pose_ned().position_m()).cast<float>(),
             renderer.side_scan_scratch().directions_W, static_cast<float>(p.max_range_m)});
      }
      out.range_resolution_m = p.max_range_m / p.samples;
      break;
    }
    case Workload::kMultibeam: {
      renderer.Render(scene, X_WB, seed);
      const MultibeamParams p = MultibeamCase(w);
      out.fans.push_back(
          {ToEigen(renderer.multibeam_result().sensor_pose_ned().position_m()).cast<float>(),
           renderer.multibeam_scratch().directions_W, static_cast<float>(p.max_range_m)});
      out.beam_count = p.beam_count;
      out.swath_angle_rad = p.swath_angle_rad;
      out.range_resolution_m = p.range_resolution_m;
      break;
    }
  }
  return out;
}

// Resident set size of this process, bytes (0 when /proc is unavailable).
inline uint64_t ResidentBytes() {
  std::ifstream status("/proc/self/status");
  std::string key;
  while (status >> key) {
    if (key == "VmRSS:") {
      uint64_t kb = 0;
      status >> kb;
      return kb * 1024;
    }
    status.ignore(1 << 16, '\n');
  }
  return 0;
}

// Returns freed heap to the system so that the next RSS delta measures one build.
inline void TrimHeap() { malloc_trim(0); }

// Comma-separated positive integers, e.g. "501,1001,2001".
inline std::vector<int> ParseIntList(std::string_view flag, std::string_view text) {
  std::vector<int> out;
  size_t pos = 0;
  while (pos <= text.size()) {
    const size_t end = std::min(text.find(',', pos), text.size());
    const std::string item(text.substr(pos, end - pos));
    char* tail = nullptr;
    const long v = std::strtol(item.c_str(), &tail, 10);
    if (item.empty() || *tail != '\0' || v <= 0 || v > 100000) {
      throw std::invalid_argument(std::string(flag) + ": bad value '" + item + "' in '" +
                                  std::string(text) + "'");
    }
    out.push_back(static_cast<int>(v));
    pos = end + 1;
  }
  return out;
}

// The suite's own flags (after Google Benchmark's have been removed from argv):
//   --cells=LIST (terrain grid sizes, default 501,1001,2001), --threads=LIST (default 1,2),
//   --build_repetitions=N (scene build measurements per terrain, default 3).
struct SuiteFlags {
  std::vector<int> cells = {501, 1001, 2001};
  std::vector<int> threads = {1, 2};
  int build_repetitions = 3;
};

inline SuiteFlags ParseSuiteFlags(int argc, char** argv) {
  SuiteFlags flags;
  for (int i = 1; i < argc; ++i) {
    const std::string_view arg = argv[i];
    auto value = [&](std::string_view name) -> std::string_view {
      return arg.substr(name.size());
    };
    if (arg.starts_with("--cells=")) {
      flags.cells = ParseIntList("--cells", value("--cells="));
      for (int n : flags.cells) {
        if (n < 16) throw std::invalid_argument("--cells: " + std::to_string(n) + " < 16");
      }
    } else if (arg.starts_with("--threads=")) {
      flags.threads = ParseIntList("--threads", value("--threads="));
    } else if (arg.starts_with("--build_repetitions=")) {
      flags.build_repetitions =
          ParseIntList("--build_repetitions", value("--build_repetitions="))[0];
    } else {
      throw std::invalid_argument(std::string("unknown argument '") + std::string(arg) + "'");
    }
  }
  return flags;
}

// A per-ping fact (rays, triangles, fractions): the threads' mean, not their sum.
inline benchmark::Counter ThreadAverage(double value) {
  return benchmark::Counter(value, benchmark::Counter::kAvgThreads);
}

inline std::string BenchName(std::string_view workload, std::string_view impl, int cells) {
  return "suite/" + std::string(workload) + "/" + std::string(impl) +
         "/cells:" + std::to_string(cells);
}

// main() of a suite binary: parses Google Benchmark's and the suite's flags, calls
// register_all(flags) (which may throw to report a bad flag or set-up failure, exit 2),
// runs the benchmarks.
template <typename RegisterAll>
int SuiteMain(int argc, char** argv, const char* binary, RegisterAll&& register_all) {
  benchmark::Initialize(&argc, argv);
  try {
    register_all(ParseSuiteFlags(argc, argv));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", binary, e.what());
    return 2;
  }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

}  // namespace bathyray::bench
