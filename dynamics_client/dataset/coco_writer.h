// COCO instance-segmentation files (Lin et al. 2014, the format of cocodataset.org and
// pycocotools): images, annotations with uncompressed RLE masks, categories.
//
// Output is deterministic: fixed key order (info, licenses, images, annotations,
// categories; within an annotation id, image_id, category_id, bbox, area, segmentation,
// iscrowd, then the extra fields in sorted key order), integers wherever COCO uses them
// (bbox and area are pixel counts), nlohmann's shortest round-trip text for any double
// in the extra fields, one image or annotation per line. Same additions -> same bytes.
//
// A dataset is built from fragments: each sample writes its images and annotations with
// local ids to a fragment file, and MergeCocoFragments joins them in the given order,
// numbering image and annotation ids 1..N. Merging the fragments of a split gives the
// same bytes as adding everything to one CocoDataset and calling Write.
//
// Not thread-safe; one CocoDataset per sample.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <vector>

#include "dynamics_client/dataset/mask_instances.h"

namespace bathyray {

struct CocoCategory {
  uint32_t id = 0;
  std::string name;
  std::string supercategory;
};

struct CocoCounts {
  uint64_t images = 0;
  uint64_t annotations = 0;
};

class CocoDataset {
 public:
  // Throws std::invalid_argument on a duplicate id or an empty name.
  void AddCategory(uint32_t id, std::string name, std::string supercategory);
  // The "info" object of the written file (default {}).
  void SetInfo(nlohmann::json info);

  // Returns the image id (1, 2, ... in order of addition). extra: an object (or null) of
  // additional image fields, e.g. the sample seed; a key that COCO uses is rejected.
  // Throws std::invalid_argument on an empty file_name, a zero size or a bad extra.
  uint64_t AddImage(const std::string& file_name, uint32_t width, uint32_t height,
                    const nlohmann::json& extra = nlohmann::json::object());

  // bbox = [x_min, y_min, x_max - x_min + 1, y_max - y_min + 1], area = pixel_count,
  // segmentation = {"size": [height, width], "counts": rle_counts}, iscrowd = 0.
  // Returns the annotation id (1, 2, ...). Throws std::invalid_argument unless image_id
  // exists, the box lies inside the image, the counts sum to width * height, the
  // foreground runs sum to pixel_count (> 0), and extra is an object without COCO keys.
  uint64_t AddAnnotation(uint64_t image_id, uint32_t category_id, const MaskInstance& instance,
                         std::span<const uint32_t> rle_counts,
                         const nlohmann::json& extra = nlohmann::json::object());

  // The full COCO file. Throws std::invalid_argument if an annotation names a category
  // that was not added, std::runtime_error if the file cannot be written.
  void Write(const std::string& path) const;
  // {"images": [...], "annotations": [...]} with this dataset's local ids; categories
  // are checked at merge time.
  void WriteFragment(const std::string& path) const;

  uint64_t image_count() const { return images_.size(); }
  uint64_t annotation_count() const { return annotations_.size(); }

 private:
  struct ImageSize {
    uint32_t width;
    uint32_t height;
  };
  nlohmann::json info_ = nlohmann::json::object();
  std::vector<CocoCategory> categories_;
  std::vector<ImageSize> sizes_;
  std::vector<nlohmann::ordered_json> images_;
  std::vector<nlohmann::ordered_json> annotations_;
};

// Joins fragment files (CocoDataset::WriteFragment) into one COCO file at out_path: images
// and annotations in fragment order, ids renumbered 1..N, annotation image_ids remapped.
// Throws std::runtime_error naming the fragment path on unreadable or malformed input
// (duplicate image id, annotation of an unknown image, category not in categories).
CocoCounts MergeCocoFragments(std::span<const std::string> fragment_paths,
                              std::span<const CocoCategory> categories, const nlohmann::json& info,
                              const std::string& out_path);

}  // namespace bathyray
