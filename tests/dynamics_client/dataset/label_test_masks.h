// Test helpers for the label writers: seeded random object-id masks with the awkward
// cases (objects touching every border, a single-pixel object, seabed and open water),
// and an independent decoder of COCO uncompressed RLE.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <vector>

#include "proto/random.h"

namespace bathyray::testing {

struct TestMask {
  uint32_t width = 0;
  uint32_t height = 0;
  std::vector<uint16_t> ids;  // row-major
  uint16_t At(uint32_t x, uint32_t y) const { return ids[uint64_t{y} * width + x]; }
  uint16_t& At(uint32_t x, uint32_t y) { return ids[uint64_t{y} * width + x]; }
};

// Seabed (0) with patches of open water (65535), random rectangles of ids 1..8 (some
// overlapping, so shapes are not boxes), id 100 along the whole left column and the
// bottom row (touches three borders), id 200 on the right column and top row, and id 300
// as a single pixel placed last (so nothing overwrites it).
inline TestMask RandomTestMask(uint64_t seed) {
  SplitMix64 rng(seed);
  TestMask mask;
  mask.width = 3 + static_cast<uint32_t>(rng.NextU64() % 40);
  mask.height = 3 + static_cast<uint32_t>(rng.NextU64() % 40);
  mask.ids.assign(uint64_t{mask.width} * mask.height, 0);
  const auto below = [&rng](uint32_t n) { return static_cast<uint32_t>(rng.NextU64() % n); };
  for (int k = 0; k < 12; ++k) {
    const uint16_t id = k < 2 ? uint16_t{65535} : static_cast<uint16_t>(1 + below(8));
    const uint32_t x0 = below(mask.width), y0 = below(mask.height);
    const uint32_t x1 = x0 + below(mask.width - x0), y1 = y0 + below(mask.height - y0);
    for (uint32_t y = y0; y <= y1; ++y) {
      for (uint32_t x = x0; x <= x1; ++x) {
        // Speckle holes: the object's pixels need not fill its box.
        if (rng.NextUniform() < 0.8) mask.At(x, y) = id;
      }
    }
  }
  for (uint32_t y = 0; y < mask.height; ++y) mask.At(0, y) = 100;
  for (uint32_t x = 0; x < mask.width; ++x) mask.At(x, mask.height - 1) = 100;
  for (uint32_t y = 0; y + 1 < mask.height; ++y) mask.At(mask.width - 1, y) = 200;
  for (uint32_t x = 1; x < mask.width; ++x) mask.At(x, 0) = 200;
  mask.At(1 + below(mask.width - 2), 1 + below(mask.height - 2)) = 300;
  return mask;
}

// Decodes COCO uncompressed RLE (column-major runs, zeros first) to a row-major 0/1 mask.
inline std::vector<uint8_t> DecodeCocoRle(const std::vector<uint32_t>& counts, uint32_t width,
                                          uint32_t height) {
  std::vector<uint8_t> column_major;
  uint8_t value = 0;
  for (const uint32_t run : counts) {
    column_major.insert(column_major.end(), run, value);
    value = static_cast<uint8_t>(1 - value);
  }
  if (column_major.size() != uint64_t{width} * height) {
    throw std::runtime_error("RLE covers " + std::to_string(column_major.size()) + " pixels");
  }
  std::vector<uint8_t> row_major(column_major.size());
  for (uint32_t x = 0; x < width; ++x) {
    for (uint32_t y = 0; y < height; ++y) {
      row_major[uint64_t{y} * width + x] = column_major[uint64_t{x} * height + y];
    }
  }
  return row_major;
}

}  // namespace bathyray::testing
