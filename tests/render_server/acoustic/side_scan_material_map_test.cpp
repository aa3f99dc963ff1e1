// Side-scan over a seabed material map (scene.proto Terrain.material_map): a flat seabed
// whose west half is mud and east half rock. Over a flat seabed a ping's geometry does
// not depend on where it is taken, so the rock half's echoes are the mud half's scaled
// by the ratio of Lambert coefficients (seabed_material.h): every level differs by
// LambertCoefficientDb(rock) - LambertCoefficientDb(mud).
#include <gtest/gtest.h>

#include <numbers>

#include <cmath>
#include <sstream>

#include "proto/proto_conversions.h"
#include "render_server/acoustic/side_scan.h"
#include "render_server/scene/scene_builder.h"
#include "tests/render_server/test_scenes.h"

namespace bathyray {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kDepthM = 30.0;
constexpr double kVehicleDepthM = 20.0;
constexpr double kMaxRangeM = 75.0;
constexpr int kSamples = 1500;
// Noise far below every echo (about 1e-30 of them), so levels are the echoes alone.
constexpr double kNoiseDb = -300.0;
const double kLambertStepDb =
    LambertCoefficientDb(SeabedMaterial::kRock) - LambertCoefficientDb(SeabedMaterial::kMud);

// FlatSeabedAsc's grid (cell centres 0 .. 400 m, 4 m) with a map on the same cells:
// columns 0..49 (easting < 198 m) code 0, the rest code 1.
v1::SceneDescription MudRockScene() {
  v1::SceneDescription scene = testing::FlatScene(kDepthM);
  std::ostringstream os;
  os << "ncols 101\nnrows 101\nxllcenter 0\nyllcenter 0\ncellsize 4\n";
  for (int r = 0; r < 101; ++r) {
    for (int c = 0; c < 101; ++c) os << (c ? " " : "") << (c < 50 ? 0 : 1);
    os << "\n";
  }
  v1::MaterialMap* map = scene.mutable_terrain()->mutable_material_map();
  map->mutable_file()->set_name("classes.asc");
  map->mutable_file()->set_content(os.str());
  map->add_materials("mud");
  map->add_materials("rock");
  return scene;
}

v1::SideScanSpec Spec(bool speckle) {
  v1::SideScanSpec spec;
  spec.mutable_port()->set_depression_angle_rad(20.0 * kDeg);
  spec.mutable_starboard()->set_depression_angle_rad(20.0 * kDeg);
  spec.set_max_range_m(kMaxRangeM);
  spec.set_samples_per_channel(kSamples);
  spec.mutable_along_track()->set_beamwidth_rad(1.0 * kDeg);
  spec.mutable_across_track()->set_beamwidth_rad(50.0 * kDeg);
  spec.set_rays_per_sample(8);
  v1::SonarSignalSpec* signal = spec.mutable_signal();
  signal->set_frequency_hz(400e3);
  signal->set_source_level_db(210.0);
  signal->set_noise_floor_db(kNoiseDb);
  signal->set_tvg("off");
  signal->set_speckle(speckle);
  signal->set_quantisation_min_db(0.0);
  signal->set_quantisation_max_db(160.0);
  return spec;
}

// Heading north: the starboard channel looks east, port west. At easting 100 m both
// swaths (ground range up to 74 m) lie on mud, at easting 300 m on rock.
v1::SideScanResult Ping(const Scene& scene, double easting_m, bool speckle, uint64_t seed) {
  SideScanScratch scratch;
  v1::SideScanResult result;
  RenderSideScan(scene,
                 MakeTransform(Eigen::Vector3d(200.0, easting_m, kVehicleDepthM), Eigen::Quaterniond::Identity()),
                 MakeSideScanParams(Spec(speckle)), seed, 0.0, &scratch, &result);
  return result;
}

// Bins well past the first return (altitude 10 m) and short of the last range.
bool EchoBin(int k) {
  const double range_m = (k + 0.5) * kMaxRangeM / kSamples;
  return range_m > 15.0 && range_m < 70.0;
}

TEST(SideScanMaterialMapTest, SceneMaterialsFollowTheSplitSeabed) {
  const auto scene = BuildScene(MudRockScene());
  std::vector<SeabedMaterial> materials;
  SceneMaterials(*scene, &materials);
  EXPECT_EQ(materials, (std::vector<SeabedMaterial>{SeabedMaterial::kMud, SeabedMaterial::kRock}));
}

// Speckle off: the same seed traces the same rays relative to the vehicle, and the map's
// cell edges are multiples of 4 m (exact in float), so the levels differ by the Lambert
// step up to the float rounding of the levels (~1e-5 dB at 100 dB).
TEST(SideScanMaterialMapTest, RockHalfIsBrighterThanMudHalfByTheLambertStep) {
  ASSERT_EQ(kLambertStepDb, 20.0);
  const auto scene = BuildScene(MudRockScene());
  const v1::SideScanResult mud = Ping(*scene, 100.0, false, 7);
  const v1::SideScanResult rock = Ping(*scene, 300.0, false, 7);
  int compared = 0;
  for (int k = 0; k < kSamples; ++k) {
    if (!EchoBin(k)) continue;
    ASSERT_GT(mud.starboard(k), 20.0) << k;  // an echo, not the noise
    EXPECT_NEAR(rock.starboard(k) - mud.starboard(k), kLambertStepDb, 1e-4) << "bin " << k;
    EXPECT_NEAR(rock.port(k) - mud.port(k), kLambertStepDb, 1e-4) << "bin " << k;
    ++compared;
  }
  EXPECT_GT(compared, 1000);
}

// The split only relabels triangles: a ping over the map's rock half gives the levels of
// the same ping over a seabed that is all rock (and likewise for mud).
TEST(SideScanMaterialMapTest, MappedHalvesRenderLikeUniformSeabeds) {
  const auto mapped = BuildScene(MudRockScene());
  for (const auto& [material, easting_m] : {std::pair{"mud", 100.0}, std::pair{"rock", 300.0}}) {
    v1::SceneDescription uniform = testing::FlatScene(kDepthM);
    uniform.mutable_terrain()->set_material(material);
    const v1::SideScanResult expected = Ping(*BuildScene(uniform), easting_m, true, 11);
    const v1::SideScanResult actual = Ping(*mapped, easting_m, true, 11);
    ASSERT_EQ(actual.starboard_size(), expected.starboard_size());
    for (int k = 0; k < kSamples; ++k) {
      EXPECT_NEAR(actual.starboard(k), expected.starboard(k), 1e-4) << material << " bin " << k;
      EXPECT_NEAR(actual.port(k), expected.port(k), 1e-4) << material << " bin " << k;
    }
  }
}

// Speckle on, different seeds: every level carries 10 log10 of an exponential variable
// (standard deviation 5.57 dB) and its own rays, so a bin's difference scatters by about
// 8 dB; the mean over n bins of both channels is the Lambert step within 4 sd / sqrt(n).
TEST(SideScanMaterialMapTest, WithSpeckleTheMeanLevelsDifferByTheLambertStep) {
  const auto scene = BuildScene(MudRockScene());
  const v1::SideScanResult mud = Ping(*scene, 100.0, true, 21);
  const v1::SideScanResult rock = Ping(*scene, 300.0, true, 22);
  double sum = 0.0, sum_sq = 0.0;
  int n = 0;
  for (int k = 0; k < kSamples; ++k) {
    if (!EchoBin(k)) continue;
    for (double d : {rock.starboard(k) - mud.starboard(k), rock.port(k) - mud.port(k)}) {
      sum += d;
      sum_sq += d * d;
      ++n;
    }
  }
  const double mean = sum / n;
  const double sd = std::sqrt(sum_sq / n - mean * mean);
  EXPECT_GT(sd, 0.8 * std::sqrt(2.0) * 5.57);  // the speckle is there
  EXPECT_NEAR(mean, kLambertStepDb, 4.0 * sd / std::sqrt(n)) << "sd " << sd << " n " << n;
}

}  // namespace
}  // namespace bathyray
