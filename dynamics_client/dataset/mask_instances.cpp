#include "dynamics_client/dataset/mask_instances.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace bathyray {
namespace {

void CheckMaskSize(std::span<const uint16_t> mask, uint32_t width, uint32_t height) {
  const uint64_t expected = uint64_t{width} * height;
  if (mask.size() != expected) {
    throw std::invalid_argument("mask: size " + std::to_string(mask.size()) + " != width " +
                                std::to_string(width) + " x height " + std::to_string(height));
  }
}

}  // namespace

std::vector<MaskInstance> FindMaskInstances(std::span<const uint16_t> mask, uint32_t width,
                                            uint32_t height, uint64_t min_pixels) {
  CheckMaskSize(mask, width, height);
  // One slot per possible id: a mask has at most 65534 object ids, and a flat table keeps
  // the pass over the pixels branch-light.
  std::vector<MaskInstance> by_id(65536);
  for (uint32_t y = 0; y < height; ++y) {
    const uint16_t* row = mask.data() + uint64_t{y} * width;
    for (uint32_t x = 0; x < width; ++x) {
      const uint16_t id = row[x];
      if (id == kMaskSeabedId || id == kMaskOpenWaterId) continue;
      MaskInstance& inst = by_id[id];
      if (inst.pixel_count == 0) {
        inst.object_id = id;
        inst.x_min = inst.x_max = x;
        inst.y_min = inst.y_max = y;
      } else {
        inst.x_min = std::min(inst.x_min, x);
        inst.x_max = std::max(inst.x_max, x);
        inst.y_max = y;  // rows are visited in increasing y
      }
      ++inst.pixel_count;
    }
  }
  std::vector<MaskInstance> instances;
  for (const MaskInstance& inst : by_id) {
    if (inst.pixel_count > 0 && inst.pixel_count >= min_pixels) instances.push_back(inst);
  }
  return instances;
}

std::vector<uint32_t> MaskRle(std::span<const uint16_t> mask, uint32_t width, uint32_t height,
                              uint16_t id) {
  CheckMaskSize(mask, width, height);
  if (width == 0 || height == 0) return {0};
  MaskInstance whole_image;
  whole_image.object_id = id;
  whole_image.x_max = width - 1;
  whole_image.y_max = height - 1;
  return MaskRle(mask, width, height, whole_image);
}

std::vector<uint32_t> MaskRle(std::span<const uint16_t> mask, uint32_t width, uint32_t height,
                              const MaskInstance& instance) {
  CheckMaskSize(mask, width, height);
  if (instance.object_id > 65535 || instance.x_min > instance.x_max ||
      instance.y_min > instance.y_max || instance.x_max >= width || instance.y_max >= height) {
    throw std::invalid_argument(
        "MaskRle: instance " + std::to_string(instance.object_id) + " box x " +
        std::to_string(instance.x_min) + ".." + std::to_string(instance.x_max) + ", y " +
        std::to_string(instance.y_min) + ".." + std::to_string(instance.y_max) + " not inside " +
        std::to_string(width) + " x " + std::to_string(height));
  }
  const uint16_t id = static_cast<uint16_t>(instance.object_id);
  std::vector<uint32_t> counts;
  bool current = false;
  uint64_t run = 0;
  const auto add = [&](bool value, uint64_t n) {
    if (n == 0) return;
    if (value != current) {
      counts.push_back(static_cast<uint32_t>(run));
      run = 0;
      current = value;
    }
    run += n;
  };
  // Outside the box every pixel is a zero: whole columns left and right of it, and the
  // rows above and below it in each of its columns.
  add(false, uint64_t{instance.x_min} * height);
  for (uint32_t x = instance.x_min; x <= instance.x_max; ++x) {
    add(false, instance.y_min);
    for (uint32_t y = instance.y_min; y <= instance.y_max; ++y)
      add(mask[uint64_t{y} * width + x] == id, 1);
    add(false, height - 1 - instance.y_max);
  }
  add(false, uint64_t{width - 1 - instance.x_max} * height);
  counts.push_back(static_cast<uint32_t>(run));
  return counts;
}

}  // namespace bathyray
