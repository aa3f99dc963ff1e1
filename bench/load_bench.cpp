// load_bench: a load generator for the render service (issue 6, the render farm).
//
// N concurrent RenderStream calls, each with a writer and a reader thread keeping W
// requests in flight, for S seconds after a warm-up, over the benchmark suite's terrain
// (bench_suite.h: the n x n rough grid 40 m deep, sent as an ESRI ASCII grid of the same
// vertices) and its sensor workloads, posed over the terrain's centre. Targets:
//   --server a:p,b:p   running servers; the scene is loaded on each (one channel per
//                      address), stream i talks to address i % count;
//   --spawn-servers K  K render_server children on 127.0.0.1 port 0 (--port-file), with
//                      --server-threads T, killed at the end; their RSS and CPU reported;
//   --embedded         a RenderServer in this process through its in-process channel;
//   --direct           no gRPC: N threads validate and render each request with the
//                      renderer functions and their scratch, as a server's worker does.
// Frames and latencies count results that arrive inside the measured window; errors
// count every failed result of the whole run, plus requests lost with a broken stream.
// Output: a table on stdout and, with --json, the schema documented in README.md
// ("Load bench"), "schema": "bathyray.load_bench.v1".
#include <sys/resource.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>
#include <grpcpp/grpcpp.h>
#include <nlohmann/json.hpp>

#include "bathyray/v1/render_service.grpc.pb.h"
#include "bench/bench_suite.h"
#include "bench/spawned_servers.h"
#include "proto/scene_upload.h"
#include "render_server/camera/camera_frame.h"
#include "render_server/camera/shader_program.h"
#include "render_server/scene/scene_builder.h"
#include "render_server/service/render_server_runner.h"
#include "render_server/service/request_validation.h"

namespace bathyray::load {
namespace {

using Clock = std::chrono::steady_clock;
using Json = nlohmann::ordered_json;

double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

// 640 x 480 PNG, 70 deg, looking straight down (image x to starboard, y aft), Jerlov IB,
// sunlit from the surface, no lamps: a survey camera 20 m above the suite's seabed.
v1::CameraSpec CameraSpecCase() {
  v1::CameraSpec spec;
  Eigen::Matrix3d R_BC;  // optical x = body y, y = -body x, z = body z
  R_BC << 0, -1, 0, 1, 0, 0, 0, 0, 1;
  ToProto(MakeTransform(Eigen::Vector3d::Zero(), Eigen::Quaterniond(R_BC)),
          spec.mutable_mount_body());
  spec.set_width_px(640);
  spec.set_height_px(480);
  spec.set_horizontal_fov_deg(70.0);
  spec.set_near_m(0.1);
  spec.set_far_m(50.0);
  spec.set_water_type("IB");
  spec.set_surface_irradiance(1.0);
  spec.set_encoding(v1::IMAGE_ENCODING_PNG);
  return spec;
}

struct SensorCase {
  std::string name;      // sss, mbes, echo, camera
  std::string workload;  // the suite's workload name, or the camera spec's
  v1::RenderRequest request;
};

SensorCase MakeSensorCase(const std::string& name) {
  SensorCase c;
  c.name = name;
  if (name == "sss") {
    c.workload = bench::kWorkloads[1].name;
    *c.request.mutable_side_scan()->mutable_spec() = bench::SideScanSpecCase(bench::kWorkloads[1]);
  } else if (name == "mbes") {
    c.workload = bench::kWorkloads[3].name;
    *c.request.mutable_multibeam()->mutable_spec() =
        bench::MultibeamSpecCase(bench::kWorkloads[3]);
  } else if (name == "echo") {
    c.workload = bench::kWorkloads[0].name;
    *c.request.mutable_echo_sounder()->mutable_spec() = bench::EchoSpecCase(bench::kWorkloads[0]);
  } else if (name == "camera") {
    c.workload = "camera_640x480_png";
    *c.request.mutable_camera()->mutable_spec() = CameraSpecCase();
  } else {
    throw std::invalid_argument("--sensor: unknown sensor '" + name +
                                "' (expected sss, mbes, echo or camera)");
  }
  return c;
}

v1::FrameContext* MutableContext(v1::RenderRequest* r) {
  switch (r->sensor_case()) {
    case v1::RenderRequest::kEchoSounder: return r->mutable_echo_sounder()->mutable_context();
    case v1::RenderRequest::kSideScan: return r->mutable_side_scan()->mutable_context();
    case v1::RenderRequest::kMultibeam: return r->mutable_multibeam()->mutable_context();
    case v1::RenderRequest::kCamera: return r->mutable_camera()->mutable_context();
    default: throw std::logic_error("request without a sensor");
  }
}

// Request k of stream s: the suite pose moved along track by up to +-25 m so that
// successive frames differ, seeded by (s, k).
void PoseRequest(int cells, uint32_t stream, uint64_t k, v1::RenderRequest* r) {
  RigidTransform X_WB = bench::SuitePose(cells);
  X_WB.translation().x() += 0.1 * static_cast<double>((stream * 97u + k) % 500u) - 25.0;
  v1::FrameContext* context = MutableContext(r);
  ToProto(X_WB, context->mutable_vehicle_pose_ned());
  context->set_seed((static_cast<uint64_t>(stream) << 32) | (k & 0xffffffffu));
  context->set_t_s(0.1 * static_cast<double>(k));
}

// One request template per sensor, naming the scene.
std::vector<v1::RenderRequest> SensorRequests(const std::vector<SensorCase>& sensors,
                                              const std::string& scene_id) {
  std::vector<v1::RenderRequest> requests;
  for (const SensorCase& s : sensors) {
    requests.push_back(s.request);
    MutableContext(&requests.back())->set_scene_id(scene_id);
  }
  return requests;
}

// The suite's terrain (bench::MakeTerrainMesh's vertices: x = 0.5 r north, y = 0.5 c
// east, depth 40 m +- 2.3 m) as an ESRI ASCII grid, row 0 the north edge. The grid
// reader splits cells along the other diagonal than MakeTerrainMesh; vertices and
// triangle count are the same.
v1::SceneDescription SuiteTerrainDescription(int cells) {
  std::string text;
  text.reserve(static_cast<size_t>(cells) * static_cast<size_t>(cells) * 9 + 200);
  char line[160];
  std::snprintf(line, sizeof line,
                "ncols %d\nnrows %d\nxllcenter 0\nyllcenter 0\ncellsize %.17g\n", cells, cells,
                bench::kCellSizeM);
  text += line;
  for (int g = 0; g < cells; ++g) {
    const int r = cells - 1 - g;
    for (int c = 0; c < cells; ++c) {
      std::snprintf(line, sizeof line, c + 1 < cells ? "%.4f " : "%.4f\n",
                    -bench::TerrainDepthM(r, c));
      text += line;
    }
  }
  v1::SceneDescription scene;
  scene.set_name("load_bench_suite_" + std::to_string(cells));
  scene.mutable_terrain()->mutable_file()->set_name("suite_" + std::to_string(cells) + ".asc");
  scene.mutable_terrain()->mutable_file()->set_content(std::move(text));
  scene.mutable_terrain()->set_material("sand");
  return scene;
}

struct Tally {
  std::vector<float> latency_ms;  // results arrived inside the window
  uint64_t frames = 0;            // OK results inside the window
  uint64_t sent = 0;              // requests written, whole run
  uint64_t received = 0;          // results read, whole run
  std::map<int, uint64_t> errors;  // status code -> failed results (and lost requests)

  void Merge(const Tally& o) {
    latency_ms.insert(latency_ms.end(), o.latency_ms.begin(), o.latency_ms.end());
    frames += o.frames;
    sent += o.sent;
    received += o.received;
    for (const auto& [code, n] : o.errors) errors[code] += n;
  }
};

// What the run's window is: results arriving in [begin, end) are counted.
struct Window {
  Clock::time_point start, begin, end;
  bool Contains(Clock::time_point t) const { return t >= begin && t < end; }
};

constexpr int kLostSequence = -1;  // a result whose sequence was not in flight

const char* StatusName(int code) {
  static const char* const kNames[] = {
      "OK",        "CANCELLED",         "UNKNOWN",      "INVALID_ARGUMENT",
      "DEADLINE_EXCEEDED", "NOT_FOUND", "ALREADY_EXISTS", "PERMISSION_DENIED",
      "RESOURCE_EXHAUSTED", "FAILED_PRECONDITION", "ABORTED", "OUT_OF_RANGE",
      "UNIMPLEMENTED", "INTERNAL", "UNAVAILABLE", "DATA_LOSS", "UNAUTHENTICATED"};
  if (code == kLostSequence) return "UNKNOWN_SEQUENCE";
  if (code >= 0 && code <= 16) return kNames[code];
  return "CODE_OUT_OF_RANGE";
}

// One RenderStream call with W slots. Sequence = generation * W + slot, so the reader
// finds the slot of a result without a map; slots are reused, nothing is allocated per
// request once the tallies' vectors have grown.
class StreamDriver {
 public:
  StreamDriver(v1::RenderService::Stub* stub, uint32_t index, uint32_t window,
               const std::vector<SensorCase>& sensors, int cells, const std::string& scene_id)
      : stub_(stub), index_(index), window_(window), cells_(cells),
        requests_(SensorRequests(sensors, scene_id)), slots_(window), tallies_(sensors.size()) {
    for (uint32_t i = 0; i < window; ++i) free_.push_back(window - 1 - i);
  }

  void Run(const Window& w) {
    grpc::ClientContext context;
    // A hung server ends the call instead of the benchmark.
    context.set_deadline(std::chrono::system_clock::now() + (w.end - Clock::now()) +
                         std::chrono::seconds(120));
    auto stream = stub_->RenderStream(&context);
    std::thread reader([&] { ReadLoop(*stream, w); });
    uint64_t k = 0;
    while (true) {
      const size_t sensor = k % requests_.size();
      uint64_t sequence = 0;
      {
        std::unique_lock lock(mutex_);
        if (!freed_.wait_until(lock, w.end, [&] { return !free_.empty(); })) break;
        if (Clock::now() >= w.end) break;
        const uint32_t slot = free_.back();
        free_.pop_back();
        Slot& s = slots_[slot];
        sequence = s.generation * window_ + slot;
        s.sensor = sensor;
        s.sent = Clock::now();
        s.busy = true;
        ++tallies_[sensor].sent;
      }
      v1::RenderRequest& request = requests_[sensor];
      PoseRequest(cells_, index_, k, &request);
      request.set_sequence(sequence);
      ++k;
      if (!stream->Write(request)) break;
    }
    stream->WritesDone();
    reader.join();
    const grpc::Status status = stream->Finish();
    stream_status_ = status.error_code();
    stream_message_ = status.error_message();
    // Requests still in flight when the stream ended were never answered.
    for (Slot& s : slots_) {
      if (s.busy) ++tallies_[s.sensor].errors[status.ok() ? grpc::StatusCode::ABORTED
                                                          : status.error_code()];
    }
  }

  // After Run().
  const std::vector<Tally>& tallies() const { return tallies_; }
  const std::string& first_error() const { return first_error_; }
  int stream_status() const { return stream_status_; }
  const std::string& stream_message() const { return stream_message_; }

 private:
  struct Slot {
    uint64_t generation = 0;
    size_t sensor = 0;
    Clock::time_point sent;
    bool busy = false;
  };

  void ReadLoop(grpc::ClientReaderWriter<v1::RenderRequest, v1::RenderResult>& stream,
                const Window& w) {
    v1::RenderResult result;
    while (stream.Read(&result)) {
      const Clock::time_point now = Clock::now();
      const uint64_t slot = result.sequence() % window_;
      std::lock_guard lock(mutex_);
      Slot& s = slots_[slot];
      if (!s.busy || s.generation != result.sequence() / window_) {
        ++tallies_[0].errors[kLostSequence];
        continue;
      }
      Tally& t = tallies_[s.sensor];
      ++t.received;
      if (result.status_code() != 0) {
        ++t.errors[result.status_code()];
        if (first_error_.empty()) first_error_ = result.status_message();
      } else if (w.Contains(now)) {
        ++t.frames;
        t.latency_ms.push_back(static_cast<float>(1e3 * Seconds(now - s.sent)));
      }
      s.busy = false;
      ++s.generation;
      free_.push_back(static_cast<uint32_t>(slot));
      freed_.notify_one();
    }
  }

  v1::RenderService::Stub* stub_;
  uint32_t index_;
  uint32_t window_;
  int cells_;
  std::vector<v1::RenderRequest> requests_;
  std::mutex mutex_;
  std::condition_variable freed_;
  std::vector<Slot> slots_;
  std::vector<uint32_t> free_;
  std::vector<Tally> tallies_;
  std::string first_error_;
  int stream_status_ = 0;
  std::string stream_message_;
};

// What a server's worker does with a request, minus gRPC: validate, build the params
// from the spec, render with this thread's scratch.
class DirectRenderer {
 public:
  DirectRenderer(const Scene& scene, CameraContextPool* cameras)
      : scene_(scene), cameras_(cameras) {}

  grpc::Status Render(const v1::RenderRequest& request, v1::RenderResult* result) {
    result->Clear();
    result->set_sequence(request.sequence());
    grpc::Status status;
    switch (request.sensor_case()) {
      case v1::RenderRequest::kEchoSounder: {
        const auto& r = request.echo_sounder();
        if (!(status = ValidateEchoSounderRequest(r, limits_, "echo_sounder")).ok()) break;
        RenderEchoSounder(scene_, ToEigen(r.context().vehicle_pose_ned()),
                          MakeEchoSounderParams(r.spec()), r.context().seed(), r.context().t_s(),
                          &echo_, result->mutable_echo_sounder());
        break;
      }
      case v1::RenderRequest::kSideScan: {
        const auto& r = request.side_scan();
        if (!(status = ValidateSideScanRequest(r, limits_, "side_scan")).ok()) break;
        RenderSideScan(scene_, ToEigen(r.context().vehicle_pose_ned()),
                       MakeSideScanParams(r.spec()), r.context().seed(), r.context().t_s(),
                       &side_scan_, result->mutable_side_scan());
        break;
      }
      case v1::RenderRequest::kMultibeam: {
        const auto& r = request.multibeam();
        if (!(status = ValidateMultibeamRequest(r, limits_, "multibeam")).ok()) break;
        RenderMultibeam(scene_, ToEigen(r.context().vehicle_pose_ned()),
                        MakeMultibeamParams(r.spec()), r.context().seed(), r.context().t_s(),
                        &multibeam_, result->mutable_multibeam());
        break;
      }
      case v1::RenderRequest::kCamera: {
        const auto& r = request.camera();
        if (!(status = ValidateCameraRequest(r, limits_, "camera")).ok()) break;
        RenderCameraFrame(*cameras_, scene_, ToEigen(r.context().vehicle_pose_ned()),
                          MakeCameraParams(r.spec()), r.context().seed(), r.context().t_s(),
                          &camera_, result->mutable_camera());
        break;
      }
      default: status = grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, "no sensor");
    }
    return status;
  }

 private:
  const Scene& scene_;
  CameraContextPool* cameras_;
  ServiceLimits limits_;
  EchoSounderScratch echo_;
  SideScanScratch side_scan_;
  MultibeamScratch multibeam_;
  CameraFrameScratch camera_;
};

void RunDirectThread(const Scene& scene, CameraContextPool* cameras, uint32_t index,
                      const std::vector<SensorCase>& sensors, int cells, const Window& w,
                      std::vector<Tally>* tallies, std::string* first_error) {
  DirectRenderer renderer(scene, cameras);
  std::vector<v1::RenderRequest> requests = SensorRequests(sensors, scene.info().scene_id());
  v1::RenderResult result;
  for (uint64_t k = 0; Clock::now() < w.end; ++k) {
    const size_t sensor = k % requests.size();
    PoseRequest(cells, index, k, &requests[sensor]);
    requests[sensor].set_sequence(k);
    Tally& t = (*tallies)[sensor];
    ++t.sent;
    const Clock::time_point sent = Clock::now();
    const grpc::Status status = renderer.Render(requests[sensor], &result);
    const Clock::time_point now = Clock::now();
    ++t.received;
    if (!status.ok()) {
      ++t.errors[status.error_code()];
      if (first_error->empty()) *first_error = status.error_message();
    } else if (w.Contains(now)) {
      ++t.frames;
      t.latency_ms.push_back(static_cast<float>(1e3 * Seconds(now - sent)));
    }
  }
}

struct Options {
  std::vector<std::string> servers;
  bool embedded = false;
  bool direct = false;
  int spawn_servers = 0;
  int server_threads = 0;
  std::filesystem::path render_server;
  int streams = 2;
  int window = 4;
  double seconds = 10.0;
  double warmup_s = 2.0;
  std::vector<std::string> sensors = {"sss"};
  int cells = 1001;
  std::string json_file;
};

std::string Mode(const Options& o) {
  if (o.direct) return "direct";
  if (o.embedded) return "embedded";
  if (o.spawn_servers > 0) return "spawned";
  return "servers";
}

double ClientCpuSeconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

// Nearest-rank percentile of sorted values, rounded to the microsecond.
double Percentile(const std::vector<float>& sorted, double p) {
  if (sorted.empty()) return 0.0;
  const double rank = std::ceil(p * static_cast<double>(sorted.size()));
  const size_t i = static_cast<size_t>(std::clamp(rank, 1.0, static_cast<double>(sorted.size())));
  return std::round(1e3 * sorted[i - 1]) / 1e3;
}

Json ErrorsJson(const std::map<int, uint64_t>& errors) {
  Json j = Json::object();
  for (const auto& [code, n] : errors) j[StatusName(code)] = n;
  return j;
}

uint64_t ErrorCount(const std::map<int, uint64_t>& errors) {
  uint64_t n = 0;
  for (const auto& [code, count] : errors) n += count;
  return n;
}

std::shared_ptr<v1::SceneInfo> LoadSceneEverywhere(
    const std::vector<std::unique_ptr<v1::RenderService::Stub>>& stubs,
    const std::vector<std::string>& addresses, const v1::SceneDescription& scene) {
  v1::LoadSceneRequest request;
  *request.mutable_scene() = scene;
  std::vector<v1::SceneInfo> infos(stubs.size());
  std::vector<grpc::Status> statuses(stubs.size());
  std::vector<std::thread> threads;
  for (size_t i = 0; i < stubs.size(); ++i) {
    threads.emplace_back([&, i] {
      grpc::ClientContext context;
      context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(300));
      statuses[i] = stubs[i]->LoadScene(&context, request, &infos[i]);
    });
  }
  for (std::thread& t : threads) t.join();
  for (size_t i = 0; i < stubs.size(); ++i) {
    if (!statuses[i].ok()) {
      throw std::runtime_error("LoadScene on " + addresses[i] + " failed: " +
                               StatusName(statuses[i].error_code()) + ": " +
                               statuses[i].error_message());
    }
    if (infos[i].scene_id() != infos[0].scene_id()) {
      throw std::runtime_error("" + addresses[i] + " returned scene id " +
                               infos[i].scene_id() + ", " + addresses[0] + " " +
                               infos[0].scene_id());
    }
  }
  return std::make_shared<v1::SceneInfo>(infos[0]);
}

// --dump-requests DIR: the workload for another client (bench/python_render_many.py):
// DIR/scene_bundle.pb (the SceneDescription, files inline), DIR/scene_id.txt and
// DIR/requests.pb, the first 500 requests of stream 0 of each sensor, each preceded by
// its size as a little-endian uint32.
int DumpRequests(const Options& o, const std::filesystem::path& dir) {
  std::vector<SensorCase> sensors;
  for (const std::string& name : o.sensors) sensors.push_back(MakeSensorCase(name));
  const v1::SceneDescription description = SuiteTerrainDescription(o.cells);
  const std::string scene_id = ComputeSceneId(description);
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "scene_bundle.pb", std::ios::binary) << description.SerializeAsString();
  std::ofstream(dir / "scene_id.txt") << scene_id << "\n";
  std::ofstream out(dir / "requests.pb", std::ios::binary);
  std::vector<v1::RenderRequest> templates = SensorRequests(sensors, scene_id);
  for (uint64_t k = 0; k < 500; ++k) {
    v1::RenderRequest request = templates[k % templates.size()];
    PoseRequest(o.cells, 0, k, &request);
    const std::string bytes = request.SerializeAsString();
    const uint32_t size = static_cast<uint32_t>(bytes.size());
    const char le[4] = {static_cast<char>(size & 0xff), static_cast<char>((size >> 8) & 0xff),
                        static_cast<char>((size >> 16) & 0xff), static_cast<char>(size >> 24)};
    out.write(le, 4);
    out << bytes;
  }
  out.close();
  if (!out) throw std::runtime_error("--dump-requests: cannot write " + dir.string());
  std::printf("load_bench: wrote the workload to %s\n", dir.string().c_str());
  return 0;
}

int Run(const Options& o) {
  std::vector<SensorCase> sensors;
  for (const std::string& name : o.sensors) sensors.push_back(MakeSensorCase(name));
  const v1::SceneDescription description = SuiteTerrainDescription(o.cells);
  const double client_cpu_start = ClientCpuSeconds();

  // Children are forked before any gRPC or render thread exists.
  std::unique_ptr<SpawnedServers> spawned;
  std::vector<std::string> addresses = o.servers;
  if (o.spawn_servers > 0) {
    spawned = std::make_unique<SpawnedServers>(o.render_server, o.spawn_servers, o.server_threads);
    addresses.clear();
    for (const ServerProcess& p : spawned->servers()) addresses.push_back(p.address);
  }

  std::unique_ptr<RenderServer> embedded;
  std::vector<std::shared_ptr<grpc::Channel>> channels;
  std::shared_ptr<const Scene> direct_scene;
  std::unique_ptr<CameraContextPool> direct_cameras;
  Json scene_json;
  const Clock::time_point setup = Clock::now();
  if (o.direct) {
    addresses = {};
    direct_scene = BuildScene(description);
    scene_json = {{"scene_id", direct_scene->info().scene_id()},
                  {"triangles", direct_scene->info().triangle_count()},
                  {"load_s", Seconds(Clock::now() - setup)},
                  {"build_s", direct_scene->info().build_time_s()}};
    for (const SensorCase& s : sensors) {
      if (s.request.has_camera() && !direct_cameras) {
        direct_cameras = std::make_unique<CameraContextPool>(LoadShaderSources({}), 0);
      }
    }
  } else {
    if (o.embedded) {
      RenderServerOptions server_options;
      server_options.threads = o.server_threads;
      embedded = std::make_unique<RenderServer>(server_options);
      channels.push_back(embedded->InProcessChannel());
      addresses = {"in-process"};
    } else {
      const int max_bytes = ServiceLimits{}.max_message_bytes;
      for (const std::string& a : addresses) {
        channels.push_back(grpc::CreateCustomChannel(a, grpc::InsecureChannelCredentials(),
                                                     RenderChannelArguments(max_bytes)));
      }
    }
    std::vector<std::unique_ptr<v1::RenderService::Stub>> stubs;
    for (const auto& channel : channels) stubs.push_back(v1::RenderService::NewStub(channel));
    const auto info = LoadSceneEverywhere(stubs, addresses, description);
    scene_json = {{"scene_id", info->scene_id()},
                  {"triangles", info->triangle_count()},
                  {"load_s", Seconds(Clock::now() - setup)},
                  {"build_s", info->build_time_s()}};
  }
  if (spawned) {
    for (ServerProcess& p : spawned->servers()) p.loaded = SampleProcess(p.pid);
  }

  std::vector<std::unique_ptr<v1::RenderService::Stub>> stream_stubs;
  for (const auto& channel : channels) stream_stubs.push_back(v1::RenderService::NewStub(channel));
  const std::string scene_id = scene_json["scene_id"].get<std::string>();
  const size_t streams = static_cast<size_t>(o.streams);
  std::vector<std::unique_ptr<StreamDriver>> drivers;
  std::vector<std::vector<Tally>> direct_tallies(streams, std::vector<Tally>(sensors.size()));
  std::vector<std::string> direct_errors(streams);
  for (size_t i = 0; i < streams && !o.direct; ++i) {
    drivers.push_back(std::make_unique<StreamDriver>(
        stream_stubs[i % stream_stubs.size()].get(), static_cast<uint32_t>(i),
        static_cast<uint32_t>(o.window), sensors, o.cells, scene_id));
  }

  Window w;
  w.start = Clock::now();
  w.begin = w.start + std::chrono::duration_cast<Clock::duration>(
                          std::chrono::duration<double>(o.warmup_s));
  w.end = w.begin + std::chrono::duration_cast<Clock::duration>(
                        std::chrono::duration<double>(o.seconds));
  std::vector<std::thread> threads;
  for (size_t i = 0; i < streams; ++i) {
    if (o.direct) {
      threads.emplace_back([&, i] {
        RunDirectThread(*direct_scene, direct_cameras.get(), static_cast<uint32_t>(i), sensors,
                        o.cells, w, &direct_tallies[i], &direct_errors[i]);
      });
    } else {
      threads.emplace_back([&, i] { drivers[i]->Run(w); });
    }
  }
  std::this_thread::sleep_until(w.begin);
  const double client_cpu_begin = ClientCpuSeconds();
  if (spawned) {
    for (ServerProcess& p : spawned->servers()) p.window_begin = SampleProcess(p.pid);
  }
  std::this_thread::sleep_until(w.end);
  const double client_cpu_end = ClientCpuSeconds();
  if (spawned) {
    for (ServerProcess& p : spawned->servers()) p.window_end = SampleProcess(p.pid);
  }
  for (std::thread& t : threads) t.join();
  if (spawned) {
    for (ServerProcess& p : spawned->servers()) p.ended = SampleProcess(p.pid);
  }

  std::vector<Tally> totals(sensors.size());
  std::map<int, uint64_t> stream_errors;
  std::string first_error;
  for (size_t i = 0; i < streams; ++i) {
    const std::vector<Tally>& t = o.direct ? direct_tallies[i] : drivers[i]->tallies();
    for (size_t s = 0; s < sensors.size(); ++s) totals[s].Merge(t[s]);
    if (o.direct) {
      if (first_error.empty()) first_error = direct_errors[i];
    } else {
      const StreamDriver& d = *drivers[i];
      if (d.stream_status() != 0) {
        ++stream_errors[d.stream_status()];
        if (first_error.empty()) first_error = d.stream_message();
      }
      if (first_error.empty()) first_error = d.first_error();
    }
  }
  const double window_s = Seconds(w.end - w.begin);

  Json j;
  j["schema"] = "bathyray.load_bench.v1";
  j["mode"] = Mode(o);
  j["addresses"] = addresses;
  j["streams"] = o.streams;
  j["window"] = o.direct ? 1 : o.window;
  j["server_threads"] = o.server_threads;
  j["warmup_s"] = o.warmup_s;
  j["seconds"] = window_s;
  j["cells"] = o.cells;
  j["scene"] = scene_json;
  j["sensors"] = Json::object();
  uint64_t total_frames = 0, total_errors = ErrorCount(stream_errors);
  std::printf("load_bench: %s", Mode(o).c_str());
  if (!addresses.empty()) {
    std::printf(" (%zu server%s", addresses.size(), addresses.size() == 1 ? "" : "s");
    if (o.spawn_servers > 0 || o.embedded) std::printf(" x %d threads", o.server_threads);
    std::printf(")");
  }
  std::printf(", %d %s x window %d, %.1f s after %.1f s warm-up, terrain %d^2 (%.2f M triangles)\n",
              o.streams, o.direct ? "threads" : "streams", o.direct ? 1 : o.window, window_s,
              o.warmup_s, o.cells,
              static_cast<double>(scene_json["triangles"].get<uint64_t>()) / 1e6);
  std::printf("%-7s %-22s %8s %9s %8s %8s %8s %8s %7s\n", "sensor", "workload", "frames",
              "frames/s", "p50 ms", "p90 ms", "p99 ms", "max ms", "errors");
  for (size_t s = 0; s < sensors.size(); ++s) {
    Tally& t = totals[s];
    std::sort(t.latency_ms.begin(), t.latency_ms.end());
    const double fps = static_cast<double>(t.frames) / window_s;
    const Json latency = {{"p50", Percentile(t.latency_ms, 0.50)},
                          {"p90", Percentile(t.latency_ms, 0.90)},
                          {"p99", Percentile(t.latency_ms, 0.99)},
                          {"max", Percentile(t.latency_ms, 1.0)}};
    const uint64_t errors = ErrorCount(t.errors);
    total_frames += t.frames;
    total_errors += errors;
    j["sensors"][sensors[s].name] = {{"workload", sensors[s].workload},
                                     {"frames", t.frames},
                                     {"fps", fps},
                                     {"latency_ms", latency},
                                     {"sent", t.sent},
                                     {"received", t.received},
                                     {"error_count", errors},
                                     {"errors", ErrorsJson(t.errors)}};
    std::printf("%-7s %-22s %8llu %9.1f %8.2f %8.2f %8.2f %8.2f %7llu\n", sensors[s].name.c_str(),
                sensors[s].workload.c_str(), static_cast<unsigned long long>(t.frames), fps,
                latency["p50"].get<double>(), latency["p90"].get<double>(),
                latency["p99"].get<double>(), latency["max"].get<double>(),
                static_cast<unsigned long long>(errors));
    for (const auto& [code, n] : t.errors) {
      std::printf("        %s: %llu\n", StatusName(code), static_cast<unsigned long long>(n));
    }
  }
  const double total_fps = static_cast<double>(total_frames) / window_s;
  std::printf("%-7s %-22s %8llu %9.1f %44llu\n", "total", "",
              static_cast<unsigned long long>(total_frames), total_fps,
              static_cast<unsigned long long>(total_errors));
  j["total"] = {{"frames", total_frames}, {"fps", total_fps}, {"error_count", total_errors}};
  j["stream_errors"] = ErrorsJson(stream_errors);
  for (const auto& [code, n] : stream_errors) {
    std::printf("streams ended with %s: %llu\n", StatusName(code),
                static_cast<unsigned long long>(n));
  }
  if (!first_error.empty()) std::printf("first error: %s\n", first_error.c_str());
  const double client_cpu_window = client_cpu_end - client_cpu_begin;
  j["client_cpu_s"] = {{"window", client_cpu_window},
                       {"whole_run", ClientCpuSeconds() - client_cpu_start}};
  std::printf("client CPU %.2f s in the window (%.2f cores)\n", client_cpu_window,
              client_cpu_window / window_s);
  j["servers"] = Json::array();
  if (spawned) {
    for (const ServerProcess& p : spawned->servers()) {
      const double cpu = p.window_end.cpu_s - p.window_begin.cpu_s;
      j["servers"].push_back({{"address", p.address},
                              {"pid", p.pid},
                              {"rss_start_bytes", p.started.rss_bytes},
                              {"rss_loaded_bytes", p.loaded.rss_bytes},
                              {"rss_end_bytes", p.ended.rss_bytes},
                              {"rss_peak_bytes", p.ended.hwm_bytes},
                              {"cpu_window_s", cpu}});
      std::printf(
          "server %s pid %d: RSS start %.1f MiB, scene loaded %.1f MiB, end %.1f MiB (peak "
          "%.1f MiB); CPU %.2f s in the window (%.2f cores)\n",
          p.address.c_str(), p.pid, static_cast<double>(p.started.rss_bytes) / 1048576.0,
          static_cast<double>(p.loaded.rss_bytes) / 1048576.0,
          static_cast<double>(p.ended.rss_bytes) / 1048576.0,
          static_cast<double>(p.ended.hwm_bytes) / 1048576.0, cpu, cpu / window_s);
    }
  }
  if (!o.json_file.empty()) {
    std::ofstream out(o.json_file);
    out << j.dump(2) << "\n";
    if (!out) throw std::runtime_error("--json: cannot write '" + o.json_file + "'");
  }
  return total_errors == 0 ? 0 : 1;
}

std::vector<std::string> SplitList(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

}  // namespace
}  // namespace bathyray::load

int main(int argc, char** argv) {
  using bathyray::load::Options;
  CLI::App app{"load_bench: concurrent RenderStream load on render servers (or in-process)"};
  Options o;
  std::string servers, sensors = "sss";
  o.render_server = std::filesystem::read_symlink("/proc/self/exe").parent_path() /
                    "../render_server/render_server";
  auto* server_opt =
      app.add_option("--server", servers, "host:port[,host:port...] of running servers");
  auto* embedded_opt =
      app.add_flag("--embedded", o.embedded, "a RenderServer in this process (in-process channel)");
  auto* direct_opt = app.add_flag("--direct", o.direct, "no gRPC: call the renderers directly");
  auto* spawn_opt = app.add_option("--spawn-servers", o.spawn_servers,
                                   "start K render_server children on loopback")
                        ->check(CLI::Range(1, 64));
  app.add_option("--server-threads", o.server_threads,
                 "--threads of spawned/embedded servers (0 = one per core)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--render-server", o.render_server, "render_server binary for --spawn-servers")
      ->capture_default_str();
  app.add_option("--streams", o.streams, "concurrent streams (--direct: threads)")
      ->check(CLI::Range(1, 1024))
      ->capture_default_str();
  app.add_option("--window", o.window, "requests in flight per stream")
      ->check(CLI::Range(1, 4096))
      ->capture_default_str();
  app.add_option("--seconds", o.seconds, "measured seconds after the warm-up")
      ->check(CLI::Range(0.1, 86400.0))
      ->capture_default_str();
  app.add_option("--warmup", o.warmup_s, "warm-up seconds (not measured)")
      ->check(CLI::Range(0.0, 3600.0))
      ->capture_default_str();
  app.add_option("--sensor", sensors, "sss|mbes|echo|camera[,...]; requests cycle through them")
      ->capture_default_str();
  app.add_option("--cells", o.cells, "terrain grid n (n x n vertices, 0.5 m apart)")
      ->check(CLI::Range(16, 4001))
      ->capture_default_str();
  app.add_option("--json", o.json_file, "write the results as JSON to FILE");
  std::string dump_dir;
  app.add_option("--dump-requests", dump_dir,
                 "write the scene bundle and 500 requests to DIR for another client, and exit");
  server_opt->excludes(embedded_opt)->excludes(direct_opt)->excludes(spawn_opt);
  embedded_opt->excludes(direct_opt)->excludes(spawn_opt);
  direct_opt->excludes(spawn_opt);
  CLI11_PARSE(app, argc, argv);
  try {
    o.servers = bathyray::load::SplitList(servers);
    o.sensors = bathyray::load::SplitList(sensors);
    if (o.sensors.empty()) throw std::invalid_argument("--sensor: no sensor given");
    if (!dump_dir.empty()) return bathyray::load::DumpRequests(o, dump_dir);
    if (o.servers.empty() && !o.embedded && !o.direct && o.spawn_servers == 0) {
      throw std::invalid_argument(
          "give one of --server LIST, --spawn-servers K, --embedded or --direct");
    }
    if (o.spawn_servers > 0 && !std::filesystem::exists(o.render_server)) {
      throw std::invalid_argument("--render-server: '" + o.render_server.string() +
                                  "' does not exist");
    }
    for (const std::string& name : o.sensors) bathyray::load::MakeSensorCase(name);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "load_bench: %s\n", e.what());
    return 2;
  }
  try {
    return bathyray::load::Run(o);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "load_bench: %s\n", e.what());
    return 3;
  }
}
