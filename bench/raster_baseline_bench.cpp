// Baseline: the raster approach GPU sonar simulators use (DAVE's multibeam, Gazebo-style
// depth-camera sonars), run on the CPU with OSMesa (llvmpipe). Per ping and per transducer:
// draw the whole terrain mesh into a range/normal image from the sonar pose, read it back,
// and convert it to beams: every pixel's slant range and incidence (normal from the
// screen-space derivatives of the position, as a depth image gives it) add Lambert energy
// cos^2(i) dOmega / r^4 to its beam's range bin, and each beam's bottom detection is its
// strongest bin.
//
// Same rays: the frustum of each fan is the bounding frustum of the rays our renderer
// traces for the ping (bench_suite.h MakePingRays: axis along their mean, x along their
// widest spread), with as many pixels as rays: for the multibeam, DAVE's layout of one
// column per beam and one row per ray of the beam; otherwise the fan's aspect ratio.
// Pixels outside the echo-sounder's cone are dropped. The mesh is uploaded once per
// terrain ("suite/build/raster": upload time and RSS delta) and drawn whole each frame,
// as those simulators do with a terrain; llvmpipe's threads come from LP_NUM_THREADS
// (scripts/bench.sh runs the binary once per thread count; the names carry lp_threads:K).
//
// Flags after Google Benchmark's: --cells=LIST --build_repetitions=N (bench_suite.h).
#include <benchmark/benchmark.h>

#include <chrono>
#include <iostream>
#include <thread>
#include <tuple>

#include <Eigen/Eigenvalues>

#include "bench/bench_suite.h"
#include "render_server/camera/gl.h"
#include "render_server/camera/osmesa_context.h"
#include "render_server/camera/shader_program.h"

namespace bathyray::bench {
namespace {

constexpr const char* kVertexShader = R"(#version 330 core
layout(location = 0) in vec3 p_W;
uniform mat4 clip_from_world;
out vec3 position_W;
void main() {
  position_W = p_W;
  gl_Position = clip_from_world * vec4(p_W, 1.0);
}
)";

// Range from the transducer and cosine of incidence (normal from the position's
// screen-space derivatives, so no normal attribute is needed).
constexpr const char* kFragmentShader = R"(#version 330 core
in vec3 position_W;
uniform vec3 origin_W;
layout(location = 0) out vec2 range_cos;
void main() {
  vec3 ray = position_W - origin_W;
  float range_m = length(ray);
  vec3 n = normalize(cross(dFdx(position_W), dFdy(position_W)));
  range_cos = vec2(range_m, abs(dot(n, ray)) / max(range_m, 1e-6));
}
)";

int LlvmpipeThreads() {
  if (const char* env = std::getenv("LP_NUM_THREADS")) return std::max(0, std::atoi(env));
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

// One fan's camera: image size, clip_from_world, and per pixel its beam (-1: unused) and
// solid angle.
struct FanView {
  int width_px = 1, height_px = 1;
  Eigen::Matrix4f clip_from_world = Eigen::Matrix4f::Identity();
  Eigen::Vector3f origin_W = Eigen::Vector3f::Zero();
  float max_range_m = 0.0f;
  std::vector<int32_t> beam_of_pixel;
  std::vector<float> solid_angle_sr;
  GLuint fbo = 0, color_rb = 0, depth_rb = 0;
};

FanView MakeFanView(const RayFan& fan, const PingRays& ping, bool cone) {
  FanView v;
  v.origin_W = fan.origin_W;
  v.max_range_m = fan.max_range_m;
  Eigen::Vector3d z = Eigen::Vector3d::Zero();
  for (const auto& d : fan.directions_W) z += d.cast<double>();
  z.normalize();
  // x: the widest spread of the directions across the axis (2 x 2 principal axis).
  Eigen::Vector3d a = std::abs(z.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d e1 = (a - a.dot(z) * z).normalized(), e2 = z.cross(e1);
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (const auto& d : fan.directions_W) {
    const Eigen::Vector2d q(d.cast<double>().dot(e1), d.cast<double>().dot(e2));
    cov += q * q.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov);
  const Eigen::Vector2d major = eig.eigenvectors().col(1);
  const Eigen::Vector3d x = (major.x() * e1 + major.y() * e2).normalized(), y = z.cross(x);
  double tan_x = 1e-4, tan_y = 1e-4, max_angle = 0.0;
  for (const auto& d : fan.directions_W) {
    const Eigen::Vector3d dd = d.cast<double>();
    const double dz = std::max(1e-3, dd.dot(z));
    tan_x = std::max(tan_x, std::abs(dd.dot(x)) / dz);
    tan_y = std::max(tan_y, std::abs(dd.dot(y)) / dz);
    max_angle = std::max(max_angle, std::acos(std::clamp(dd.dot(z), -1.0, 1.0)));
  }
  tan_x *= 1.01;
  tan_y *= 1.01;
  const auto n = static_cast<double>(fan.directions_W.size());
  if (ping.beam_count > 1) {
    v.width_px = static_cast<int>(ping.beam_count);
    v.height_px = static_cast<int>(std::ceil(n / ping.beam_count));
  } else {
    const double width = std::round(std::sqrt(n * tan_x / tan_y));
    v.width_px = static_cast<int>(std::clamp(width, 1.0, 16384.0));
    v.height_px = static_cast<int>(std::clamp(std::ceil(n / v.width_px), 1.0, 16384.0));
  }
  // GL eye frame: x right, y up, looking down -z; rows of R_EW are x, -y, -z.
  Eigen::Matrix4d view = Eigen::Matrix4d::Identity();
  view.block<1, 3>(0, 0) = x.transpose();
  view.block<1, 3>(1, 0) = -y.transpose();
  view.block<1, 3>(2, 0) = -z.transpose();
  view.block<3, 1>(0, 3) = -view.block<3, 3>(0, 0) * fan.origin_W.cast<double>();
  const double near_m = 0.05, far_m = 1.05 * fan.max_range_m;
  Eigen::Matrix4d proj = Eigen::Matrix4d::Zero();
  proj(0, 0) = 1.0 / tan_x;
  proj(1, 1) = 1.0 / tan_y;
  proj(2, 2) = -(far_m + near_m) / (far_m - near_m);
  proj(2, 3) = -2.0 * far_m * near_m / (far_m - near_m);
  proj(3, 2) = -1.0;
  v.clip_from_world = (proj * view).cast<float>();

  const size_t pixels = static_cast<size_t>(v.width_px) * v.height_px;
  v.beam_of_pixel.resize(pixels);
  v.solid_angle_sr.resize(pixels);
  const double pixel_area = 4.0 * tan_x * tan_y / static_cast<double>(pixels);
  const double half_swath = 0.5 * ping.swath_angle_rad;
  for (int j = 0; j < v.height_px; ++j) {
    for (int i = 0; i < v.width_px; ++i) {
      const double u = ((i + 0.5) / v.width_px * 2.0 - 1.0) * tan_x;
      const double w = ((j + 0.5) / v.height_px * 2.0 - 1.0) * tan_y;
      const double q = 1.0 + u * u + w * w;
      const size_t k = static_cast<size_t>(j) * v.width_px + i;
      v.solid_angle_sr[k] = static_cast<float>(pixel_area / (q * std::sqrt(q)));
      int32_t beam = 0;
      if (ping.beam_count > 1) {
        const double across = std::atan(u);
        beam = static_cast<int32_t>(std::floor((across + half_swath) / ping.swath_angle_rad *
                                               ping.beam_count));
        if (beam < 0 || beam >= static_cast<int32_t>(ping.beam_count)) beam = -1;
      } else if (cone && std::acos(1.0 / std::sqrt(q)) > max_angle) {
        beam = -1;
      }
      v.beam_of_pixel[k] = beam;
    }
  }
  return v;
}

class RasterBaseline {
 public:
  RasterBaseline() {
    context_.MakeCurrent();
    program_ = BuildProgram({"raster_baseline.vert", kVertexShader},
                            {"raster_baseline.frag", kFragmentShader});
    clip_from_world_ = glGetUniformLocation(program_, "clip_from_world");
    origin_ = glGetUniformLocation(program_, "origin_W");
    glGenVertexArrays(1, &vao_);
    glGenBuffers(1, &vbo_);
    glGenBuffers(1, &ibo_);
  }

  const OsMesaContext& context() const { return context_; }

  // Uploads the n-cell terrain and prepares every workload's views; returns the upload's
  // time (s) and RSS delta (MiB).
  std::pair<double, double> Load(int cells) {
    for (auto& w : workloads_) ReleaseViews(&w);
    workloads_.clear();
    TriangleMesh mesh = MakeTerrainMesh(cells);
    {
      const std::unique_ptr<Scene> scene = MakeTerrainScene(mesh);
      for (const Workload& w : kWorkloads) {
        PreparedWorkload p;
        p.rays = MakePingRays(*scene, SuitePose(cells), w);
        for (const RayFan& fan : p.rays.fans) {
          p.views.push_back(MakeFanView(fan, p.rays, w.kind == Workload::kEcho));
          AllocateTargets(&p.views.back());
        }
        p.bins = static_cast<size_t>(
            std::ceil(p.rays.fans[0].max_range_m / p.rays.range_resolution_m));
        p.intensity.assign(static_cast<size_t>(p.rays.beam_count) * p.bins, 0.0f);
        p.detection_bin.assign(p.rays.beam_count * p.views.size(), 0);
        workloads_.push_back(std::move(p));
      }
    }
    TrimHeap();
    const uint64_t rss0 = ResidentBytes();
    const auto t0 = std::chrono::steady_clock::now();
    glBindVertexArray(vao_);
    glBindBuffer(GL_ARRAY_BUFFER, vbo_);
    glBufferData(GL_ARRAY_BUFFER,
                 static_cast<GLsizeiptr>(mesh.vertices_m.size() * sizeof(Eigen::Vector3f)),
                 mesh.vertices_m.data(), GL_STATIC_DRAW);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(Eigen::Vector3f), nullptr);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ibo_);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER,
                 static_cast<GLsizeiptr>(mesh.triangles.size() * sizeof(mesh.triangles[0])),
                 mesh.triangles.data(), GL_STATIC_DRAW);
    glFinish();
    const auto t1 = std::chrono::steady_clock::now();
    const uint64_t rss1 = ResidentBytes();  // llvmpipe's copy of the buffers
    index_count_ = static_cast<GLsizei>(3 * mesh.triangles.size());
    cells_ = cells;
    if (glGetError() != GL_NO_ERROR) throw std::runtime_error("raster baseline: GL upload failed");
    return {std::chrono::duration<double>(t1 - t0).count(),
            (static_cast<double>(rss1) - static_cast<double>(rss0)) / (1024.0 * 1024.0)};
  }

  int cells() const { return cells_; }

  // One ping: every fan rendered, read back and converted to beams. Returns pixels hit.
  uint64_t Ping(size_t workload_index) {
    PreparedWorkload& p = workloads_[workload_index];
    std::fill(p.intensity.begin(), p.intensity.end(), 0.0f);
    uint64_t hits = 0;
    glUseProgram(program_);
    glBindVertexArray(vao_);
    glEnable(GL_DEPTH_TEST);
    for (size_t f = 0; f < p.views.size(); ++f) {
      FanView& v = p.views[f];
      glBindFramebuffer(GL_FRAMEBUFFER, v.fbo);
      glViewport(0, 0, v.width_px, v.height_px);
      glClearColor(0.0f, 0.0f, 0.0f, 0.0f);
      glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
      glUniformMatrix4fv(clip_from_world_, 1, GL_FALSE, v.clip_from_world.data());
      glUniform3f(origin_, v.origin_W.x(), v.origin_W.y(), v.origin_W.z());
      glDrawElements(GL_TRIANGLES, index_count_, GL_UNSIGNED_INT, nullptr);
      readback_.resize(2 * v.beam_of_pixel.size());
      glReadPixels(0, 0, v.width_px, v.height_px, GL_RG, GL_FLOAT, readback_.data());
      const float inv_bin = static_cast<float>(1.0 / p.rays.range_resolution_m);
      for (size_t k = 0; k < v.beam_of_pixel.size(); ++k) {
        const float range_m = readback_[2 * k], cos_i = readback_[2 * k + 1];
        const int32_t beam = v.beam_of_pixel[k];
        if (beam < 0 || !(range_m > 0.0f) || range_m > v.max_range_m) continue;
        const auto bin = std::min(p.bins - 1, static_cast<size_t>(range_m * inv_bin));
        const float r2 = range_m * range_m;
        p.intensity[static_cast<size_t>(beam) * p.bins + bin] +=
            cos_i * cos_i * v.solid_angle_sr[k] / (r2 * r2);
        ++hits;
      }
      for (uint32_t b = 0; b < p.rays.beam_count; ++b) {
        const float* row = p.intensity.data() + static_cast<size_t>(b) * p.bins;
        p.detection_bin[f * p.rays.beam_count + b] =
            static_cast<uint32_t>(std::max_element(row, row + p.bins) - row);
      }
    }
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    return hits;
  }

  size_t ray_count(size_t workload_index) const {
    return workloads_[workload_index].rays.ray_count();
  }
  size_t pixel_count(size_t workload_index) const {
    size_t n = 0;
    for (const FanView& v : workloads_[workload_index].views) n += v.beam_of_pixel.size();
    return n;
  }

 private:
  struct PreparedWorkload {
    PingRays rays;
    std::vector<FanView> views;
    size_t bins = 1;
    std::vector<float> intensity;  // beams x bins
    std::vector<uint32_t> detection_bin;
  };

  void AllocateTargets(FanView* v) {
    glGenFramebuffers(1, &v->fbo);
    glGenRenderbuffers(1, &v->color_rb);
    glGenRenderbuffers(1, &v->depth_rb);
    glBindRenderbuffer(GL_RENDERBUFFER, v->color_rb);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RG32F, v->width_px, v->height_px);
    glBindRenderbuffer(GL_RENDERBUFFER, v->depth_rb);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT32F, v->width_px, v->height_px);
    glBindFramebuffer(GL_FRAMEBUFFER, v->fbo);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, v->color_rb);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, v->depth_rb);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
      throw std::runtime_error("raster baseline: framebuffer " + std::to_string(v->width_px) +
                               "x" + std::to_string(v->height_px) + " incomplete");
    }
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
  }

  static void ReleaseViews(PreparedWorkload* p) {
    for (FanView& v : p->views) {
      glDeleteFramebuffers(1, &v.fbo);
      glDeleteRenderbuffers(1, &v.color_rb);
      glDeleteRenderbuffers(1, &v.depth_rb);
    }
  }

  OsMesaContext context_;
  GLuint program_ = 0, vao_ = 0, vbo_ = 0, ibo_ = 0;
  GLint clip_from_world_ = -1, origin_ = -1;
  GLsizei index_count_ = 0;
  int cells_ = 0;
  std::vector<PreparedWorkload> workloads_;
  std::vector<float> readback_;
};

RasterBaseline& Raster() {
  static RasterBaseline raster;
  return raster;
}

void UploadTerrain(benchmark::State& state, int cells) {
  double upload_s = 0.0, rss_mb = 0.0;
  for (auto _ : state) {
    std::tie(upload_s, rss_mb) = Raster().Load(cells);
    state.SetIterationTime(upload_s);
  }
  state.counters["build_s"] = upload_s;
  state.counters["rss_delta_mb"] = rss_mb;
  state.counters["triangles"] = ThreadAverage(static_cast<double>(TriangleCount(cells)));
}

void RasterPing(benchmark::State& state, size_t workload_index, int cells) {
  RasterBaseline& raster = Raster();
  if (raster.cells() != cells) raster.Load(cells);
  uint64_t hits = raster.Ping(workload_index);  // warm-up frame
  for (auto _ : state) hits = raster.Ping(workload_index);
  const auto pixels = static_cast<double>(raster.pixel_count(workload_index));
  state.counters["rays_per_ping"] =
      ThreadAverage(static_cast<double>(raster.ray_count(workload_index)));
  state.counters["pixels_per_ping"] = ThreadAverage(pixels);
  state.counters["hit_fraction"] = ThreadAverage(static_cast<double>(hits) / std::max(1.0, pixels));
  state.counters["triangles"] = ThreadAverage(static_cast<double>(TriangleCount(cells)));
  state.counters["pings_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()),
                                                     benchmark::Counter::kIsRate);
}

void RegisterAll(const SuiteFlags& flags) {
  const std::string lp = "/lp_threads:" + std::to_string(LlvmpipeThreads());
  for (int cells : flags.cells) {
    benchmark::RegisterBenchmark((BenchName("build", "raster", cells) + lp).c_str(), UploadTerrain,
                                 cells)
        ->UseManualTime()
        ->Iterations(1)
        ->Repetitions(flags.build_repetitions)
        ->Unit(benchmark::kMillisecond);
    for (size_t i = 0; i < kWorkloads.size(); ++i) {
      benchmark::RegisterBenchmark((BenchName(kWorkloads[i].name, "raster", cells) + lp).c_str(),
                                   RasterPing, i, cells)
          ->UseRealTime()
          ->Unit(benchmark::kMicrosecond);
    }
  }
}

}  // namespace
}  // namespace bathyray::bench

int main(int argc, char** argv) {
  return bathyray::bench::SuiteMain(argc, argv, "raster_baseline_bench",
                                    [](const bathyray::bench::SuiteFlags& flags) {
    benchmark::AddCustomContext("gl_renderer", bathyray::bench::Raster().context().renderer());
    benchmark::AddCustomContext("lp_threads", std::to_string(bathyray::bench::LlvmpipeThreads()));
    bathyray::bench::RegisterAll(flags);
  });
}
