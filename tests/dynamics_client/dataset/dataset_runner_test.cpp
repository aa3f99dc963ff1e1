// The dataset tool end to end on the tiny config (dynamics_client/datasets/tiny.yaml)
// with the embedded render service: reproducibility, label geometry against the
// renderer's masks, the shadow / out-of-swath rule, the XTF against the waterfall, and
// resume after an interruption.
#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <set>
#include <thread>
#include <unistd.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "dynamics_client/dataset/dataset_config.h"
#include "dynamics_client/dataset/dataset_runner.h"
#include "dynamics_client/dataset/npy_file.h"
#include "dynamics_client/dataset/sample_context.h"
#include "dynamics_client/dataset/sample_runner.h"
#include "dynamics_client/dataset/sample_setup.h"
#include "dynamics_client/dataset/world_generator.h"
#include "dynamics_client/dataset/xtf_reader.h"
#include "dynamics_client/transport/render_connection.h"
#include "proto/frames.h"
#include "proto/proto_conversions.h"

namespace bathyray {
namespace {

namespace fs = std::filesystem;

std::string TinyConfig() { return std::string(BATHYRAY_SOURCE_DIR) + "/dynamics_client/datasets/tiny.yaml"; }

std::string TempDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("bathyray_dataset_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  return dir.string();
}

std::string ReadAll(const fs::path& path) {
  std::ifstream file(path, std::ios::binary);
  std::stringstream text;
  text << file.rdbuf();
  return text.str();
}

std::map<std::string, std::string> AllFiles(const std::string& root) {
  std::map<std::string, std::string> files;
  for (const auto& entry : fs::recursive_directory_iterator(root)) {
    if (entry.is_regular_file()) files[fs::relative(entry.path(), root).string()] = ReadAll(entry.path());
  }
  return files;
}

DatasetSummary RunTiny(const std::string& out, std::optional<uint64_t> seed = std::nullopt,
                   const std::atomic<bool>* stop = nullptr) {
  DatasetOptions options;
  options.config_path = TinyConfig();
  options.out_dir = out;
  options.seed = seed;
  options.stop = stop;
  options.progress = stderr;
  return RunDataset(options);
}

class DatasetRunnerTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    first_ = new std::string(TempDir("first"));
    const DatasetSummary summary = RunTiny(*first_);
    ASSERT_EQ(summary.samples_done, 3u) << summary.first_error;
    ASSERT_EQ(summary.samples_failed, 0u);
  }
  static void TearDownTestSuite() {
    fs::remove_all(*first_);
    delete first_;
  }
  static std::string* first_;
};
std::string* DatasetRunnerTest::first_ = nullptr;

TEST_F(DatasetRunnerTest, SameConfigAndSeedGiveIdenticalFiles) {
  const std::string second = TempDir("second");
  const DatasetSummary summary = RunTiny(second);
  ASSERT_EQ(summary.samples_done, 3u);
  const auto a = AllFiles(*first_), b = AllFiles(second);
  ASSERT_EQ(a.size(), b.size());
  ASSERT_GT(a.size(), 40u);
  for (const auto& [name, bytes] : a) {
    ASSERT_TRUE(b.count(name)) << name;
    EXPECT_TRUE(b.at(name) == bytes) << name << " differs";
  }
  fs::remove_all(second);
}

TEST_F(DatasetRunnerTest, DifferentSeedGivesDifferentWorlds) {
  const std::string other = TempDir("other_seed");
  const DatasetSummary summary = RunTiny(other, 2);
  ASSERT_EQ(summary.samples_done, 3u);
  for (uint32_t i = 0; i < 3; ++i) {
    const std::string name = "samples/" + SampleName(i);
    EXPECT_NE(ReadAll(*first_ + "/" + name + "/world.json"), ReadAll(other + "/" + name + "/world.json"));
    EXPECT_NE(ReadAll(*first_ + "/" + name + "/scene/terrain.asc"), ReadAll(other + "/" + name + "/scene/terrain.asc"));
    const auto a = nlohmann::json::parse(ReadAll(*first_ + "/" + name + "/sample.json"));
    const auto b = nlohmann::json::parse(ReadAll(other + "/" + name + "/sample.json"));
    EXPECT_NE(a["scene_id"], b["scene_id"]);
  }
  // A second run into a folder of another seed is refused rather than mixed.
  EXPECT_THROW(RunTiny(other, 3), std::runtime_error);
  fs::remove_all(other);
}

// Every COCO box encloses its object's mask pixels with at most one pixel of slack on
// any side, its area is the pixel count, and the categories are the catalogue's.
void CheckCocoAgainstMasks(const std::string& root, const std::string& coco_file, bool side_scan,
                           size_t* annotations_checked) {
  const nlohmann::json coco = nlohmann::json::parse(ReadAll(root + "/annotations/" + coco_file));
  const LoadedCatalogue catalogue = LoadObjectCatalogue(DefaultCataloguePath());
  ASSERT_EQ(coco["categories"].size(), static_cast<size_t>(catalogue.spec.objects_size()));
  for (int i = 0; i < catalogue.spec.objects_size(); ++i) {
    EXPECT_EQ(coco["categories"][i]["id"], i + 1);
    EXPECT_EQ(coco["categories"][i]["name"], catalogue.spec.objects(i).class_name());
  }
  std::map<uint64_t, std::string> mask_of_image;
  for (const auto& image : coco["images"]) {
    std::string file = image["file_name"];
    const std::string mask = side_scan ? file.substr(0, file.size() - std::string("_waterfall.png").size()) + "_mask.png"
                                       : file.substr(0, file.rfind('.')) + "_mask.png";
    mask_of_image[image["id"].get<uint64_t>()] = mask;
  }
  for (const auto& annotation : coco["annotations"]) {
    const cv::Mat mask = cv::imread(root + "/" + mask_of_image.at(annotation["image_id"]), cv::IMREAD_UNCHANGED);
    ASSERT_FALSE(mask.empty());
    ASSERT_EQ(mask.type(), CV_16UC1);
    const uint32_t id = annotation["object_id"];
    int x_min = mask.cols, y_min = mask.rows, x_max = -1, y_max = -1;
    uint64_t count = 0;
    for (int y = 0; y < mask.rows; ++y) {
      for (int x = 0; x < mask.cols; ++x) {
        if (mask.at<uint16_t>(y, x) != id) continue;
        ++count;
        x_min = std::min(x_min, x), x_max = std::max(x_max, x);
        y_min = std::min(y_min, y), y_max = std::max(y_max, y);
      }
    }
    ASSERT_GT(count, 0u);
    const auto& bbox = annotation["bbox"];
    const double bx = bbox[0], by = bbox[1], bw = bbox[2], bh = bbox[3];
    // Encloses every pixel (pixel x covers [x, x + 1)) ...
    EXPECT_LE(bx, x_min);
    EXPECT_LE(by, y_min);
    EXPECT_GE(bx + bw, x_max + 1);
    EXPECT_GE(by + bh, y_max + 1);
    // ... with at most one pixel of slack on each side.
    EXPECT_GE(bx, x_min - 1.0);
    EXPECT_GE(by, y_min - 1.0);
    EXPECT_LE(bx + bw, x_max + 2.0);
    EXPECT_LE(by + bh, y_max + 2.0);
    EXPECT_EQ(annotation["area"].get<uint64_t>(), count);
    EXPECT_EQ(annotation["iscrowd"], 0);
    ++*annotations_checked;
  }
}

TEST_F(DatasetRunnerTest, CocoBoxesEncloseTheirMasks) {
  size_t side_scan = 0, camera = 0;
  CheckCocoAgainstMasks(*first_, "side_scan.json", true, &side_scan);
  CheckCocoAgainstMasks(*first_, "camera.json", false, &camera);
  EXPECT_GT(side_scan, 3u);
  EXPECT_GT(camera, 0u);
}

TEST_F(DatasetRunnerTest, ManifestAndYoloMatchTheImages) {
  std::stringstream manifest(ReadAll(*first_ + "/manifest.csv"));
  std::string line;
  std::getline(manifest, line);
  EXPECT_EQ(line, kManifestCsvHeader);
  size_t rows = 0;
  while (std::getline(manifest, line)) {
    ++rows;
    std::vector<std::string> fields;
    std::stringstream cells(line);
    std::string cell;
    while (std::getline(cells, cell, ',')) fields.push_back(cell);
    ASSERT_GE(fields.size(), 12u) << line;
    if (fields[2] == "multibeam") continue;
    ASSERT_TRUE(fs::exists(*first_ + "/" + fields[5])) << fields[5];
    ASSERT_TRUE(fs::exists(*first_ + "/" + fields[6])) << fields[6];
    const std::string yolo = ReadAll(*first_ + "/" + fields[8]);
    const size_t lines = static_cast<size_t>(std::count(yolo.begin(), yolo.end(), '\n'));
    EXPECT_EQ(std::to_string(lines), fields[12]) << fields[8];
  }
  const nlohmann::json summary = nlohmann::json::parse(ReadAll(*first_ + "/summary.json"));
  EXPECT_EQ(rows, summary["images"].get<size_t>() + 3 /* one multibeam row per sample */);
}

TEST_F(DatasetRunnerTest, XtfHoldsTheWaterfallPingsAndNavigation) {
  const std::string dir = *first_ + "/samples/" + SampleName(0) + "/sensors/";
  const XtfFile xtf = ReadXtf(dir + "sidescan.xtf");
  const nlohmann::json sidecar = nlohmann::json::parse(ReadAll(dir + "sidescan.json"));
  const NpyFloat32Array db = ReadNpyFloat32(dir + "sidescan_db.npy");
  ASSERT_EQ(xtf.pings.size(), sidecar["pings"].size());
  ASSERT_EQ(xtf.pings.size(), db.rows);
  const DatasetSetup setup = LoadDatasetSetup(TinyConfig());
  const v1::SonarSignalSpec& signal = setup.config.sensors(0).side_scan().signal();
  const double levels = std::pow(2.0, signal.quantisation_bits()) - 1.0;
  const uint32_t n = setup.config.sensors(0).side_scan().samples_per_channel();
  ASSERT_EQ(db.cols, 2u * n);
  for (size_t p = 0; p < xtf.pings.size(); ++p) {
    const XtfPing& ping = xtf.pings[p];
    const auto& position = sidecar["pings"][p]["vehicle_pose_ned"]["position_m"];
    EXPECT_EQ(ping.sensor_y, position[0].get<double>());
    EXPECT_EQ(ping.sensor_x, position[1].get<double>());
    EXPECT_EQ(ping.ping_number, p + 1);
    ASSERT_EQ(ping.port.size(), n);
    for (uint32_t k = 0; k < n; k += 17) {
      // The waterfall's columns: port from far to near, then starboard near to far.
      const float port_db = db.data[p * db.cols + (n - 1 - k)];
      const float starboard_db = db.data[p * db.cols + n + k];
      // Levels are quantised from the server's double before the float dB array was
      // stored; float rounding of ~150 dB moves a 16-bit level by < 0.01.
      const auto quantise = [&](double level_db) {
        const double t = (level_db - signal.quantisation_min_db()) /
                         (signal.quantisation_max_db() - signal.quantisation_min_db());
        return std::clamp(t, 0.0, 1.0) * levels;
      };
      EXPECT_NEAR(ping.port[k], quantise(port_db), 0.5 + 0.01) << "ping " << p << " sample " << k;
      EXPECT_NEAR(ping.starboard[k], quantise(starboard_db), 0.5 + 0.01) << "ping " << p << " sample " << k;
    }
  }
}

TEST_F(DatasetRunnerTest, InterruptThenResumeEqualsAnUninterruptedRun) {
  const std::string out = TempDir("resume");
  std::atomic<bool> stop{false};
  std::thread watcher([&] {
    // Stop as soon as the first sample is complete.
    while (!fs::exists(out + "/samples/" + SampleName(0) + "/sample.json") &&
           !fs::exists(out + "/samples/" + SampleName(1) + "/sample.json")) {
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    stop = true;
  });
  const DatasetSummary interrupted = RunTiny(out, std::nullopt, &stop);
  watcher.join();
  EXPECT_TRUE(interrupted.interrupted);
  EXPECT_LT(interrupted.samples_done, 3u);
  EXPECT_FALSE(fs::exists(out + "/summary.json"));
  const DatasetSummary resumed = RunTiny(out);
  EXPECT_FALSE(resumed.interrupted);
  EXPECT_EQ(resumed.samples_done, 3u);
  EXPECT_EQ(resumed.samples_resumed, interrupted.samples_done);
  EXPECT_GE(resumed.samples_resumed, 1u);
  const auto a = AllFiles(*first_), b = AllFiles(out);
  ASSERT_EQ(a.size(), b.size());
  for (const auto& [name, bytes] : a) {
    ASSERT_TRUE(b.count(name)) << name;
    EXPECT_TRUE(b.at(name) == bytes) << name << " differs";
  }
  fs::remove_all(out);
}

// A hand-placed world on a flat seabed: a box in the swath (labelled), one beyond the
// side-scan's range (out_of_swath), one buried whole and one in the acoustic shadow
// of a wreck (both shadowed: in the swath, no pixels).
TEST(DatasetLabelRule, ShadowedAndOutOfSwathObjectsAreListedNotLabelled) {
  DatasetSetup setup = LoadDatasetSetup(TinyConfig());
  v1::DatasetConfig& config = setup.config;
  config.mutable_terrain()->mutable_fractal()->mutable_amplitude_m()->set_min(0.0);
  config.mutable_terrain()->mutable_fractal()->mutable_amplitude_m()->set_max(0.0);
  config.mutable_terrain()->mutable_ripples()->set_probability(0.0);
  config.mutable_terrain()->mutable_outcrops()->mutable_count()->set_max(0.0);
  config.mutable_terrain()->mutable_slope()->mutable_slope_deg()->set_max(0.0);
  config.mutable_objects()->mutable_count()->set_min(0.0);
  config.mutable_objects()->mutable_count()->set_max(0.0);
  config.mutable_survey()->mutable_altitude_m()->set_min(5.0);
  config.mutable_survey()->mutable_altitude_m()->set_max(5.0);
  const uint64_t seed = 42;
  GeneratedWorld world = GenerateWorld(config, setup.catalogue, setup.config_dir, seed, SwathHalfWidthM(config));
  ASSERT_TRUE(world.objects.empty());
  const SurveyLine& line = world.line;
  const Eigen::Vector2d mid = 0.5 * (line.start_ne_m + line.end_ne_m);
  const Eigen::Vector2d along = (line.end_ne_m - line.start_ne_m).normalized();
  const Eigen::Vector2d starboard(-along.y(), along.x());

  const auto place = [&](const std::string& class_name, const Eigen::Vector2d& p_ne, double lowered_m) {
    const int k = setup.catalogue.IndexOf(class_name);
    EXPECT_GE(k, 0) << class_name;
    const CatalogueClass& mesh = setup.catalogue.classes[static_cast<size_t>(k)];
    WorldObject object;
    object.object_id = static_cast<uint32_t>(world.objects.size() + 1);
    object.class_name = class_name;
    object.category_id = static_cast<uint32_t>(k + 1);
    object.material = "steel";
    const double z_m = world.SeabedDepthAt(p_ne.x(), p_ne.y()) + lowered_m;
    const RollPitchYaw rpy{0.0, 0.0, line.heading_rad};
    object.pose_ned = MakePoseProto(Eigen::Vector3d(p_ne.x(), p_ne.y(), z_m), rpy);
    object.extent_m = mesh.bounds_max_O_m - mesh.bounds_min_O_m;
    const Eigen::Vector3d centre_O = 0.5 * (mesh.bounds_max_O_m + mesh.bounds_min_O_m);
    object.centre_ned_m = Eigen::Vector3d(p_ne.x(), p_ne.y(), z_m) + QuaternionFromRollPitchYaw(rpy) * centre_O;
    v1::SceneObject* scene_object = world.scene.add_objects();
    scene_object->set_id(object.object_id);
    scene_object->mutable_mesh()->set_name(mesh.mesh_file_name);
    scene_object->mutable_mesh()->set_content(mesh.mesh_bytes);
    *scene_object->mutable_pose_ned() = object.pose_ned;
    scene_object->set_scale(1.0);
    scene_object->set_material("steel");
    scene_object->set_name(class_name);
    world.objects.push_back(object);
    return object.object_id;
  };
  const uint32_t visible = place("box", mid + 8.0 * starboard, 0.0);
  const uint32_t far_away = place("box", mid + 26.0 * starboard, 0.0);
  const uint32_t buried = place("box", mid - 8.0 * starboard, 2.0);
  place("wreck", mid - 6.0 * starboard - 4.0 * along, 0.0);  // 20 m x 6 m x 4 m, parallel to the line
  const uint32_t behind = place("box", mid - 14.0 * starboard - 4.0 * along, 0.0);

  const std::string out = TempDir("label_rule");
  auto connection = RenderConnection::Open("");
  const SampleReport report = RunSampleWorld(setup, world, seed, 0, *connection, out, nullptr);
  EXPECT_EQ(report.frames_failed, 0u);
  const nlohmann::json sidecar =
      nlohmann::json::parse(ReadAll(out + "/samples/" + SampleName(0) + "/sensors/sidescan.json"));
  std::map<uint32_t, std::string> status;
  for (const auto& object : sidecar["objects"]) status[object["object_id"]] = object["status"];
  EXPECT_EQ(status[visible], "labelled");
  EXPECT_EQ(status[far_away], "out_of_swath");
  EXPECT_EQ(status[buried], "shadowed");
  EXPECT_EQ(status[behind], "shadowed");
  const nlohmann::json fragment =
      nlohmann::json::parse(ReadAll(out + "/samples/" + SampleName(0) + "/coco_side_scan.json"));
  std::set<uint32_t> annotated;
  for (const auto& annotation : fragment["annotations"]) annotated.insert(annotation["object_id"].get<uint32_t>());
  EXPECT_TRUE(annotated.count(visible));
  EXPECT_FALSE(annotated.count(far_away));
  EXPECT_FALSE(annotated.count(buried));
  EXPECT_FALSE(annotated.count(behind));
  fs::remove_all(out);
}

}  // namespace
}  // namespace bathyray
