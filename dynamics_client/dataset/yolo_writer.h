// YOLO (ultralytics / darknet) detection labels: one text file per image with one line
// per instance, "class cx cy w h", the box centre and size normalised by the image width
// and height to [0, 1], 6 decimals. The box is the COCO box (pixel edges: x_min to
// x_max + 1), so YOLO and COCO labels of a sample agree exactly.
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "dynamics_client/dataset/mask_instances.h"

namespace bathyray {

// One label line (no newline) of an instance of a width x height image.
std::string YoloLabelLine(uint32_t class_index, const MaskInstance& instance, uint32_t width,
                          uint32_t height);

// Writes (truncates) path with one line per instance, in the given order; no instances
// gives an empty file (a background image). class_index_of maps object_id to the 0-based
// class and may throw for an object without one. Throws std::invalid_argument if a box
// is not inside the image, std::runtime_error if the file cannot be written.
void WriteYoloLabels(const std::string& path, std::span<const MaskInstance> instances,
                     const std::function<uint32_t(uint32_t object_id)>& class_index_of,
                     uint32_t width, uint32_t height);

// The dataset file for ultralytics: train/val image folders relative to the dataset root
// (labels are found by replacing "images" with "labels" in the path), nc and the class
// names in class-index order. dataset_root is written as "path:" when not empty; without
// it ultralytics takes the yaml's folder as the root, but resolves a relative yaml path
// against its own datasets_dir, so users pass the yaml by absolute path. Throws
// std::invalid_argument on no names, an empty name or a control character,
// std::runtime_error if the file cannot be written.
void WriteYoloDatasetYaml(const std::string& path, std::span<const std::string> class_names,
                          std::string_view train_images = "images",
                          std::string_view val_images = "images",
                          std::string_view dataset_root = "");

}  // namespace bathyray
