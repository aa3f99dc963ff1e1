#include "dynamics_client/dataset/yolo_writer.h"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "dynamics_client/dataset/coco_writer.h"
#include "proto/message_file.h"
#include "tests/dynamics_client/dataset/label_test_masks.h"

namespace bathyray {
namespace {

using testing::RandomTestMask;
using testing::TestMask;

std::string TempPath(const std::string& name) {
  return ::testing::TempDir() + "yolo_writer_test_" + name;
}

TEST(YoloWriterTest, KnownBoxGivesExactLine) {
  MaskInstance inst;
  inst.object_id = 9;
  inst.x_min = 0;
  inst.x_max = 9;  // 10 px of 20: cx 0.25, w 0.5
  inst.y_min = 3;
  inst.y_max = 3;  // 1 px of 8 at row 3: cy 3.5 / 8, h 1 / 8
  inst.pixel_count = 10;
  EXPECT_EQ(YoloLabelLine(4, inst, 20, 8), "4 0.250000 0.437500 0.500000 0.125000");
  inst.x_max = 19;
  inst.y_min = 0;
  inst.y_max = 7;
  EXPECT_EQ(YoloLabelLine(0, inst, 20, 8), "0 0.500000 0.500000 1.000000 1.000000");
  inst.x_max = 20;
  EXPECT_THROW(YoloLabelLine(0, inst, 20, 8), std::invalid_argument);
}

// The YOLO line of every instance, read back, is the COCO box [x, y, w, h] of that
// instance divided by the image size, to the 6 written decimals.
TEST(YoloWriterTest, LinesEqualTheCocoBoxesOnRandomMasks) {
  for (uint64_t seed = 1; seed <= 20; ++seed) {
    const TestMask mask = RandomTestMask(seed);
    const std::vector<MaskInstance> instances =
        FindMaskInstances(mask.ids, mask.width, mask.height, 1);
    CocoDataset coco;
    for (uint32_t c = 1; c <= 3; ++c) coco.AddCategory(c, "c" + std::to_string(c), "");
    const uint64_t image = coco.AddImage("a.png", mask.width, mask.height);
    for (const MaskInstance& inst : instances) {
      coco.AddAnnotation(
          image, 1 + inst.object_id % 3, inst,
          MaskRle(mask.ids, mask.width, mask.height, static_cast<uint16_t>(inst.object_id)));
    }
    const std::string coco_path = TempPath("coco.json");
    coco.Write(coco_path);
    const nlohmann::json json = nlohmann::json::parse(ReadFileBytes(coco_path));
    const std::string path = TempPath("labels.txt");
    WriteYoloLabels(
        path, instances, [](uint32_t object_id) { return object_id % 3; }, mask.width, mask.height);
    std::istringstream lines(ReadFileBytes(path));
    size_t k = 0;
    uint32_t cls = 0;
    double cx = 0, cy = 0, w = 0, h = 0;
    while (lines >> cls >> cx >> cy >> w >> h) {
      ASSERT_LT(k, json["annotations"].size());
      const nlohmann::json& a = json["annotations"][k];
      EXPECT_EQ(cls + 1, a["category_id"].get<uint32_t>());
      const double W = mask.width, H = mask.height;
      const double bx = a["bbox"][0], by = a["bbox"][1], bw = a["bbox"][2], bh = a["bbox"][3];
      // 6 decimals: each normalised value is within 5e-7 of the exact one.
      EXPECT_NEAR(cx, (bx + bw / 2) / W, 5.0001e-7) << "seed " << seed;
      EXPECT_NEAR(cy, (by + bh / 2) / H, 5.0001e-7) << "seed " << seed;
      EXPECT_NEAR(w, bw / W, 5.0001e-7) << "seed " << seed;
      EXPECT_NEAR(h, bh / H, 5.0001e-7) << "seed " << seed;
      // Back in pixels, the box edges are the COCO integers.
      EXPECT_EQ(std::lround((cx - w / 2) * W), std::lround(bx));
      EXPECT_EQ(std::lround((cx + w / 2) * W), std::lround(bx + bw));
      EXPECT_EQ(std::lround((cy - h / 2) * H), std::lround(by));
      EXPECT_EQ(std::lround((cy + h / 2) * H), std::lround(by + bh));
      EXPECT_TRUE(cx >= 0 && cx <= 1 && cy >= 0 && cy <= 1 && w > 0 && w <= 1 && h > 0 && h <= 1);
      ++k;
    }
    EXPECT_EQ(k, instances.size()) << "seed " << seed;
    EXPECT_EQ(k, json["annotations"].size());
  }
}

TEST(YoloWriterTest, NoInstancesGiveAnEmptyFileAndClassMappingErrorsPropagate) {
  const std::string path = TempPath("empty.txt");
  WriteYoloLabels(
      path, {}, [](uint32_t) { return 0u; }, 10, 10);
  EXPECT_EQ(ReadFileBytes(path), "");
  MaskInstance inst;
  inst.object_id = 3;
  inst.pixel_count = 1;
  const std::vector<MaskInstance> one = {inst};
  EXPECT_THROW(
      WriteYoloLabels(
          path, one, [](uint32_t) -> uint32_t { throw std::invalid_argument("no class"); }, 10, 10),
      std::invalid_argument);
  EXPECT_THROW(WriteYoloLabels(
                   "/nonexistent_dir/l.txt", one, [](uint32_t) { return 0u; }, 10, 10),
               std::runtime_error);
}

TEST(YoloWriterTest, DatasetYamlListsNamesInClassOrder) {
  const std::string path = TempPath("data.yaml");
  const std::vector<std::string> names = {"mine", "tyre \"quoted\"", "wreck"};
  WriteYoloDatasetYaml(path, names, "images/train", "images/val");
  EXPECT_EQ(ReadFileBytes(path),
            "# Ultralytics YOLO dataset written by bathyray.\n"
            "train: \"images/train\"\n"
            "val: \"images/val\"\n"
            "nc: 3\n"
            "names:\n"
            "  0: \"mine\"\n"
            "  1: \"tyre \\\"quoted\\\"\"\n"
            "  2: \"wreck\"\n");
  const YAML::Node yaml = YAML::LoadFile(path);
  EXPECT_EQ(yaml["nc"].as<int>(), 3);
  EXPECT_EQ(yaml["names"][1].as<std::string>(), "tyre \"quoted\"");
  EXPECT_EQ(yaml["train"].as<std::string>(), "images/train");
  EXPECT_FALSE(yaml["path"]);
  WriteYoloDatasetYaml(path, names, "images", "images", "/data/set");
  EXPECT_EQ(YAML::LoadFile(path)["path"].as<std::string>(), "/data/set");
  EXPECT_THROW(WriteYoloDatasetYaml(path, {}), std::invalid_argument);
  const std::vector<std::string> blank = {"a", ""};
  EXPECT_THROW(WriteYoloDatasetYaml(path, blank), std::invalid_argument);
}

}  // namespace
}  // namespace bathyray
