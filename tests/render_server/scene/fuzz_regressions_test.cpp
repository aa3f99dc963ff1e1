// Regression tests for what the libFuzzer targets (tests/fuzz, scripts/fuzz.sh) found, run
// through the normal build: each feeds the reproducer saved in
// tests/fuzz/regressions/<target>/ to the entry point the fuzzer called and expects the
// documented outcome. Also checks that the seed corpora still hold valid inputs, so that
// the fuzzers start from inputs that get past the first checks.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "bathyray/v1/render_service.pb.h"
#include "bathyray/v1/scenario.pb.h"
#include "proto/message_file.h"
#include "proto/proto_conversions.h"
#include "render_server/acoustic/side_scan.h"
#include "render_server/scene/embree_scene.h"
#include "render_server/scene/object_mesh.h"
#include "render_server/scene/scene_builder.h"
#include "render_server/scene/scene_error.h"
#include "render_server/scene/terrain_loader.h"
#include "render_server/service/request_validation.h"
#include "tests/render_server/scene/mesh_checks.h"
#include "tests/render_server/test_scenes.h"

namespace bathyray {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

std::string Regression(const std::string& target, const std::string& name) {
  return scene_test::ReadRepoFile("tests/fuzz/regressions/" + target + "/" + name);
}

// The files of tests/fuzz/corpus/<target>/, sorted.
std::vector<std::filesystem::path> Seeds(const std::string& target) {
  const std::filesystem::path dir = std::filesystem::path(BATHYRAY_SOURCE_DIR) / "tests/fuzz/corpus" / target;
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  return files;
}

std::string ReadPath(const std::filesystem::path& path) {
  return scene_test::ReadRepoFile(std::filesystem::relative(path, BATHYRAY_SOURCE_DIR).string());
}

// The message of the SceneError fn throws; fails the test when it throws none.
template <typename Fn>
std::string SceneErrorOf(Fn&& fn) {
  try {
    fn();
  } catch (const SceneError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no SceneError thrown";
  return {};
}

bool AllVerticesFinite(const TriangleMesh& mesh) {
  return std::all_of(mesh.vertices_m.begin(), mesh.vertices_m.end(),
                     [](const Eigen::Vector3f& p) { return p.allFinite(); });
}

std::string Png16(int rows, int cols) {
  cv::Mat counts(rows, cols, CV_16UC1, cv::Scalar(100));
  std::vector<uchar> bytes;
  EXPECT_TRUE(cv::imencode(".png", counts, bytes));
  return std::string(bytes.begin(), bytes.end());
}

// fuzz_xyz_soundings: a finite northing of 1e301 became an infinite float vertex.
TEST(FuzzRegressionTest, SoundingBeyondFloatRangeIsASceneError) {
  const std::string content = Regression("fuzz_xyz_soundings", "northing_1e301.xyz");
  const std::string message = SceneErrorOf([&] { LoadTerrainMesh("s.xyz", content, "", {}); });
  EXPECT_THAT(message, StartsWith("s.xyz: line 3: sounding at easting 0, northing 1e+301, elevation -86"));
  EXPECT_THAT(message, HasSubstr("beyond the float range"));
  // The same numbers brought back into range by the placement are fine.
  EXPECT_TRUE(AllVerticesFinite(LoadTerrainMesh("s.xyz", "0 1e30 -5\n1 1e30 -5\n0 1.0000001e30 -6\n", "",
                                                GridPlacement{1e30, 0.0})));
}

// Grids: a huge cell size or corner is finite as a double, infinite as a float vertex.
TEST(FuzzRegressionTest, GridBeyondFloatRangeIsASceneError) {
  for (const char* name : {"cellsize_1e308.asc", "xllcenter_3e38.asc"}) {
    const std::string content = Regression("fuzz_esri_ascii", name);
    const std::string message = SceneErrorOf([&] { LoadTerrainMesh("g.asc", content, "", {}); });
    EXPECT_THAT(message, StartsWith("g.asc: grid coordinates or elevations beyond the float range")) << name;
  }
  // A placement far from a small grid, and a PNG heightmap whose sidecar cell size is huge.
  const std::string small = "ncols 2\nnrows 2\nxllcenter 0\nyllcenter 0\ncellsize 1\n1 2\n3 4\n";
  EXPECT_THAT(SceneErrorOf([&] { LoadTerrainMesh("g.asc", small, "", GridPlacement{-3.5e38, 0.0}); }),
              HasSubstr("beyond the float range"));
  EXPECT_THAT(SceneErrorOf([&] {
                LoadTerrainMesh("h.png", Png16(3, 2), "cell_size_m: 1e300\nelevation_scale_m: 1\n", {});
              }),
              StartsWith("h.png: grid coordinates or elevations beyond the float range"));
  EXPECT_THAT(SceneErrorOf([&] {
                LoadTerrainMesh("h.png", Png16(3, 2), "cell_size_m: 1\nelevation_scale_m: 1e300\n", {});
              }),
              HasSubstr("beyond the float range"));
}

// fuzz_png_sidecar: yaml-cpp quoted a raw byte 0x80 in its message, which then was not
// UTF-8 (status messages travel in proto3 strings).
TEST(FuzzRegressionTest, SidecarYamlErrorIsPrintableAscii) {
  const std::string sidecar = Regression("fuzz_png_sidecar", "raw_byte_in_yaml_error.yaml");
  const std::string message = SceneErrorOf([&] { LoadTerrainMesh("h.png", Png16(4, 5), sidecar, {}); });
  EXPECT_THAT(message, StartsWith("h.png.yaml: line 1: YAML does not parse: unknown escape character"));
  EXPECT_TRUE(std::all_of(message.begin(), message.end(), [](char c) { return c >= 0x20 && c < 0x7f; }))
      << message;
}

// fuzz_scene_description: a NUL in a mesh name cut every error message about that mesh to
// "" (what() stops at the NUL).
TEST(FuzzRegressionTest, ControlCharacterInFileNameIsRefused) {
  v1::SceneDescription scene;
  ASSERT_TRUE(scene.ParseFromString(Regression("fuzz_scene_description", "nul_in_mesh_name.bin")));
  ASSERT_EQ(scene.objects_size(), 1);
  ASSERT_EQ(scene.objects(0).mesh().name(), std::string("\0\0\0nj", 5));
  try {
    ResolveSceneFiles({}, &scene);
    FAIL() << "no SceneInputError thrown";
  } catch (const SceneInputError& e) {
    EXPECT_STREQ(e.what(), "scene.objects[0].mesh.name '???nj' contains a control character");
  }
  v1::SceneDescription tab = testing::FlatScene(30.0);
  tab.mutable_terrain()->mutable_file()->set_name("flat\t.asc");
  EXPECT_THROW(ResolveSceneFiles({}, &tab), SceneInputError);
}

// fuzz_render_request: a side-scan request with its starboard transducer at z = 2e201 m
// passes validation (every number is finite) and put an infinite ray origin into Embree,
// whose assertion (kept in Debian's libembree3) aborted the process. Now those rays miss.
TEST(FuzzRegressionTest, SideScanTransducerFarAwayRendersWithoutHits) {
  v1::RenderRequest request;
  ASSERT_TRUE(request.ParseFromString(Regression("fuzz_render_request", "side_scan_transducer_z_2e201.bin")));
  ASSERT_TRUE(request.has_side_scan());
  ASSERT_GT(request.side_scan().spec().starboard().position_body_m().z(), 1e200);
  ASSERT_TRUE(ValidateSideScanRequest(request.side_scan(), ServiceLimits{}, "side_scan").ok());

  const auto scene = BuildScene(testing::FlatScene(30.0));
  // Over the middle of the 400 m x 400 m seabed, so the good (port) channel sees it.
  const RigidTransform X_WB = ToEigen(MakePoseProto({200.0, 200.0, 5.0}, RollPitchYaw{}));
  SideScanScratch scratch;
  v1::SideScanResult result;
  const SideScanParams params = MakeSideScanParams(request.side_scan().spec());
  RenderSideScan(*scene, X_WB, params, 42, 1.5, &scratch, &result);
  ASSERT_EQ(result.truth().port_size(), 256);
  ASSERT_EQ(result.truth().starboard_size(), 256);
  const auto hits = [](const google::protobuf::RepeatedPtrField<v1::SampleTruth>& samples) {
    return std::count_if(samples.begin(), samples.end(),
                         [](const v1::SampleTruth& t) { return t.hit_ned_m_size() == 3; });
  };
  EXPECT_GT(hits(result.truth().port()), 50);
  EXPECT_EQ(hits(result.truth().starboard()), 0);
}

// fuzz_render_request: a sound-speed layer 2.4e-317 m thick (depths 0 and 2.4e-317) gave a
// gradient that overflowed to -inf; the ray tracer then never finished a ray (a worker
// hung, its chord list growing). Such a profile is now INVALID_ARGUMENT; 1 mm layers work.
TEST(FuzzRegressionTest, SoundSpeedLayerThinnerThanAMillimetreIsRefused) {
  v1::RenderRequest request;
  ASSERT_TRUE(request.ParseFromString(Regression("fuzz_render_request", "ssp_layer_2e-317_m_thick.bin")));
  ASSERT_TRUE(request.has_side_scan());
  const grpc::Status status = ValidateSideScanRequest(request.side_scan(), ServiceLimits{}, "side_scan");
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), StartsWith("side_scan.spec.signal.water.sound_speed_profile: "));
  EXPECT_THAT(status.error_message(), HasSubstr("must be at least 0.001 m below depth_m[0] = 0"));

  v1::SideScanRequest thin = request.side_scan();
  thin.mutable_spec()->mutable_signal()->mutable_water()->mutable_sound_speed_profile(1)->set_depth_m(1e-3);
  ASSERT_TRUE(ValidateSideScanRequest(thin, ServiceLimits{}, "side_scan").ok());
  const auto scene = BuildScene(testing::FlatScene(30.0));
  SideScanScratch scratch;
  v1::SideScanResult result;
  const RigidTransform X_WB = ToEigen(MakePoseProto({200.0, 200.0, 5.0}, RollPitchYaw{}));
  RenderSideScan(*scene, X_WB, MakeSideScanParams(thin.spec()), 42, 1.5, &scratch, &result);
  EXPECT_EQ(result.port_size(), 256);
  EXPECT_GT(result.rays_traced(), 0u);
}

// fuzz_scene_description: an object scale of 6e247 (finite, so valid) placed the box's
// vertices at infinity.
TEST(FuzzRegressionTest, ObjectPlacedBeyondFloatRangeIsASceneInputError) {
  v1::SceneDescription scene;
  ASSERT_TRUE(scene.ParseFromString(Regression("fuzz_scene_description", "object_scale_6e247.bin")));
  ResolveSceneFiles({}, &scene);
  ASSERT_EQ(ValidateSceneDescription(scene), "");
  try {
    BuildScene(scene);
    FAIL() << "no SceneInputError thrown";
  } catch (const SceneInputError& e) {
    EXPECT_STREQ(e.what(),
                 "box.off: scale 6.0066e+247 and pose_ned place vertices beyond the float range (about 3.4e38 m)");
  }
  scene.mutable_objects(0)->set_scale(1e30);
  EXPECT_EQ(BuildScene(scene)->info().object_count(), 1u);
}

// fuzz_message_file: a complex YAML key made yaml-cpp's bare "bad conversion" escape
// without the file name; a long unquoted scalar overflowed the stack in std::regex
// (libstdc++'s executor recurses per character; 50 000 digits crash a Release build).
TEST(FuzzRegressionTest, ScenarioYamlComplexKeyAndLongScalar) {
  v1::Scenario scenario;
  EXPECT_THAT([&] { ParseMessageText(Regression("fuzz_message_file", "complex_key.yaml"), "c.yaml", &scenario); },
              ::testing::ThrowsMessage<std::runtime_error>(
                  StartsWith("c.yaml: line 1: invalid YAML: mapping keys must be field names")));

  ParseMessageText(Regression("fuzz_message_file", "unquoted_scalar_20000_digits.yaml"), "l.yaml", &scenario);
  EXPECT_EQ(scenario.name(), std::string(20000, '1'));
  const std::string digits(300000, '7');
  ParseMessageText("name: " + digits + "\n", "l.yaml", &scenario);
  EXPECT_EQ(scenario.name(), digits);
  // A 256-character number is still a number.
  ParseMessageText("duration_s: 1" + std::string(255, '0') + "\n", "n.yaml", &scenario);
  EXPECT_DOUBLE_EQ(scenario.duration_s(), 1e255);
}

// fuzz_render_request: an echo-sounder max_range_m of 3.6e-306 m with 0.098 m bins passed
// validation and gave zero range bins; RenderEchoSounder then dereferenced
// max_element of the empty envelope (a null pointer on a fresh worker thread).
TEST(FuzzRegressionTest, ZeroRangeBinsAreInvalid) {
  v1::RenderRequest request;
  ASSERT_TRUE(request.ParseFromString(Regression("fuzz_render_request", "echo_max_range_4e-306_no_bins.bin")));
  ASSERT_TRUE(request.has_echo_sounder());
  const grpc::Status echo = ValidateEchoSounderRequest(request.echo_sounder(), ServiceLimits{}, "echo_sounder");
  EXPECT_EQ(echo.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(echo.error_message(),
            "echo_sounder.spec.range_resolution_m 0.0976568 gives no range bin for max_range_m 3.64556e-306");

  v1::MultibeamRequest multibeam;
  *multibeam.mutable_context() = request.echo_sounder().context();
  v1::MultibeamSpec& spec = *multibeam.mutable_spec();
  *spec.mutable_mount_body() = request.echo_sounder().spec().mount_body();
  spec.set_beam_count(8);
  spec.set_swath_angle_rad(1.0);
  spec.set_max_range_m(1e-12);
  spec.set_range_resolution_m(0.05);
  spec.mutable_along_track()->set_beamwidth_rad(0.02);
  spec.mutable_across_track()->set_beamwidth_rad(0.02);
  spec.mutable_signal()->set_frequency_hz(300000);
  spec.mutable_signal()->set_source_level_db(210);
  const grpc::Status none = ValidateMultibeamRequest(multibeam, ServiceLimits{}, "multibeam");
  EXPECT_EQ(none.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(none.error_message(), StartsWith("multibeam.spec.range_resolution_m 0.05 gives no range bin"));
  // One bin, even when the resolution exceeds the range, is fine.
  spec.set_max_range_m(0.01);
  EXPECT_TRUE(ValidateMultibeamRequest(multibeam, ServiceLimits{}, "multibeam").ok());
}

// fuzz_png_heightmap: a 94-byte PNG whose zTXt chunk declares 2 067 139 070 bytes made
// libpng allocate and clear about 2 GB inside cv::imdecode. The chunk walk refuses it first.
TEST(FuzzRegressionTest, PngChunkLongerThanTheFileIsRefusedBeforeDecoding) {
  const std::string sidecar = "cell_size_m: 2\nelevation_scale_m: -0.01\n";
  const std::string png = Regression("fuzz_png_heightmap", "ztxt_chunk_declares_2gb.png");
  ASSERT_EQ(png.size(), 94u);
  EXPECT_EQ(SceneErrorOf([&] { LoadTerrainMesh("h.png", png, sidecar, {}); }),
            "h.png: PNG does not decode: the 'zTXt' chunk at byte 74 declares 2067139070 bytes but only 8 follow "
            "(truncated?)");
  // The same chunk header put before the IEND of a good image; without it the image loads.
  const std::string good = Png16(1, 6);
  ASSERT_EQ(good.substr(good.size() - 8, 4), "IEND");
  EXPECT_EQ(LoadTerrainMesh("h.png", good, sidecar, {}).vertices_m.size(), 6u);
  const std::string bad = good.substr(0, good.size() - 12) + png.substr(74) + good.substr(good.size() - 12);
  EXPECT_THAT(SceneErrorOf([&] { LoadTerrainMesh("h.png", bad, sidecar, {}); }),
              HasSubstr("'zTXt' chunk at byte " + std::to_string(good.size() - 12) + " declares 2067139070 bytes"));
}

// fuzz_off: CGAL casts OFF colours to unsigned char (whole numbers as they are, fractions
// times 255); a vertex colour of 2429496729555 was undefined behaviour there.
TEST(FuzzRegressionTest, OffColourOutOfRangeIsASceneError) {
  const std::string content = Regression("fuzz_off", "coff_colour_2e12.off");
  EXPECT_EQ(SceneErrorOf([&] { ParseObjectMesh(content, "c.off"); }),
            "c.off: line 3: colour '2429496729555' '0' '0' is out of range: integers 0 to 255 or fractions 0 to 1");
  const std::string head = "COFF\n3 1 0\n0 0 0 0.5 0.5 1\n1 0 0 0 0 0\n0 1 0 255 255 255\n3 0 1 2";
  EXPECT_EQ(ParseObjectMesh(head + "\n", "c.off").triangles.size(), 1u);
  EXPECT_EQ(ParseObjectMesh(head + " 0.25 1 0\n", "c.off").triangles.size(), 1u);
  EXPECT_THAT(SceneErrorOf([&] { ParseObjectMesh(head + " 0.5 1 255\n", "c.off"); }),
              StartsWith("c.off: line 6: colour '0.5' '1' '255' is out of range"));
  EXPECT_THAT(SceneErrorOf([&] { ParseObjectMesh(head + " 0 0 nan\n", "c.off"); }), HasSubstr("out of range"));
  EXPECT_THAT(SceneErrorOf([&] { ParseObjectMesh("COFF\n3 1 0\n0 0 0 -1 0 0\n1 0 0 0 0 0\n0 1 0 0 0 0\n3 0 1 2\n",
                                                 "c.off"); }),
              StartsWith("c.off: line 3: colour '-1' '0' '0' is out of range"));
}

// What Embree would assert on is a miss, in Intersect and lane by lane in IntersectFan.
TEST(FuzzRegressionTest, RaysEmbreeCannotTraceMiss) {
  const auto scene = BuildScene(testing::FlatScene(30.0));
  const EmbreeScene& bvh = scene->bvh();
  const Eigen::Vector3f down(0.0f, 0.0f, 1.0f);
  const Eigen::Vector3f origin(200.0f, 200.0f, 5.0f);
  const float inf = std::numeric_limits<float>::infinity();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  ASSERT_TRUE(bvh.Intersect(origin, down, 100.0f).hit());
  EXPECT_FALSE(bvh.Intersect({200.0f, 200.0f, -2e18f}, down, inf).hit());
  EXPECT_FALSE(bvh.Intersect({200.0f, inf, 5.0f}, down, 100.0f).hit());
  EXPECT_FALSE(bvh.Intersect({nan, 200.0f, 5.0f}, down, 100.0f).hit());
  EXPECT_FALSE(bvh.Intersect(origin, {0.0f, nan, 1.0f}, 100.0f).hit());
  EXPECT_FALSE(bvh.Intersect(origin, down, nan).hit());

  std::vector<Eigen::Vector3f> directions(20, down);
  directions[3] = {inf, 0.0f, 1.0f};
  directions[17] = {0.0f, 0.0f, nan};
  std::vector<RayHit> hits(directions.size());
  bvh.IntersectFan(origin, directions, 100.0f, hits);
  for (size_t i = 0; i < directions.size(); ++i) {
    EXPECT_EQ(hits[i].hit(), i != 3 && i != 17) << i;
    if (hits[i].hit()) {
      EXPECT_NEAR(hits[i].distance_m, 25.0f, 1e-4f) << i;
    }
  }
  bvh.IntersectFan({inf, 0.0f, 0.0f}, directions, 100.0f, hits);
  EXPECT_TRUE(std::none_of(hits.begin(), hits.end(), [](const RayHit& h) { return h.hit(); }));
}

// The fuzzers' seeds are valid inputs of their formats.
TEST(FuzzRegressionTest, LoaderSeedsLoad) {
  const std::vector<std::pair<std::string, std::string>> terrains = {
      {"fuzz_esri_ascii", ".asc"}, {"fuzz_xyz_soundings", ".xyz"}, {"fuzz_png_heightmap", ".png"}};
  const std::string sidecar = "cell_size_m: 2\nelevation_scale_m: -0.01\nelevation_offset_m: -10\nnodata_value: 0\n";
  int loaded = 0;
  for (const auto& [target, extension] : terrains) {
    for (const auto& seed : Seeds(target)) {
      const TriangleMesh mesh =
          LoadTerrainMesh("seed" + extension, ReadPath(seed), extension == ".png" ? sidecar : "", {});
      EXPECT_FALSE(mesh.vertices_m.empty()) << seed;
      EXPECT_TRUE(AllVerticesFinite(mesh)) << seed;
      ++loaded;
    }
  }
  for (const char* format : {"obj", "ply", "off"}) {
    for (const auto& seed : Seeds(std::string("fuzz_") + format)) {
      EXPECT_FALSE(ParseObjectMesh(ReadPath(seed), std::string("seed.") + format).triangles.empty()) << seed;
      ++loaded;
    }
  }
  for (const auto& seed : Seeds("fuzz_png_sidecar")) {
    EXPECT_FALSE(LoadTerrainMesh("seed.png", Png16(4, 5), ReadPath(seed), {}).triangles.empty()) << seed;
    ++loaded;
  }
  EXPECT_GE(loaded, 25);
}

TEST(FuzzRegressionTest, RequestAndSceneSeedsAreValid) {
  const ServiceLimits limits;
  int requests = 0;
  for (const auto& seed : Seeds("fuzz_render_request")) {
    v1::RenderRequest request;
    ASSERT_TRUE(request.ParseFromString(ReadPath(seed))) << seed;
    grpc::Status status;
    if (request.has_echo_sounder()) status = ValidateEchoSounderRequest(request.echo_sounder(), limits, "");
    if (request.has_side_scan()) status = ValidateSideScanRequest(request.side_scan(), limits, "");
    if (request.has_multibeam()) status = ValidateMultibeamRequest(request.multibeam(), limits, "");
    if (request.has_camera()) status = ValidateCameraRequest(request.camera(), limits, "");
    EXPECT_TRUE(status.ok()) << seed << ": " << status.error_message();
    EXPECT_NE(request.sensor_case(), v1::RenderRequest::SENSOR_NOT_SET) << seed;
    ++requests;
  }
  EXPECT_GE(requests, 4);
  int scenes = 0;
  for (const auto& seed : Seeds("fuzz_scene_description")) {
    v1::SceneDescription scene;
    ASSERT_TRUE(scene.ParseFromString(ReadPath(seed))) << seed;
    ResolveSceneFiles({}, &scene);
    EXPECT_EQ(ValidateSceneDescription(scene), "") << seed;
    EXPECT_GT(BuildScene(scene)->info().triangle_count(), 0u) << seed;
    ++scenes;
  }
  EXPECT_GE(scenes, 3);
}

}  // namespace
}  // namespace bathyray
