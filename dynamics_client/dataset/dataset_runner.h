// `dynamics_client dataset`: N samples of a config flown over the render service (the
// embedded one, or a farm), several at once, then the dataset-wide files:
//   OUT/dataset.json            format "bathyray.dataset.v1", name, seed, samples, the
//                               config as flown, categories; a resumed run must match it
//   OUT/samples/NNNNNN/         one sample each (sample_runner.h)
//   OUT/annotations/side_scan.json, camera.json   COCO, merged in sample order
//   OUT/manifest.csv            kManifestCsvHeader, rows in sample order
//   OUT/yolo/side_scan.yaml, camera.yaml + side_scan_images.txt, camera_images.txt
//   OUT/summary.json            samples, images, frames, objects placed, labels per class
// Samples are independent and seeded by index, so the files do not depend on the farm,
// the concurrency or interruptions. Samples on a farm are pinned to servers (sample
// threads take servers in turn), so each server builds only its samples' scenes; the
// last samples (one per thread) are spread over the whole farm so that no server idles
// while the others finish; a sample that fails is flown again once over the farm.
#pragma once

#include <atomic>
#include <cstdint>
#include <cstdio>
#include <map>
#include <optional>
#include <string>

#include "dynamics_client/transport/channel_credentials.h"

namespace bathyray {

struct DatasetOptions {
  std::string config_path;
  std::string out_dir;
  std::string servers;  // "" = embedded
  ChannelSecurityOptions security;
  std::optional<uint64_t> seed;  // overrides DatasetConfig.seed
  uint32_t concurrent_samples = 0;  // 0: the config's, else 2 per server
  const std::atomic<bool>* stop = nullptr;
  std::FILE* progress = stderr;
  bool progress_terminal = false;
};

struct DatasetSummary {
  uint32_t samples_total = 0;
  uint32_t samples_done = 0;     // complete now, including resumed
  uint32_t samples_resumed = 0;  // found complete and skipped
  uint32_t samples_failed = 0;
  uint64_t images = 0;
  uint64_t frames = 0;
  uint64_t frames_this_run = 0;
  uint64_t objects_placed = 0;
  std::map<std::string, uint64_t> labels_per_class;
  bool interrupted = false;
  std::string first_error;
  double wall_time_s = 0.0;
  std::string render_description;
  // Embedded service only: the share of the flying time (from the first sample's start
  // to the last one's end) its render workers spent rendering; -1 for remote servers
  // (their /metrics give bathyray_worker_busy_seconds).
  double renderer_busy_fraction = -1.0;
};

// Throws std::runtime_error / std::invalid_argument for a bad config or an OUT that
// holds another dataset; failed samples are counted and reported, not thrown.
DatasetSummary RunDataset(const DatasetOptions& options);

}  // namespace bathyray
