#include "dynamics_client/dataset/dataset_runner.h"

#include <chrono>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "dynamics_client/dataset/coco_writer.h"
#include "dynamics_client/dataset/dataset_config.h"
#include "dynamics_client/dataset/dataset_json.h"
#include "dynamics_client/dataset/progress_meter.h"
#include "dynamics_client/dataset/sample_context.h"
#include "dynamics_client/dataset/sample_runner.h"
#include "dynamics_client/dataset/sample_setup.h"
#include "dynamics_client/dataset/yolo_writer.h"
#include "dynamics_client/mission/mission_runner.h"
#include "dynamics_client/transport/render_connection.h"

namespace bathyray {
namespace {

namespace fs = std::filesystem;

std::vector<CocoCategory> Categories(const LoadedCatalogue& catalogue) {
  std::vector<CocoCategory> categories;
  for (int i = 0; i < catalogue.spec.objects_size(); ++i) {
    categories.push_back({static_cast<uint32_t>(i + 1), catalogue.spec.objects(i).class_name(), "object"});
  }
  return categories;
}

std::vector<std::string> SplitServers(const std::string& servers) {
  std::vector<std::string> list;
  std::stringstream stream(servers);
  std::string item;
  while (std::getline(stream, item, ',')) {
    if (!item.empty()) list.push_back(item);
  }
  return list;
}

std::string ReadAll(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  std::stringstream text;
  text << file.rdbuf();
  return text.str();
}

// dataset.json: what the dataset is; a second run into the same folder must match it.
std::string DatasetJsonText(const DatasetSetup& setup, uint64_t seed) {
  nlohmann::ordered_json json;
  json["format"] = "bathyray.dataset.v1";
  json["name"] = setup.config.name();
  json["seed"] = seed;
  json["samples"] = setup.config.samples();
  json["config"] = ProtoToJson(setup.config);
  json["vehicle"] = setup.vehicle.name();
  nlohmann::ordered_json categories = nlohmann::ordered_json::array();
  for (const CocoCategory& category : Categories(setup.catalogue)) {
    categories.push_back({{"id", category.id}, {"name", category.name}, {"supercategory", category.supercategory}});
  }
  json["categories"] = categories;
  return json.dump(2) + "\n";
}

void WriteDatasetFiles(const DatasetSetup& setup, uint64_t seed, const std::string& out_dir,
                       const DatasetSummary& summary) {
  const std::vector<CocoCategory> categories = Categories(setup.catalogue);
  fs::create_directories(fs::path(out_dir) / "annotations");
  fs::create_directories(fs::path(out_dir) / "yolo");
  const uint32_t n = setup.config.samples();
  std::vector<std::string> side_scan, camera;
  std::string manifest = std::string(kManifestCsvHeader) + "\n";
  std::string side_scan_images, camera_images;
  for (uint32_t i = 0; i < n; ++i) {
    const std::string dir = SampleDir(out_dir, i);
    side_scan.push_back(dir + "/coco_side_scan.json");
    camera.push_back(dir + "/coco_camera.json");
    const std::string rows = ReadAll(dir + "/manifest.csv");
    manifest.append(rows);
    std::stringstream lines(rows);
    std::string line;
    while (std::getline(lines, line)) {
      // kind is the third column, the image the sixth (no quoting in these columns).
      std::vector<std::string> fields;
      std::stringstream cells(line);
      std::string cell;
      while (std::getline(cells, cell, ',')) fields.push_back(cell);
      if (fields.size() < 6 || fields[5].empty()) continue;
      if (fields[2] == "side_scan") side_scan_images += "./" + fields[5] + "\n";
      if (fields[2] == "camera") camera_images += "./" + fields[5] + "\n";
    }
  }
  const nlohmann::json info = {{"description", setup.config.name()},
                               {"version", "bathyray.dataset.v1"},
                               {"seed", seed}};
  MergeCocoFragments(side_scan, categories, info, out_dir + "/annotations/side_scan.json");
  MergeCocoFragments(camera, categories, info, out_dir + "/annotations/camera.json");
  WriteTextFile(manifest, out_dir + "/manifest.csv");
  WriteTextFile(side_scan_images, out_dir + "/yolo/side_scan_images.txt");
  WriteTextFile(camera_images, out_dir + "/yolo/camera_images.txt");
  std::vector<std::string> names;
  for (const CocoCategory& category : categories) names.push_back(category.name);
  WriteYoloDatasetYaml(out_dir + "/yolo/side_scan.yaml", names, "side_scan_images.txt", "side_scan_images.txt");
  WriteYoloDatasetYaml(out_dir + "/yolo/camera.yaml", names, "camera_images.txt", "camera_images.txt");

  nlohmann::ordered_json json;
  json["samples"] = summary.samples_done;
  json["images"] = summary.images;
  json["frames"] = summary.frames;
  json["objects_placed"] = summary.objects_placed;
  nlohmann::ordered_json per_class = nlohmann::ordered_json::object();
  for (const CocoCategory& category : categories) {
    const auto it = summary.labels_per_class.find(category.name);
    per_class[category.name] = it == summary.labels_per_class.end() ? 0 : it->second;
  }
  json["labels_per_class"] = per_class;
  WriteJsonFile(json, out_dir + "/summary.json");
}

}  // namespace

DatasetSummary RunDataset(const DatasetOptions& options) {
  const auto wall_start = std::chrono::steady_clock::now();
  const DatasetSetup setup = LoadDatasetSetup(options.config_path);
  const uint64_t seed = options.seed.value_or(setup.config.seed());
  const uint32_t n = setup.config.samples();

  fs::create_directories(options.out_dir);
  const std::string dataset_json_path = options.out_dir + "/dataset.json";
  const std::string dataset_json = DatasetJsonText(setup, seed);
  if (fs::exists(dataset_json_path)) {
    if (ReadAll(dataset_json_path) != dataset_json) {
      throw std::runtime_error(options.out_dir +
                               " holds a dataset of another config or seed (dataset.json differs); "
                               "give another --out, or remove it");
    }
  } else {
    WriteTextFile(dataset_json, dataset_json_path);
  }

  DatasetSummary summary;
  summary.samples_total = n;
  std::vector<SampleReport> reports(n);
  std::vector<bool> done(n, false);
  std::vector<uint32_t> todo;
  for (uint32_t i = 0; i < n; ++i) {
    if (ReadSampleReport(options.out_dir, i, &reports[i]) &&
        reports[i].seed == DatasetSampleSeed(seed, i)) {
      done[i] = true;
      ++summary.samples_resumed;
    } else {
      todo.push_back(i);
    }
  }

  // One connection per server, so a sample's scene is built on one server only; and
  // the whole farm for samples flown again.
  std::vector<std::unique_ptr<RenderConnection>> connections;
  std::unique_ptr<RenderConnection> farm;
  const std::vector<std::string> servers = SplitServers(options.servers);
  if (servers.size() <= 1) {
    connections.push_back(RenderConnection::Open(options.servers, options.security));
  } else {
    for (const std::string& server : servers) {
      connections.push_back(RenderConnection::Open(server, options.security));
    }
    farm = RenderConnection::Open(options.servers, options.security);
  }
  summary.render_description = farm ? farm->description() : connections.front()->description();
  const uint32_t concurrent =
      options.concurrent_samples > 0   ? options.concurrent_samples
      : setup.config.concurrent_samples() > 0 ? setup.config.concurrent_samples()
                                              : static_cast<uint32_t>(2 * connections.size());
  const uint32_t threads = std::max<uint32_t>(1, std::min<uint32_t>(concurrent, static_cast<uint32_t>(todo.size())));

  ProgressMeter meter(options.progress, options.progress_terminal, n, summary.samples_resumed);
  std::mutex mutex;
  size_t next = 0;
  size_t processed = 0;
  bool interrupted = false;
  const auto worker = [&](uint32_t thread_index) {
    RenderConnection& own = *connections[thread_index % connections.size()];
    while (true) {
      uint32_t index = 0;
      bool tail = false;
      {
        std::lock_guard<std::mutex> lock(mutex);
        if (next >= todo.size() || interrupted) return;
        // The last samples (one per thread) go to the whole farm: a pinned server that
        // has nothing left to start would otherwise idle while the others finish.
        tail = todo.size() - next <= threads;
        index = todo[next++];
      }
      std::string error;
      for (int attempt = 0; attempt < 2; ++attempt) {
        RenderConnection& connection = (attempt == 0 && !tail) || !farm ? own : *farm;
        try {
          SampleReport report = RunSample(setup, seed, index, connection, options.out_dir, options.stop);
          std::lock_guard<std::mutex> lock(mutex);
          reports[index] = report;
          done[index] = true;
          summary.frames_this_run += report.frames_ok;
          uint64_t labels = 0;
          for (const auto& [name, count] : report.labels_per_class) labels += count;
          char note[128];
          std::snprintf(note, sizeof(note), "sample %u: %llu images, %llu labels, %.1f s", index,
                        static_cast<unsigned long long>(report.images),
                        static_cast<unsigned long long>(labels), report.wall_time_s);
          meter.ItemDone(note);
          ++processed;
          error.clear();
          break;
        } catch (const RunInterrupted&) {
          std::lock_guard<std::mutex> lock(mutex);
          interrupted = true;
          return;
        } catch (const std::exception& e) {
          error = e.what();
          if (options.stop != nullptr && options.stop->load()) {
            std::lock_guard<std::mutex> lock(mutex);
            interrupted = true;
            return;
          }
        }
      }
      if (!error.empty()) {
        std::lock_guard<std::mutex> lock(mutex);
        ++summary.samples_failed;
        ++processed;
        if (summary.first_error.empty()) summary.first_error = error;
        std::fprintf(options.progress, "%sdataset: sample %u failed: %s\n",
                     options.progress_terminal ? "\n" : "", index, error.c_str());
      }
    }
  };
  const auto [busy_start_s, workers] = connections.front()->EmbeddedWorkerBusy();
  const auto fly_start = std::chrono::steady_clock::now();
  std::vector<std::thread> pool;
  for (uint32_t t = 0; t < threads && !todo.empty(); ++t) pool.emplace_back(worker, t);
  if (options.progress_terminal) {
    while (true) {
      {
        std::lock_guard<std::mutex> lock(mutex);
        if (processed == todo.size() || interrupted) break;
        if (options.stop != nullptr && options.stop->load()) break;
        meter.Redraw();
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(250));
    }
  }
  for (std::thread& thread : pool) thread.join();
  meter.Finish();
  const double fly_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - fly_start).count();
  if (workers > 0 && fly_s > 0.0 && !todo.empty()) {
    summary.renderer_busy_fraction =
        (connections.front()->EmbeddedWorkerBusy().first - busy_start_s) / (fly_s * workers);
  }
  summary.interrupted = interrupted || (options.stop != nullptr && options.stop->load());

  for (uint32_t i = 0; i < n; ++i) {
    if (!done[i]) continue;
    ++summary.samples_done;
    summary.images += reports[i].images;
    summary.frames += reports[i].frames_ok;
    summary.objects_placed += reports[i].objects_placed;
    for (const auto& [name, count] : reports[i].labels_per_class) summary.labels_per_class[name] += count;
  }
  if (summary.samples_done == n) WriteDatasetFiles(setup, seed, options.out_dir, summary);
  summary.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return summary;
}

}  // namespace bathyray
