// What the dataset writers of one sample share: where the sample goes, its world (the
// objects the labels name), the output settings, and what the sample adds to the
// dataset-wide files (COCO fragments, manifest rows, counts). One sample is written by
// one thread; nothing here is shared between samples.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "bathyray/v1/dataset.pb.h"
#include "dynamics_client/dataset/coco_writer.h"
#include "dynamics_client/dataset/world_generator.h"

namespace bathyray {

// The columns of manifest.csv, one row per image or file set a sensor wrote.
inline constexpr const char* kManifestCsvHeader =
    "sample,sensor,kind,frame,t_s,image,mask,data,labels,sidecar,width,height,objects_labelled";

// XTF time of t_s = 0 of sample 0: 2026-01-01T00:00:00Z; sample k starts k hours later.
inline constexpr double kDatasetEpochUnixS = 1767225600.0;

struct SampleOutputs {
  CocoDataset side_scan_coco;
  CocoDataset camera_coco;
  std::vector<std::string> manifest_rows;
  std::map<std::string, uint64_t> labels_per_class;  // annotations, by class name
  uint64_t images = 0;
  uint64_t frames_failed = 0;
};

struct SampleContext {
  uint32_t sample_index = 0;
  std::string sample_name;  // "000012"
  std::string dataset_dir;  // the --out folder
  std::string sample_dir;   // dataset_dir/samples/000012
  const GeneratedWorld* world = nullptr;
  const v1::DatasetOutput* output = nullptr;
  SampleOutputs* outputs = nullptr;

  const WorldObject* FindObject(uint32_t object_id) const {
    for (const WorldObject& object : world->objects) {
      if (object.object_id == object_id) return &object;
    }
    return nullptr;
  }
  // A path under the sample folder, relative to the dataset folder (as the labels and
  // the manifest name files).
  std::string Relative(const std::string& path_in_sample) const {
    return "samples/" + sample_name + "/" + path_in_sample;
  }
  std::string Absolute(const std::string& path_in_sample) const {
    return sample_dir + "/" + path_in_sample;
  }
  // Grey scale of waterfalls and water-column images: output.side_scan_min/max_db,
  // both unset meaning 100..190 dB.
  bool db_range_set() const { return output->side_scan_min_db() != 0.0 || output->side_scan_max_db() != 0.0; }
  double image_min_db() const { return db_range_set() ? output->side_scan_min_db() : 100.0; }
  double image_max_db() const { return db_range_set() ? output->side_scan_max_db() : 190.0; }
  uint64_t min_label_pixels() const {
    return output->min_label_pixels() > 0 ? output->min_label_pixels() : 4;
  }
};

}  // namespace bathyray
