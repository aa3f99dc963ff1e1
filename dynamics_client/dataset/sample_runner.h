// Generating, flying and writing one dataset sample into OUT/samples/NNNNNN/:
//   world.json           every draw of the world (world_generator.h)
//   scene/               the scene as files: scene.json (SceneDescription, files by
//                        name), terrain.asc, material_map.asc, objects/CLASS.off
//   run.json, trajectory.csv, sensors/...  the run (mission_runner.h) with the dataset
//                        writers of each sensor (side_scan/camera/multibeam_sample_log.h)
//   coco_side_scan.json, coco_camera.json, manifest.csv   this sample's part of the
//                        dataset-wide files (merged at the end)
//   sample.json          written last: the sample is complete (resume skips it)
#pragma once

#include <atomic>
#include <cstdint>
#include <map>
#include <string>

#include "dynamics_client/dataset/dataset_config.h"
#include "dynamics_client/dataset/world_generator.h"
#include "dynamics_client/transport/render_connection.h"

namespace bathyray {

struct SampleReport {
  uint32_t index = 0;
  uint64_t seed = 0;
  std::string scene_id;
  uint64_t images = 0;
  uint64_t frames_ok = 0;
  uint64_t frames_failed = 0;
  uint32_t objects_placed = 0;
  std::map<std::string, uint64_t> labels_per_class;
  double wall_time_s = 0.0;  // not written
};

std::string SampleName(uint32_t sample_index);
std::string SampleDir(const std::string& dataset_dir, uint32_t sample_index);

// Generates the world, flies the survey and writes the sample, replacing whatever the
// folder held. Throws RunInterrupted when stop is set (the folder is then removed),
// std::runtime_error when a frame failed (the folder is removed: a sample is complete
// or absent) or a file cannot be written.
SampleReport RunSample(const DatasetSetup& setup, uint64_t dataset_seed, uint32_t sample_index,
                       RenderConnection& connection, const std::string& dataset_dir,
                       const std::atomic<bool>* stop);

// The same over a world already generated (tests build worlds by hand); seed is the
// sample seed the world was drawn with.
SampleReport RunSampleWorld(const DatasetSetup& setup, const GeneratedWorld& world,
                            uint64_t sample_seed, uint32_t sample_index,
                            RenderConnection& connection, const std::string& dataset_dir,
                            const std::atomic<bool>* stop);

// The report of a finished sample from its sample.json; nullopt when the sample is
// absent or incomplete.
bool ReadSampleReport(const std::string& dataset_dir, uint32_t sample_index, SampleReport* report);

}  // namespace bathyray
