#include "dynamics_client/dataset/coco_writer.h"

#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <stdexcept>

#include "proto/message_file.h"
#include "tests/dynamics_client/dataset/label_test_masks.h"

namespace bathyray {
namespace {

using testing::DecodeCocoRle;
using testing::RandomTestMask;
using testing::TestMask;

std::string TempPath(const std::string& name) {
  return ::testing::TempDir() + "coco_writer_test_" + name;
}

const std::vector<CocoCategory>& Categories() {
  static const std::vector<CocoCategory> categories = {
      {1, "mine", "object"}, {2, "rock", "clutter"}, {3, "wreck", "object"}};
  return categories;
}

// Appends rather than operator+(const char*, string), which trips GCC 12's -Wrestrict.
std::string Name(const char* prefix, uint64_t n, const char* suffix) {
  std::string name = prefix;
  name += std::to_string(n);
  name += suffix;
  return name;
}

uint32_t CategoryOf(uint32_t object_id) { return 1 + object_id % 3; }

void AddCategories(CocoDataset& coco) {
  for (const CocoCategory& c : Categories()) coco.AddCategory(c.id, c.name, c.supercategory);
}

// One image of mask with an annotation per instance; the extra fields let the test find
// the object and the image again after renumbering.
void AddSample(CocoDataset& coco, const TestMask& mask, const std::string& file_name) {
  const uint64_t image = coco.AddImage(file_name, mask.width, mask.height,
                                       {{"seed_hint", 0.1}, {"sonar", "side_scan"}});
  for (const MaskInstance& inst : FindMaskInstances(mask.ids, mask.width, mask.height, 1)) {
    const std::vector<uint32_t> rle =
        MaskRle(mask.ids, mask.width, mask.height, static_cast<uint16_t>(inst.object_id));
    coco.AddAnnotation(
        image, CategoryOf(inst.object_id), inst, rle,
        {{"object_id", inst.object_id}, {"file", file_name}, {"range_m", 12.345678901234567}});
  }
}

nlohmann::json ReadJson(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

TEST(CocoWriterTest, TinyFileHasFixedLayoutKeyOrderAndIntegers) {
  // 3 x 2 mask, row 0: 0 5 5, row 1: 5 0 0.
  const std::vector<uint16_t> mask = {0, 5, 5, 5, 0, 0};
  CocoDataset coco;
  coco.SetInfo({{"description", "t"}, {"year", 2026}});
  coco.AddCategory(2, "mine", "object");
  const uint64_t image = coco.AddImage("a.png", 3, 2, {{"seed", 7}});
  const std::vector<MaskInstance> instances = FindMaskInstances(mask, 3, 2, 1);
  ASSERT_EQ(instances.size(), 1u);
  coco.AddAnnotation(image, 2, instances[0], MaskRle(mask, 3, 2, 5),
                     {{"range_m", 12.5}, {"altitude_m", 0.1}});
  const std::string path = TempPath("tiny.json");
  coco.Write(path);
  EXPECT_EQ(ReadFileBytes(path),
            "{\n"
            "\"info\": {\"description\":\"t\",\"year\":2026},\n"
            "\"licenses\": [],\n"
            "\"images\": [\n"
            "{\"id\":1,\"file_name\":\"a.png\",\"width\":3,\"height\":2,\"seed\":7}\n"
            "],\n"
            "\"annotations\": [\n"
            "{\"id\":1,\"image_id\":1,\"category_id\":2,\"bbox\":[0,0,3,2],\"area\":3,"
            "\"segmentation\":{\"size\":[2,3],\"counts\":[1,2,1,1,1]},\"iscrowd\":0,"
            "\"altitude_m\":0.1,\"range_m\":12.5}\n"
            "],\n"
            "\"categories\": [\n"
            "{\"id\":2,\"name\":\"mine\",\"supercategory\":\"object\"}\n"
            "]\n"
            "}\n");
  CocoDataset empty;
  const std::string empty_path = TempPath("empty.json");
  empty.Write(empty_path);
  EXPECT_EQ(ReadFileBytes(empty_path),
            "{\n\"info\": {},\n\"licenses\": [],\n\"images\": [],\n\"annotations\": "
            "[],\n\"categories\": []\n}\n");
}

TEST(CocoWriterTest, BoxesAreaAndRleMatchTheMaskOnRandomImages) {
  CocoDataset coco;
  AddCategories(coco);
  std::map<std::string, TestMask> masks;
  for (uint64_t seed = 1; seed <= 20; ++seed) {
    const std::string file = Name("img_", seed, ".png");
    masks[file] = RandomTestMask(seed);
    AddSample(coco, masks[file], file);
  }
  const std::string path = TempPath("random.json");
  coco.Write(path);
  const nlohmann::json json = ReadJson(path);
  ASSERT_EQ(json["images"].size(), 20u);
  std::map<uint64_t, std::string> file_of_image;
  for (const auto& image : json["images"])
    file_of_image[image["id"].get<uint64_t>()] = image["file_name"];
  size_t checked = 0;
  for (const auto& a : json["annotations"]) {
    const TestMask& mask = masks.at(file_of_image.at(a["image_id"].get<uint64_t>()));
    const uint32_t object = a["object_id"].get<uint32_t>();
    EXPECT_EQ(a["category_id"].get<uint32_t>(), CategoryOf(object));
    EXPECT_EQ(a["iscrowd"], 0);
    EXPECT_EQ(a["segmentation"]["size"], nlohmann::json({mask.height, mask.width}));
    const uint32_t bx = a["bbox"][0], by = a["bbox"][1], bw = a["bbox"][2], bh = a["bbox"][3];
    const std::vector<uint8_t> decoded = DecodeCocoRle(
        a["segmentation"]["counts"].get<std::vector<uint32_t>>(), mask.width, mask.height);
    uint64_t pixels = 0;
    bool on_left = false, on_right = false, on_top = false, on_bottom = false;
    for (uint32_t y = 0; y < mask.height; ++y) {
      for (uint32_t x = 0; x < mask.width; ++x) {
        const bool is_object = mask.At(x, y) == object;
        ASSERT_EQ(decoded[uint64_t{y} * mask.width + x], is_object ? 1 : 0) << "object " << object;
        if (!is_object) continue;
        ++pixels;
        // The box [bx, bx + bw) x [by, by + bh) in pixel edges encloses every pixel ...
        EXPECT_TRUE(x >= bx && x < bx + bw && y >= by && y < by + bh) << "object " << object;
        on_left |= x == bx;
        on_right |= x == bx + bw - 1;
        on_top |= y == by;
        on_bottom |= y == by + bh - 1;
      }
    }
    // ... and has no slack on any side (at most one pixel is allowed; here it is zero).
    EXPECT_TRUE(on_left && on_right && on_top && on_bottom) << "object " << object;
    EXPECT_EQ(a["area"].get<uint64_t>(), pixels);
    EXPECT_TRUE(a["area"].is_number_unsigned() && a["bbox"][2].is_number_unsigned());
    ++checked;
  }
  EXPECT_GT(checked, 20u * 3u);
}

TEST(CocoWriterTest, SameAdditionsGiveIdenticalBytes) {
  const auto build = [](const std::string& path) {
    CocoDataset coco;
    AddCategories(coco);
    coco.SetInfo({{"seed", 42}, {"version", "1"}});
    for (uint64_t seed = 3; seed <= 6; ++seed)
      AddSample(coco, RandomTestMask(seed), Name("s", seed, ""));
    coco.Write(path);
    return ReadFileBytes(path);
  };
  const std::string a = build(TempPath("det_a.json"));
  EXPECT_EQ(a, build(TempPath("det_b.json")));
  // The double survives text and back exactly; nlohmann writes shortest round-trip text.
  EXPECT_NE(a.find("\"range_m\":12.345678901234567"), std::string::npos);
  EXPECT_NE(a.find("\"seed_hint\":0.1,"), std::string::npos);
}

TEST(CocoWriterTest, MergeRenumbersIdsInFragmentOrderAndEqualsOneDataset) {
  // Fragments of 2, 1 and 2 images, each numbered locally from 1.
  const std::vector<std::vector<uint64_t>> seeds = {{11, 12}, {13}, {14, 15}};
  CocoDataset whole;
  AddCategories(whole);
  std::vector<std::string> fragments;
  for (size_t f = 0; f < seeds.size(); ++f) {
    CocoDataset part;
    for (const uint64_t seed : seeds[f]) {
      AddSample(part, RandomTestMask(seed), Name("f", seed, ".png"));
      AddSample(whole, RandomTestMask(seed), Name("f", seed, ".png"));
    }
    fragments.push_back(TempPath(Name("fragment_", f, ".json")));
    part.WriteFragment(fragments.back());
    const nlohmann::json fragment = ReadJson(fragments.back());
    EXPECT_EQ(fragment["images"][0]["id"], 1);
    EXPECT_EQ(fragment["annotations"][0]["id"], 1);
  }
  const nlohmann::json info = {{"description", "merge test"}};
  whole.SetInfo(info);
  const std::string merged = TempPath("merged.json");
  const CocoCounts counts = MergeCocoFragments(fragments, Categories(), info, merged);
  EXPECT_EQ(counts.images, 5u);
  EXPECT_EQ(counts.annotations, whole.annotation_count());
  const std::string direct = TempPath("direct.json");
  whole.Write(direct);
  EXPECT_EQ(ReadFileBytes(merged), ReadFileBytes(direct));

  const nlohmann::json json = ReadJson(merged);
  std::map<uint64_t, std::string> file_of_image;
  uint64_t expected_id = 1;
  for (const auto& image : json["images"]) {
    EXPECT_EQ(image["id"].get<uint64_t>(), expected_id++);
    file_of_image[image["id"].get<uint64_t>()] = image["file_name"];
  }
  EXPECT_EQ(json["images"][2]["file_name"], "f13.png");
  expected_id = 1;
  for (const auto& a : json["annotations"]) {
    EXPECT_EQ(a["id"].get<uint64_t>(), expected_id++);
    EXPECT_EQ(file_of_image.at(a["image_id"].get<uint64_t>()), a["file"].get<std::string>());
  }
  EXPECT_EQ(json["categories"].size(), 3u);
}

TEST(CocoWriterTest, MergeRejectsBadFragmentsNamingThePath) {
  const std::string bad = TempPath("bad_fragment.json");
  {
    std::ofstream out(bad);
    out << "{\"images\": [{\"id\": 1}], \"annotations\": [{\"id\": 1, \"image_id\": 2, "
           "\"category_id\": 1}]}";
  }
  const std::string out_path = TempPath("bad_merged.json");
  const std::vector<std::string> paths = {bad};
  try {
    MergeCocoFragments(paths, Categories(), nlohmann::json::object(), out_path);
    ADD_FAILURE() << "annotation of an unknown image accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("image_id"), std::string::npos) << e.what();
  }
  CocoDataset part;
  AddSample(part, RandomTestMask(2), "x.png");
  const std::string good = TempPath("good_fragment.json");
  part.WriteFragment(good);
  const std::vector<CocoCategory> too_few = {{1, "mine", "object"}};
  const std::vector<std::string> good_paths = {good};
  EXPECT_THROW(MergeCocoFragments(good_paths, too_few, nlohmann::json::object(), out_path),
               std::runtime_error);
  const std::vector<std::string> missing = {TempPath("no_such_fragment.json")};
  EXPECT_THROW(MergeCocoFragments(missing, Categories(), nlohmann::json::object(), out_path),
               std::runtime_error);
  const std::vector<std::string> twice = {bad + ".dup"};
  {
    std::ofstream out(twice[0]);
    out << "{\"images\": [{\"id\": 1}, {\"id\": 1}], \"annotations\": []}";
  }
  EXPECT_THROW(MergeCocoFragments(twice, Categories(), nlohmann::json::object(), out_path),
               std::runtime_error);
}

TEST(CocoWriterTest, InvalidAdditionsAreRejected) {
  const std::vector<uint16_t> mask = {0, 5, 5, 5, 0, 7};
  const MaskInstance inst = FindMaskInstances(mask, 3, 2, 1).at(0);
  const std::vector<uint32_t> rle = MaskRle(mask, 3, 2, 5);
  CocoDataset coco;
  coco.AddCategory(1, "mine", "object");
  EXPECT_THROW(coco.AddCategory(1, "again", ""), std::invalid_argument);
  EXPECT_THROW(coco.AddImage("", 3, 2), std::invalid_argument);
  EXPECT_THROW(coco.AddImage("z.png", 0, 2), std::invalid_argument);
  EXPECT_THROW(coco.AddImage("z.png", 3, 2, {{"width", 4}}), std::invalid_argument);
  EXPECT_THROW(coco.AddImage("z.png", 3, 2, nlohmann::json::array()), std::invalid_argument);
  const uint64_t image = coco.AddImage("a.png", 3, 2);
  EXPECT_THROW(coco.AddAnnotation(image + 1, 1, inst, rle), std::invalid_argument);
  const std::vector<uint32_t> short_rle = {1, 2, 1, 1};
  EXPECT_THROW(coco.AddAnnotation(image, 1, inst, short_rle), std::invalid_argument);
  const std::vector<uint32_t> other_object = MaskRle(mask, 3, 2, 7);  // 1 pixel, not 3
  EXPECT_THROW(coco.AddAnnotation(image, 1, inst, other_object), std::invalid_argument);
  MaskInstance outside = inst;
  outside.x_max = 3;
  EXPECT_THROW(coco.AddAnnotation(image, 1, outside, rle), std::invalid_argument);
  EXPECT_THROW(coco.AddAnnotation(image, 1, inst, rle, {{"bbox", 1}}), std::invalid_argument);
  EXPECT_THROW(coco.AddAnnotation(image, 1, inst, rle, {{"name", std::string("\xff\xfe")}}),
               std::invalid_argument);
  coco.AddAnnotation(image, 7, inst, rle);  // category 7 unknown: caught when writing
  EXPECT_THROW(coco.Write(TempPath("unknown_category.json")), std::invalid_argument);
  EXPECT_THROW(CocoDataset().Write("/nonexistent_dir/x.json"), std::runtime_error);
}

}  // namespace
}  // namespace bathyray
