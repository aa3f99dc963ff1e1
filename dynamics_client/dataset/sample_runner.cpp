#include "dynamics_client/dataset/sample_runner.h"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "dynamics_client/dataset/camera_sample_log.h"
#include "dynamics_client/dataset/dataset_json.h"
#include "dynamics_client/dataset/multibeam_sample_log.h"
#include "dynamics_client/dataset/sample_context.h"
#include "dynamics_client/dataset/sample_setup.h"
#include "dynamics_client/dataset/side_scan_sample_log.h"
#include "dynamics_client/dataset/world_generator.h"
#include "dynamics_client/mission/mission_runner.h"

namespace bathyray {
namespace {

namespace fs = std::filesystem;

// The scene as files next to the sample, with the contents replaced by file names, so
// `dynamics_client render --scene samples/N/scene/scene.json` renders the same world.
void WriteSceneFiles(const v1::SceneDescription& scene, const std::string& dir) {
  fs::create_directories(fs::path(dir) / "objects");
  v1::SceneDescription named = scene;
  v1::SceneFile* terrain = named.mutable_terrain()->mutable_file();
  WriteTextFile(terrain->content(), dir + "/" + terrain->name());
  terrain->clear_content();
  if (named.terrain().has_material_map()) {
    v1::SceneFile* map = named.mutable_terrain()->mutable_material_map()->mutable_file();
    WriteTextFile(map->content(), dir + "/" + map->name());
    map->clear_content();
  }
  std::set<std::string> written;
  for (v1::SceneObject& object : *named.mutable_objects()) {
    v1::SceneFile* mesh = object.mutable_mesh();
    const std::string base = fs::path(mesh->name()).filename().string();
    if (written.insert(base).second) WriteTextFile(mesh->content(), dir + "/objects/" + base);
    mesh->set_name("objects/" + base);
    mesh->clear_content();
  }
  nlohmann::ordered_json json = ProtoToJson(named);
  WriteJsonFile(json, dir + "/scene.json");
}

}  // namespace

std::string SampleName(uint32_t sample_index) {
  char name[16];
  std::snprintf(name, sizeof(name), "%06u", sample_index);
  return name;
}

std::string SampleDir(const std::string& dataset_dir, uint32_t sample_index) {
  return (fs::path(dataset_dir) / "samples" / SampleName(sample_index)).string();
}

SampleReport RunSample(const DatasetSetup& setup, uint64_t dataset_seed, uint32_t sample_index,
                       RenderConnection& connection, const std::string& dataset_dir,
                       const std::atomic<bool>* stop) {
  const uint64_t seed = DatasetSampleSeed(dataset_seed, sample_index);
  const GeneratedWorld world =
      GenerateWorld(setup.config, setup.catalogue, setup.config_dir, seed, SwathHalfWidthM(setup.config));
  return RunSampleWorld(setup, world, seed, sample_index, connection, dataset_dir, stop);
}

SampleReport RunSampleWorld(const DatasetSetup& setup, const GeneratedWorld& world,
                            uint64_t sample_seed, uint32_t sample_index,
                            RenderConnection& connection, const std::string& dataset_dir,
                            const std::atomic<bool>* stop) {
  const auto wall_start = std::chrono::steady_clock::now();
  const std::string dir = SampleDir(dataset_dir, sample_index);
  std::error_code ignored;
  fs::remove_all(dir, ignored);
  fs::create_directories(dir);
  struct RemoveUnlessDone {
    std::string dir;
    bool done = false;
    ~RemoveUnlessDone() {
      if (!done) {
        std::error_code error;
        fs::remove_all(dir, error);
      }
    }
  } guard{dir};

  SampleReport report;
  report.index = sample_index;
  report.seed = sample_seed;
  report.objects_placed = static_cast<uint32_t>(world.objects.size());
  WriteTextFile(DescribeWorldJson(world), dir + "/world.json");
  WriteSceneFiles(world.scene, dir + "/scene");
  const RunSetup run = MakeSampleRunSetup(setup, world, sample_index, report.seed);

  SampleOutputs outputs;
  SampleContext context;
  context.sample_index = sample_index;
  context.sample_name = SampleName(sample_index);
  context.dataset_dir = dataset_dir;
  context.sample_dir = dir;
  context.world = &world;
  context.output = &setup.config.output();
  context.outputs = &outputs;

  RunOptions options;
  options.stop = stop;
  options.make_sensor_log = [&](const v1::SensorConfig& config,
                                const std::string& base_path) -> std::unique_ptr<SensorLog> {
    if (config.has_side_scan()) return MakeSideScanSampleLog(config, context);
    if (config.has_camera()) return MakeCameraSampleLog(config, context);
    if (config.has_multibeam()) return MakeMultibeamSampleLog(config, context);
    return MakeSensorLog(config, base_path);
  };
  const RunSummary summary = RunMission(run, connection, dir, options);
  if (summary.frames_failed > 0) {
    throw std::runtime_error("sample " + context.sample_name + ": " +
                             std::to_string(summary.frames_failed) + " frames failed; first: " +
                             summary.first_error);
  }
  WriteRunJson(run, summary, dir + "/run.json");
  outputs.side_scan_coco.WriteFragment(dir + "/coco_side_scan.json");
  outputs.camera_coco.WriteFragment(dir + "/coco_camera.json");
  std::string manifest;
  for (const std::string& row : outputs.manifest_rows) {
    manifest.append(row);
    manifest.push_back('\n');
  }
  WriteTextFile(manifest, dir + "/manifest.csv");

  report.scene_id = summary.scene_id;
  report.images = outputs.images;
  report.frames_ok = summary.frames_ok;
  report.frames_failed = summary.frames_failed;
  report.labels_per_class = outputs.labels_per_class;
  nlohmann::ordered_json json = {{"sample", sample_index},
                                 {"seed", report.seed},
                                 {"scene_id", report.scene_id},
                                 {"images", report.images},
                                 {"frames", report.frames_ok},
                                 {"objects_placed", report.objects_placed},
                                 {"labels_per_class", report.labels_per_class}};
  WriteJsonFile(json, dir + "/sample.json");
  guard.done = true;
  report.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return report;
}

bool ReadSampleReport(const std::string& dataset_dir, uint32_t sample_index, SampleReport* report) {
  const std::string path = SampleDir(dataset_dir, sample_index) + "/sample.json";
  std::ifstream file(path);
  if (!file) return false;
  try {
    const nlohmann::json json = nlohmann::json::parse(file);
    report->index = sample_index;
    report->seed = json.at("seed").get<uint64_t>();
    report->scene_id = json.at("scene_id").get<std::string>();
    report->images = json.at("images").get<uint64_t>();
    report->frames_ok = json.at("frames").get<uint64_t>();
    report->objects_placed = json.at("objects_placed").get<uint32_t>();
    report->labels_per_class = json.at("labels_per_class").get<std::map<std::string, uint64_t>>();
    return true;
  } catch (const std::exception&) {
    return false;
  }
}

}  // namespace bathyray
