// Object instances in an object-id mask (the label image of a sonar waterfall or a
// camera frame): per-id pixel bounding boxes and pixel counts, and the COCO
// uncompressed run-length encoding of one id's binary mask.
//
// Mask layout: uint16, row-major, width x height, pixel (x, y) at mask[y * width + x],
// x to the right and y down from the top-left pixel. Id 0 is the seabed (terrain) and
// 65535 open water (no return); every other value is an object id.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

namespace bathyray {

inline constexpr uint16_t kMaskSeabedId = 0;
inline constexpr uint16_t kMaskOpenWaterId = 65535;

struct MaskInstance {
  uint32_t object_id = 0;
  // Inclusive pixel indices of the extreme pixels, from the top-left pixel. The COCO box
  // [x_min, y_min, x_max - x_min + 1, y_max - y_min + 1] encloses every pixel exactly.
  uint32_t x_min = 0;
  uint32_t y_min = 0;
  uint32_t x_max = 0;
  uint32_t y_max = 0;
  uint64_t pixel_count = 0;

  uint32_t BoxWidth() const { return x_max - x_min + 1; }
  uint32_t BoxHeight() const { return y_max - y_min + 1; }
};

// Instances of every id in mask except kMaskSeabedId and kMaskOpenWaterId that have at
// least min_pixels pixels, sorted by object_id. All pixels of one id form one instance,
// connected or not. Throws std::invalid_argument if mask.size() != width * height.
std::vector<MaskInstance> FindMaskInstances(std::span<const uint16_t> mask, uint32_t width,
                                            uint32_t height, uint64_t min_pixels);

// COCO uncompressed RLE of (mask == id): run lengths over the column-major flattening
// (x outer, y inner, as pycocotools' Fortran-order masks), alternating and starting with
// a run of zeros, which is 0 when pixel (0, 0) belongs to id. The counts sum to
// width * height. Throws std::invalid_argument if mask.size() != width * height.
std::vector<uint32_t> MaskRle(std::span<const uint16_t> mask, uint32_t width, uint32_t height,
                              uint16_t id);

// The same counts for instance.object_id, reading only the pixels inside the instance's box
// (every pixel outside it is known not to be the object): cost ~ box area, not image area.
// The box must come from FindMaskInstances on this mask. Throws std::invalid_argument on a
// size mismatch, a box outside the image or an object_id above 65535.
std::vector<uint32_t> MaskRle(std::span<const uint16_t> mask, uint32_t width, uint32_t height,
                              const MaskInstance& instance);

}  // namespace bathyray
