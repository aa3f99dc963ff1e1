#include "dynamics_client/dataset/mask_instances.h"

#include <gtest/gtest.h>

#include <map>
#include <stdexcept>

#include "tests/dynamics_client/dataset/label_test_masks.h"

namespace bathyray {
namespace {

using testing::DecodeCocoRle;
using testing::RandomTestMask;
using testing::TestMask;

// Brute-force pixel counts per id of a mask.
std::map<uint16_t, uint64_t> CountPixels(const TestMask& mask) {
  std::map<uint16_t, uint64_t> counts;
  for (const uint16_t id : mask.ids) ++counts[id];
  return counts;
}

TEST(MaskInstancesTest, BoxesEncloseEveryPixelWithZeroSlackOnRandomMasks) {
  for (uint64_t seed = 1; seed <= 40; ++seed) {
    const TestMask mask = RandomTestMask(seed);
    const std::vector<MaskInstance> instances =
        FindMaskInstances(mask.ids, mask.width, mask.height, 1);
    std::map<uint16_t, uint64_t> expected = CountPixels(mask);
    expected.erase(kMaskSeabedId);
    expected.erase(kMaskOpenWaterId);
    ASSERT_EQ(instances.size(), expected.size()) << "seed " << seed;
    auto want = expected.begin();
    for (const MaskInstance& inst : instances) {
      ASSERT_EQ(inst.object_id, want->first) << "seed " << seed;  // sorted by id
      EXPECT_EQ(inst.pixel_count, want->second) << "seed " << seed;
      ++want;
      // Enclosure: no pixel of the object outside the box.
      bool on_left = false, on_right = false, on_top = false, on_bottom = false;
      for (uint32_t y = 0; y < mask.height; ++y) {
        for (uint32_t x = 0; x < mask.width; ++x) {
          if (mask.At(x, y) != inst.object_id) continue;
          EXPECT_TRUE(x >= inst.x_min && x <= inst.x_max && y >= inst.y_min && y <= inst.y_max)
              << "seed " << seed << " id " << inst.object_id << " pixel " << x << "," << y;
          on_left |= x == inst.x_min;
          on_right |= x == inst.x_max;
          on_top |= y == inst.y_min;
          on_bottom |= y == inst.y_max;
        }
      }
      // No slack: every edge of the box passes through a pixel of the object.
      EXPECT_TRUE(on_left && on_right && on_top && on_bottom)
          << "seed " << seed << " id " << inst.object_id;
    }
  }
}

TEST(MaskInstancesTest, BorderObjectsAndSinglePixelHaveExactBoxes) {
  const TestMask mask = RandomTestMask(7);
  const std::vector<MaskInstance> instances =
      FindMaskInstances(mask.ids, mask.width, mask.height, 1);
  std::map<uint32_t, MaskInstance> by_id;
  for (const MaskInstance& inst : instances) by_id[inst.object_id] = inst;
  ASSERT_EQ(by_id.count(100), 1u);
  ASSERT_EQ(by_id.count(200), 1u);
  ASSERT_EQ(by_id.count(300), 1u);
  const uint32_t w = mask.width, h = mask.height;
  EXPECT_EQ(by_id[100].x_min, 0u);
  EXPECT_EQ(by_id[100].x_max, w - 1);
  EXPECT_EQ(by_id[100].y_min, 0u);
  EXPECT_EQ(by_id[100].y_max, h - 1);
  EXPECT_EQ(by_id[200].x_min, 1u);
  EXPECT_EQ(by_id[200].x_max, w - 1);
  EXPECT_EQ(by_id[200].y_min, 0u);
  EXPECT_EQ(by_id[200].y_max, h - 2);
  const MaskInstance dot = by_id[300];
  EXPECT_EQ(dot.pixel_count, 1u);
  EXPECT_EQ(dot.x_min, dot.x_max);
  EXPECT_EQ(dot.y_min, dot.y_max);
  EXPECT_EQ(dot.BoxWidth(), 1u);
  EXPECT_EQ(dot.BoxHeight(), 1u);
  EXPECT_EQ(mask.At(dot.x_min, dot.y_min), 300);
}

TEST(MaskInstancesTest, RleDecodesToTheExactMaskOnRandomMasks) {
  for (uint64_t seed = 1; seed <= 40; ++seed) {
    const TestMask mask = RandomTestMask(seed);
    for (const uint16_t id : {uint16_t{1}, uint16_t{5}, uint16_t{100}, uint16_t{200}, uint16_t{300},
                              uint16_t{0}, uint16_t{65535}, uint16_t{4242}}) {
      const std::vector<uint32_t> counts = MaskRle(mask.ids, mask.width, mask.height, id);
      const std::vector<uint8_t> decoded = DecodeCocoRle(counts, mask.width, mask.height);
      for (size_t k = 0; k < decoded.size(); ++k) {
        ASSERT_EQ(decoded[k], mask.ids[k] == id ? 1 : 0)
            << "seed " << seed << " id " << id << " pixel " << k;
      }
      // Runs alternate, so only the first may be empty.
      for (size_t k = 1; k < counts.size(); ++k) {
        EXPECT_GT(counts[k], 0u) << "seed " << seed << " id " << id;
      }
    }
  }
}

TEST(MaskInstancesTest, BoxedRleEqualsTheFullScan) {
  for (uint64_t seed = 1; seed <= 40; ++seed) {
    const TestMask mask = RandomTestMask(seed);
    for (const MaskInstance& inst : FindMaskInstances(mask.ids, mask.width, mask.height, 1)) {
      EXPECT_EQ(MaskRle(mask.ids, mask.width, mask.height, inst),
                MaskRle(mask.ids, mask.width, mask.height, static_cast<uint16_t>(inst.object_id)))
          << "seed " << seed << " id " << inst.object_id;
    }
  }
  const std::vector<uint16_t> mask(6, 1);
  MaskInstance outside;
  outside.object_id = 1;
  outside.x_max = 3;
  EXPECT_THROW(MaskRle(mask, 3, 2, outside), std::invalid_argument);
  outside.x_max = 2;
  outside.object_id = 70000;
  EXPECT_THROW(MaskRle(mask, 3, 2, outside), std::invalid_argument);
}

TEST(MaskInstancesTest, RleFollowsPycocotoolsColumnMajorZerosFirst) {
  // 3 wide, 2 high:  row 0: 0 5 5   row 1: 5 0 0.
  // Column-major pixels: (0,0)=0 (0,1)=5 | (1,0)=5 (1,1)=0 | (2,0)=5 (2,1)=0 -> 0 1 1 0 1 0.
  const std::vector<uint16_t> mask = {0, 5, 5, 5, 0, 0};
  EXPECT_EQ(MaskRle(mask, 3, 2, 5), (std::vector<uint32_t>{1, 2, 1, 1, 1}));
  // Pixel (0,0) in the object: the leading zero run is empty.
  EXPECT_EQ(MaskRle(mask, 3, 2, 0), (std::vector<uint32_t>{0, 1, 2, 1, 1, 1}));
  EXPECT_EQ(MaskRle(mask, 3, 2, 9), (std::vector<uint32_t>{6}));
  const std::vector<uint16_t> full(6, 9);
  EXPECT_EQ(MaskRle(full, 3, 2, 9), (std::vector<uint32_t>{0, 6}));
}

TEST(MaskInstancesTest, InstancesBelowMinPixelsAreOmitted) {
  // id 3: 4 pixels, id 4: 5 pixels, id 6: 1 pixel; 0 and 65535 never reported.
  const std::vector<uint16_t> mask = {3, 3, 0,     4, 4,  //
                                      3, 3, 65535, 4, 4,  //
                                      0, 6, 65535, 4, 0};
  const auto ids_of = [&mask](uint64_t min_pixels) {
    std::vector<uint32_t> ids;
    for (const MaskInstance& inst : FindMaskInstances(mask, 5, 3, min_pixels))
      ids.push_back(inst.object_id);
    return ids;
  };
  EXPECT_EQ(ids_of(0), (std::vector<uint32_t>{3, 4, 6}));
  EXPECT_EQ(ids_of(1), (std::vector<uint32_t>{3, 4, 6}));
  EXPECT_EQ(ids_of(2), (std::vector<uint32_t>{3, 4}));
  EXPECT_EQ(ids_of(4), (std::vector<uint32_t>{3, 4}));
  EXPECT_EQ(ids_of(5), (std::vector<uint32_t>{4}));
  EXPECT_EQ(ids_of(6), (std::vector<uint32_t>{}));
  const std::vector<MaskInstance> all = FindMaskInstances(mask, 5, 3, 1);
  EXPECT_EQ(all[1].x_min, 3u);
  EXPECT_EQ(all[1].x_max, 4u);
  EXPECT_EQ(all[1].y_min, 0u);
  EXPECT_EQ(all[1].y_max, 2u);
  EXPECT_EQ(all[1].pixel_count, 5u);
}

TEST(MaskInstancesTest, SizeMismatchIsRejected) {
  const std::vector<uint16_t> mask(6, 1);
  EXPECT_THROW(FindMaskInstances(mask, 4, 2, 1), std::invalid_argument);
  EXPECT_THROW(MaskRle(mask, 2, 2, 1), std::invalid_argument);
  EXPECT_TRUE(FindMaskInstances(std::vector<uint16_t>{}, 0, 0, 1).empty());
  EXPECT_EQ(MaskRle(std::vector<uint16_t>{}, 0, 0, 1), (std::vector<uint32_t>{0}));
}

}  // namespace
}  // namespace bathyray
