// Dataset worlds: determinism, the terrain models recovered from the grid, the server
// building the generated scene with the same seabed, object placement rules, the survey
// line, materials, water and the config errors.
#include "dynamics_client/dataset/world_generator.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <filesystem>
#include <fstream>
#include <utility>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "proto/message_file.h"
#include "proto/proto_conversions.h"
#include "proto/random.h"
#include "render_server/scene/esri_ascii_grid.h"
#include "render_server/scene/object_mesh.h"
#include "render_server/scene/scene_builder.h"

namespace bathyray {
namespace {

constexpr double kPi = 3.14159265358979323846;

const LoadedCatalogue& Catalogue() {
  static const LoadedCatalogue catalogue = LoadObjectCatalogue(DefaultCataloguePath());
  return catalogue;
}

v1::DatasetConfig ParseConfig(const std::string& yaml) {
  v1::DatasetConfig config;
  ParseMessageText(yaml, "test.yaml", &config);
  ValidateDatasetWorldConfig(config, "test.yaml");
  return config;
}

// A busy world: relief, slope, outcrops, ripples, four materials, objects, water.
const char* kRichConfig = R"(
name: rich
terrain:
  size_m: 120
  cell_size_m: 0.5
  depth_m: {min: 25, max: 35}
  fractal: {amplitude_m: {min: 0.5, max: 1.5}, octaves: 5}
  ripples: {probability: 1, amplitude_m: {min: 0.05, max: 0.1}, wavelength_m: {min: 1.5, max: 2.5}, direction_deg: {min: 0, max: 180}}
  outcrops: {count: {min: 1, max: 3}, radius_m: {min: 3, max: 6}, height_m: {min: 0.5, max: 1.5}}
  slope: {slope_deg: {min: 0.5, max: 2}, direction_deg: {min: 0, max: 360}}
  materials: {materials: [{material: mud, weight: 1}, {material: sand, weight: 2}, {material: gravel, weight: 1}], patch_size_m: 15}
objects:
  count: {min: 12, max: 16}
  burial_fraction: {min: 0.1, max: 0.5}
  min_spacing_m: 4
  corridor_half_width_m: 15
  on_track_fraction: 0.3
water:
  water_types: [IB, 3C]
  surface_irradiance: {min: 10, max: 100}
  lamp_intensity_scale: {min: 0.5, max: 2}
  temperature_c: {min: 5, max: 20}
  salinity_psu: {min: 30, max: 36}
survey:
  altitude_m: {min: 6, max: 10}
  heading_deg: {min: 0, max: 360}
  line_length_m: 60
  offset_m: {min: -5, max: 5}
  run_in_s: 4
)";

GeneratedWorld Generate(const v1::DatasetConfig& config, uint64_t seed, double swath_half_width_m = 0.0) {
  return GenerateWorld(config, Catalogue(), std::string(BATHYRAY_SOURCE_DIR) + "/terrains", seed, swath_half_width_m);
}

TEST(WorldGeneratorTest, SameSeedGivesIdenticalSceneAndWorldJson) {
  const v1::DatasetConfig config = ParseConfig(kRichConfig);
  const GeneratedWorld a = Generate(config, 42);
  const GeneratedWorld b = Generate(config, 42);
  EXPECT_EQ(a.scene.SerializeAsString(), b.scene.SerializeAsString());
  EXPECT_EQ(DescribeWorldJson(a), DescribeWorldJson(b));
  EXPECT_GE(a.objects.size(), 8u);
}

TEST(WorldGeneratorTest, DifferentSeedsGiveDifferentTerrainAndObjects) {
  const v1::DatasetConfig config = ParseConfig(kRichConfig);
  const GeneratedWorld a = Generate(config, 1);
  const GeneratedWorld b = Generate(config, 2);
  EXPECT_NE(a.scene.terrain().file().content(), b.scene.terrain().file().content());
  EXPECT_NE(a.scene.terrain().material_map().file().content(), b.scene.terrain().material_map().file().content());
  ASSERT_FALSE(a.objects.empty());
  ASSERT_FALSE(b.objects.empty());
  EXPECT_NE(a.objects[0].pose_ned.position_m().x(), b.objects[0].pose_ned.position_m().x());
  EXPECT_NE(DescribeWorldJson(a), DescribeWorldJson(b));
}

TEST(WorldGeneratorTest, ObjectAndWaterParametersDoNotChangeTheTerrain) {
  const v1::DatasetConfig config = ParseConfig(kRichConfig);
  v1::DatasetConfig changed = config;
  changed.mutable_objects()->mutable_count()->set_min(3);
  changed.mutable_objects()->mutable_count()->set_max(3);
  changed.mutable_objects()->set_min_spacing_m(8);
  changed.mutable_water()->mutable_temperature_c()->set_max(25);
  const GeneratedWorld a = Generate(config, 7);
  const GeneratedWorld b = Generate(changed, 7);
  EXPECT_EQ(a.scene.terrain().file().content(), b.scene.terrain().file().content());
  EXPECT_EQ(a.scene.terrain().material_map().file().content(), b.scene.terrain().material_map().file().content());
  EXPECT_EQ(a.line.depth_m, b.line.depth_m);
  EXPECT_EQ(b.objects.size(), 3u);
  // And ripple parameters leave relief-free material patches alone.
  changed = config;
  changed.mutable_terrain()->mutable_ripples()->mutable_wavelength_m()->set_min(2.0);
  EXPECT_EQ(Generate(changed, 7).scene.terrain().material_map().file().content(),
            a.scene.terrain().material_map().file().content());
}

TEST(WorldGeneratorTest, ServerBuildsTheSceneAndItsSeabedEqualsSeabedDepthAt) {
  const v1::DatasetConfig config = ParseConfig(kRichConfig);
  const GeneratedWorld world = Generate(config, 99);
  ASSERT_EQ(ValidateSceneDescription(world.scene), "");
  // The written grid holds the same depths to float precision.
  const ElevationGrid grid = ParseEsriAsciiGrid(world.scene.terrain().file().content(), "terrain.asc");
  ASSERT_EQ(grid.rows, world.seabed.rows);
  ASSERT_EQ(grid.cols, world.seabed.cols);
  double max_grid_error_m = 0.0;
  for (int r = 0; r < grid.rows; ++r) {
    for (int c = 0; c < grid.cols; ++c) {
      const double server_depth = -grid.elevation_m[static_cast<std::size_t>(r) * grid.cols + c];
      max_grid_error_m = std::max(max_grid_error_m, std::abs(server_depth - world.seabed.Depth(grid.rows - 1 - r, c)));
    }
  }
  EXPECT_LT(max_grid_error_m, 1e-5);
  EXPECT_DOUBLE_EQ(grid.north_of_row0_m, world.seabed.x_max_m());
  EXPECT_DOUBLE_EQ(grid.east_of_col0_m, world.seabed.y0_m);

  const std::shared_ptr<const Scene> scene = BuildScene(world.scene);
  ASSERT_EQ(scene->info().object_count(), world.objects.size());
  // Vertical rays down at random points (objects included: a ray that hits one is skipped).
  SplitMix64 random(5);
  int compared = 0;
  double max_error_m = 0.0;
  for (int k = 0; k < 2000; ++k) {
    const double x = world.seabed.x0_m + (world.seabed.x_max_m() - world.seabed.x0_m) * random.NextUniform();
    const double y = world.seabed.y0_m + (world.seabed.y_max_m() - world.seabed.y0_m) * random.NextUniform();
    const RayHit hit = scene->bvh().Intersect(Eigen::Vector3f(static_cast<float>(x), static_cast<float>(y), 0.0f),
                                              Eigen::Vector3f(0.0f, 0.0f, 1.0f), 1000.0f);
    ASSERT_TRUE(hit.hit());
    if (hit.object_id != 0) continue;
    ++compared;
    max_error_m = std::max(max_error_m, std::abs(hit.distance_m - world.SeabedDepthAt(x, y)));
  }
  EXPECT_GT(compared, 1900);
  EXPECT_LT(max_error_m, 1e-3);
  // Outside the grid: the nearest edge.
  EXPECT_DOUBLE_EQ(world.SeabedDepthAt(world.seabed.x_max_m() + 50.0, 0.0),
                   world.SeabedDepthAt(world.seabed.x_max_m(), 0.0));
}

TEST(WorldGeneratorTest, SceneCarriesMaterialMapAndObjects) {
  const GeneratedWorld world = Generate(ParseConfig(kRichConfig), 3);
  const v1::MaterialMap& map = world.scene.terrain().material_map();
  ASSERT_EQ(map.materials_size(), static_cast<int>(world.seabed.materials.size()));
  const ElevationGrid codes = ParseEsriAsciiGrid(map.file().content(), "material_map.asc");
  ASSERT_EQ(codes.rows, world.seabed.rows);
  for (int r = 0; r < codes.rows; ++r) {
    for (int c = 0; c < codes.cols; ++c) {
      const float code = codes.elevation_m[static_cast<std::size_t>(r) * codes.cols + c];
      ASSERT_EQ(code, static_cast<float>(world.seabed.material_code[static_cast<std::size_t>(codes.rows - 1 - r) *
                                                                        codes.cols + c]));
    }
  }
  ASSERT_EQ(world.scene.objects_size(), static_cast<int>(world.objects.size()));
  for (int i = 0; i < world.scene.objects_size(); ++i) {
    const v1::SceneObject& object = world.scene.objects(i);
    EXPECT_EQ(object.id(), static_cast<uint32_t>(i + 1));
    EXPECT_EQ(object.id(), world.objects[static_cast<std::size_t>(i)].object_id);
    EXPECT_FALSE(object.mesh().content().empty());
    EXPECT_EQ(object.name(), world.objects[static_cast<std::size_t>(i)].class_name);
    const int c = Catalogue().IndexOf(object.name());
    ASSERT_GE(c, 0);
    EXPECT_EQ(world.objects[static_cast<std::size_t>(i)].category_id, static_cast<uint32_t>(c + 1));
  }
}

// Mean periodogram of the depth along s = x cos(theta) + y sin(theta), at wavelength lambda.
double Periodogram(const GeneratedWorld& world, double theta_rad, double lambda_m) {
  const SeabedGrid& g = world.seabed;
  std::complex<double> sum = 0.0;
  double mean = 0.0;
  for (double d : g.depth_m) mean += d;
  mean /= static_cast<double>(g.depth_m.size());
  const double k = 2.0 * kPi / lambda_m;
  for (int i = 0; i < g.rows; i += 1) {
    for (int j = 0; j < g.cols; j += 1) {
      const double s = (g.x0_m + i * g.cell_size_m) * std::cos(theta_rad) + (g.y0_m + j * g.cell_size_m) * std::sin(theta_rad);
      sum += (g.Depth(i, j) - mean) * std::polar(1.0, -k * s);
    }
  }
  return std::norm(sum);
}

TEST(WorldGeneratorTest, RippleWavelengthAndAmplitudeAreRecoveredFromTheGrid) {
  for (const double direction_deg : {0.0, 90.0, 30.0}) {
    SCOPED_TRACE(direction_deg);
    const v1::DatasetConfig config = ParseConfig(
        "terrain: {size_m: 60, cell_size_m: 0.25, depth_m: {min: 20, max: 20}, ripples: {probability: 1, "
        "amplitude_m: {min: 0.08, max: 0.08}, wavelength_m: {min: 1.3, max: 1.3}, direction_deg: {min: " +
        std::to_string(direction_deg) + ", max: " + std::to_string(direction_deg) +
        "}}}\nsurvey: {line_length_m: 20, run_in_s: 1}\n");
    const GeneratedWorld world = Generate(config, 11);
    ASSERT_TRUE(world.terrain.ripples);
    double best_lambda = 0.0, best_power = -1.0;
    for (double lambda = 0.9; lambda <= 2.5; lambda += 0.01) {
      const double power = Periodogram(world, direction_deg * kPi / 180.0, lambda);
      if (power > best_power) {
        best_power = power;
        best_lambda = lambda;
      }
    }
    EXPECT_NEAR(best_lambda, 1.3, world.seabed.cell_size_m);
    EXPECT_NEAR(best_lambda, 1.3, 0.03);  // far better than a cell in fact
    // RMS of a sinusoid of amplitude a: a / sqrt(2).
    double sum2 = 0.0;
    for (double d : world.seabed.depth_m) sum2 += (d - 20.0) * (d - 20.0);
    EXPECT_NEAR(std::sqrt(sum2 / static_cast<double>(world.seabed.depth_m.size())), 0.08 / std::sqrt(2.0), 0.004);
  }
}

TEST(WorldGeneratorTest, RipplesOnlyOnSandAndFadedAtPatchEdges) {
  const v1::DatasetConfig config = ParseConfig(
      "terrain: {size_m: 100, cell_size_m: 0.5, depth_m: {min: 20, max: 20}, ripples: {probability: 1, "
      "amplitude_m: {min: 0.1, max: 0.1}, wavelength_m: {min: 2, max: 2}}, materials: {materials: "
      "[{material: mud, weight: 1}, {material: sand, weight: 1}], patch_size_m: 20}}\n"
      "survey: {line_length_m: 20, run_in_s: 1}\n");
  const GeneratedWorld world = Generate(config, 4);
  const SeabedGrid& g = world.seabed;
  ASSERT_EQ(g.materials[0], "mud");
  double edge_sum = 0.0, inner_sum = 0.0;
  int edge_count = 0, inner_count = 0;
  for (int i = 0; i < g.rows; ++i) {
    for (int j = 0; j < g.cols; ++j) {
      const std::size_t n = static_cast<std::size_t>(i) * g.cols + j;
      const double ripple = std::abs(g.depth_m[n] - 20.0);
      if (g.material_code[n] == 0) {
        ASSERT_EQ(g.depth_m[n], 20.0) << "ripple on mud at " << i << ", " << j;
        continue;
      }
      // Sand: next to mud, or with no mud within 6 m.
      bool next_to_mud = false, far_from_mud = true;
      for (int di = -12; di <= 12; ++di) {
        for (int dj = -12; dj <= 12; ++dj) {
          const int a = std::clamp(i + di, 0, g.rows - 1), b = std::clamp(j + dj, 0, g.cols - 1);
          const bool mud = g.material_code[static_cast<std::size_t>(a) * g.cols + b] == 0;
          if (mud) far_from_mud = false;
          if (mud && std::abs(di) <= 1 && std::abs(dj) <= 1) next_to_mud = true;
        }
      }
      if (next_to_mud) {
        edge_sum += ripple;
        ++edge_count;
      } else if (far_from_mud) {
        inner_sum += ripple;
        ++inner_count;
      }
    }
  }
  ASSERT_GT(edge_count, 100);
  ASSERT_GT(inner_count, 1000);
  // Mean |a sin| = 2 a / pi inside the patches; much less at the edges.
  EXPECT_NEAR(inner_sum / inner_count, 2.0 * 0.1 / kPi, 0.005);
  EXPECT_LT(edge_sum / edge_count, 0.25 * 0.1);
}

TEST(WorldGeneratorTest, RegionalSlopeIsRecoveredByLeastSquares) {
  const v1::DatasetConfig config = ParseConfig(
      "terrain: {size_m: 100, cell_size_m: 1, depth_m: {min: 40, max: 40}, slope: {slope_deg: {min: 3, max: 3}, "
      "direction_deg: {min: 40, max: 40}}}\nsurvey: {line_length_m: 20, run_in_s: 1}\n");
  const GeneratedWorld world = Generate(config, 8);
  const SeabedGrid& g = world.seabed;
  Eigen::MatrixXd A(g.rows * g.cols, 3);
  Eigen::VectorXd z(g.rows * g.cols);
  for (int i = 0; i < g.rows; ++i) {
    for (int j = 0; j < g.cols; ++j) {
      const int n = i * g.cols + j;
      A.row(n) << 1.0, g.x0_m + i * g.cell_size_m, g.y0_m + j * g.cell_size_m;
      z(n) = g.Depth(i, j);
    }
  }
  const Eigen::Vector3d fit = A.colPivHouseholderQr().solve(z);
  EXPECT_NEAR(fit(0), 40.0, 1e-4);
  EXPECT_NEAR(std::atan(std::hypot(fit(1), fit(2))) * 180.0 / kPi, 3.0, 1e-4);
  EXPECT_NEAR(std::atan2(fit(2), fit(1)) * 180.0 / kPi, 40.0, 1e-3);
}

TEST(WorldGeneratorTest, MaterialFractionsFollowTheWeightsInPatches) {
  const v1::DatasetConfig config = ParseConfig(
      "terrain: {size_m: 100, cell_size_m: 0.5, materials: {materials: [{material: mud, weight: 1}, "
      "{material: sand, weight: 2}, {material: gravel, weight: 3}, {material: rock, weight: 4}], patch_size_m: 10}}\n"
      "survey: {line_length_m: 20, run_in_s: 1}\n");
  for (uint64_t seed = 1; seed <= 3; ++seed) {
    const GeneratedWorld world = Generate(config, seed);
    const SeabedGrid& g = world.seabed;
    ASSERT_EQ(g.materials, (std::vector<std::string>{"mud", "sand", "gravel", "rock"}));
    std::vector<double> count(4, 0.0);
    for (uint8_t code : g.material_code) count[code] += 1.0;
    const double nodes = static_cast<double>(g.material_code.size());
    // Quantile thresholds: exact to one node.
    for (int k = 0; k < 4; ++k) EXPECT_NEAR(count[static_cast<std::size_t>(k)] / nodes, 0.1 * (k + 1), 1.0 / nodes);
    // Patches, not salt and pepper: neighbours nearly always agree (a field of
    // independent cells would agree 30 % of the time).
    int same = 0, pairs = 0;
    for (int i = 0; i + 1 < g.rows; ++i) {
      for (int j = 0; j + 1 < g.cols; ++j) {
        const uint8_t here = g.material_code[static_cast<std::size_t>(i) * g.cols + j];
        same += here == g.material_code[static_cast<std::size_t>(i + 1) * g.cols + j];
        same += here == g.material_code[static_cast<std::size_t>(i) * g.cols + j + 1];
        pairs += 2;
      }
    }
    EXPECT_GT(static_cast<double>(same) / pairs, 0.9);
    EXPECT_NEAR(world.terrain.material_fractions[3], 0.4, 1.0 / nodes);
  }
}

TEST(WorldGeneratorTest, OutcropsAreRockMounds) {
  const v1::DatasetConfig config = ParseConfig(
      "terrain: {size_m: 100, cell_size_m: 0.5, depth_m: {min: 30, max: 30}, outcrops: {count: {min: 2, max: 2}, "
      "radius_m: {min: 6, max: 6}, height_m: {min: 2, max: 2}}}\nsurvey: {line_length_m: 20, run_in_s: 1}\n");
  const GeneratedWorld world = Generate(config, 21);
  ASSERT_EQ(world.terrain.outcrops.size(), 2u);
  ASSERT_EQ(world.seabed.materials.back(), "rock");
  for (const Outcrop& mound : world.terrain.outcrops) {
    // Peak height at the centre (unless the other mound adds to it).
    EXPECT_LE(world.SeabedDepthAt(mound.north_m, mound.east_m), 30.0 - 2.0 + 0.05);
    const int i = static_cast<int>(std::lround((mound.north_m - world.seabed.x0_m) / world.seabed.cell_size_m));
    const int j = static_cast<int>(std::lround((mound.east_m - world.seabed.y0_m) / world.seabed.cell_size_m));
    if (i >= 0 && i < world.seabed.rows && j >= 0 && j < world.seabed.cols) {
      EXPECT_EQ(world.seabed.materials[world.seabed.material_code[static_cast<std::size_t>(i) * world.seabed.cols + j]],
                "rock");
    }
  }
}

TEST(WorldGeneratorTest, ObjectsStayInTheCorridorApartAndBuriedAsDrawn) {
  const v1::DatasetConfig config = ParseConfig(kRichConfig);
  for (uint64_t seed = 100; seed < 106; ++seed) {
    SCOPED_TRACE(seed);
    const GeneratedWorld world = Generate(config, seed);
    EXPECT_EQ(world.objects.size() + world.objects_dropped, world.objects_requested);
    EXPECT_GE(world.objects_requested, 12u);
    EXPECT_LE(world.objects_requested, 16u);
    const Eigen::Vector2d centre = 0.5 * (world.line.start_ne_m + world.line.end_ne_m);
    int on_track = 0;
    for (std::size_t a = 0; a < world.objects.size(); ++a) {
      const WorldObject& object = world.objects[a];
      const Eigen::Vector3d p_WO = ToEigen(object.pose_ned.position_m());
      const Eigen::Vector2d d = p_WO.head<2>() - centre;
      const double along = d.dot(world.line.direction_ne());
      const double across = d.dot(world.line.starboard_ne());
      EXPECT_LE(std::abs(along), 0.5 * world.line.length_m + 1e-9);
      EXPECT_LE(std::abs(across), 15.0 + 1e-9);
      EXPECT_NEAR(across, object.cross_track_m, 1e-9);
      on_track += std::abs(across) <= 2.0 ? 1 : 0;
      for (std::size_t b = 0; b < a; ++b) {
        const Eigen::Vector2d q = ToEigen(world.objects[b].pose_ned.position_m()).head<2>();
        EXPECT_GE((q - p_WO.head<2>()).norm(), 4.0);
      }
      // The placed mesh: its lowest vertex is burial_depth_m below the deepest seabed
      // under its footprint, and no vertex of its base is above the seabed.
      const int c = Catalogue().IndexOf(object.class_name);
      const v1::CatalogueObject& spec = Catalogue().spec.objects(c);
      const TriangleMesh mesh_O = ParseObjectMesh(Catalogue().classes[static_cast<std::size_t>(c)].mesh_bytes, "mesh.off");
      TriangleMesh mesh_W;
      AppendTransformed(mesh_O, ToEigen(object.pose_ned), object.scale, &mesh_W);
      const Eigen::AlignedBox3d bounds_W = Bounds(mesh_W);
      const double seabed_m =
          world.seabed.MaxDepthInRect(bounds_W.min().x(), bounds_W.max().x(), bounds_W.min().y(), bounds_W.max().y());
      EXPECT_NEAR(bounds_W.max().z() - seabed_m, object.burial_depth_m, 1e-4);
      EXPECT_NEAR(object.burial_depth_m, object.burial_fraction * (bounds_W.max().z() - bounds_W.min().z()), 1e-4);
      if (spec.buriable()) {
        EXPECT_GE(object.burial_fraction, 0.1);
        EXPECT_LE(object.burial_fraction, 0.5);
      } else {
        EXPECT_EQ(object.burial_fraction, 0.0);
      }
      for (const Eigen::Vector3f& p : mesh_W.vertices_m) {
        if (p.z() > bounds_W.max().z() - 1e-3 && object.tilt_rad == 0.0) {
          EXPECT_GE(p.z() + 1e-4, world.SeabedDepthAt(p.x(), p.y()));
        }
      }
      EXPECT_LE(object.tilt_rad, spec.max_tilt_deg() * kPi / 180.0 + 1e-12);
      EXPECT_NEAR(object.extent_m.z(), object.scale * (Catalogue().classes[static_cast<std::size_t>(c)].bounds_max_O_m.z() -
                                                       Catalogue().classes[static_cast<std::size_t>(c)].bounds_min_O_m.z()),
                  1e-9);
      EXPECT_TRUE(bounds_W.contains(object.centre_ned_m));
    }
    EXPECT_GE(on_track + static_cast<int>(world.objects_dropped),
              static_cast<int>(std::llround(0.3 * world.objects_requested)));
  }
}

TEST(WorldGeneratorTest, CrowdedCorridorDropsObjectsButKeepsTheSpacing) {
  v1::DatasetConfig config = ParseConfig(kRichConfig);
  config.mutable_objects()->mutable_count()->set_min(200);
  config.mutable_objects()->mutable_count()->set_max(200);
  config.mutable_objects()->set_corridor_half_width_m(3);
  config.mutable_objects()->set_min_spacing_m(6);
  const GeneratedWorld world = Generate(config, 5);
  EXPECT_EQ(world.objects_requested, 200u);
  EXPECT_GT(world.objects_dropped, 100u);
  EXPECT_EQ(world.objects.size() + world.objects_dropped, 200u);
  for (std::size_t a = 0; a < world.objects.size(); ++a) {
    for (std::size_t b = 0; b < a; ++b) {
      const Eigen::Vector2d d =
          (ToEigen(world.objects[a].pose_ned.position_m()) - ToEigen(world.objects[b].pose_ned.position_m())).head<2>();
      EXPECT_GE(d.norm(), 6.0);
    }
  }
  for (std::size_t k = 0; k < world.objects.size(); ++k) EXPECT_EQ(world.objects[k].object_id, k + 1);
}

TEST(WorldGeneratorTest, DefaultCorridorIsTheSwathAndObjectsStayInTheWorld) {
  v1::DatasetConfig config = ParseConfig(kRichConfig);
  config.mutable_objects()->set_corridor_half_width_m(0);
  EXPECT_EQ(Generate(config, 1, 0.0).corridor_half_width_m, 20.0);
  // A swath wider than the world: objects are still placed only where there is seabed.
  config.mutable_objects()->mutable_count()->set_min(40);
  config.mutable_objects()->mutable_count()->set_max(40);
  const GeneratedWorld world = Generate(config, 1, 150.0);
  EXPECT_EQ(world.corridor_half_width_m, 150.0);
  EXPECT_GT(world.objects.size(), 20u);
  int far_out = 0;
  for (const WorldObject& object : world.objects) {
    const int c = Catalogue().IndexOf(object.class_name);
    const TriangleMesh mesh_O = ParseObjectMesh(Catalogue().classes[static_cast<std::size_t>(c)].mesh_bytes, "mesh.off");
    TriangleMesh mesh_W;
    AppendTransformed(mesh_O, ToEigen(object.pose_ned), object.scale, &mesh_W);
    const Eigen::AlignedBox3d bounds_W = Bounds(mesh_W);
    EXPECT_GE(bounds_W.min().x(), world.seabed.x0_m - 1e-4);
    EXPECT_LE(bounds_W.max().x(), world.seabed.x_max_m() + 1e-4);
    EXPECT_GE(bounds_W.min().y(), world.seabed.y0_m - 1e-4);
    EXPECT_LE(bounds_W.max().y(), world.seabed.y_max_m() + 1e-4);
    far_out += std::abs(object.cross_track_m) > 20.0 ? 1 : 0;
  }
  EXPECT_GT(far_out, 0);  // the wide corridor is used
}

TEST(WorldGeneratorTest, SurveyLineKeepsItsAltitudeAndFitsTheWorld) {
  const v1::DatasetConfig config = ParseConfig(kRichConfig);
  for (uint64_t seed = 1; seed <= 8; ++seed) {
    const GeneratedWorld world = Generate(config, seed);
    const SurveyLine& line = world.line;
    EXPECT_GE(line.altitude_m, 6.0);
    EXPECT_LE(line.altitude_m, 10.0);
    EXPECT_NEAR((line.end_ne_m - line.start_ne_m).norm(), 60.0, 1e-9);
    EXPECT_NEAR((line.start_ne_m - line.run_in_start_ne_m).norm(), 4.0 * 1.5, 1e-9);
    EXPECT_NEAR(std::abs((0.5 * (line.start_ne_m + line.end_ne_m)).dot(line.starboard_ne())), std::abs(line.offset_m), 1e-9);
    double min_altitude = INFINITY;
    for (int k = 0; k <= 1000; ++k) {
      const Eigen::Vector2d p = line.run_in_start_ne_m + (line.end_ne_m - line.run_in_start_ne_m) * (k / 1000.0);
      min_altitude = std::min(min_altitude, world.SeabedDepthAt(p.x(), p.y()) - line.depth_m);
    }
    EXPECT_GE(min_altitude, 0.5 * line.altitude_m - 1e-9);
    EXPECT_GE(min_altitude, line.min_altitude_m - 1e-9);  // the recorded minimum is exact
    EXPECT_NEAR(min_altitude, line.min_altitude_m, 0.05);
    EXPECT_LE(line.start_altitude_m, line.altitude_m + 1e-9);
    EXPECT_TRUE(std::abs(line.start_altitude_m - line.altitude_m) < 1e-9 ||
                std::abs(line.min_altitude_m - 0.5 * line.altitude_m) < 1e-9);
  }
  // A flat seabed: exactly the drawn altitude.
  const GeneratedWorld flat = Generate(ParseConfig("terrain: {size_m: 100, depth_m: {min: 30, max: 30}}\n"
                                                   "survey: {altitude_m: {min: 7, max: 7}, line_length_m: 40}\n"),
                                       2);
  EXPECT_NEAR(flat.line.depth_m, 23.0, 1e-9);
}

TEST(WorldGeneratorTest, RealBathymetryFileIsUsedCentred) {
  const v1::DatasetConfig config = ParseConfig(
      "terrain: {bathymetry_files: [sample_bay.asc], materials: {materials: [{material: sand, weight: 1}, "
      "{material: mud, weight: 1}]}}\nobjects: {count: {min: 5, max: 5}}\nsurvey: {line_length_m: 80, run_in_s: 5}\n");
  const GeneratedWorld world = Generate(config, 3);
  EXPECT_EQ(world.seabed.rows, 101);
  EXPECT_EQ(world.seabed.cols, 101);
  EXPECT_EQ(world.seabed.cell_size_m, 2.0);
  EXPECT_EQ(world.seabed.x0_m, -100.0);
  // Grid cell (northing 100, easting 100) of the file is the NED origin now.
  const ElevationGrid file = ParseEsriAsciiGrid(ReadFileBytes(std::string(BATHYRAY_SOURCE_DIR) + "/terrains/sample_bay.asc"),
                                                "sample_bay.asc");
  EXPECT_NEAR(world.SeabedDepthAt(0.0, 0.0), -file.elevation_m[50 * 101 + 50], 1e-5);
  EXPECT_NEAR(world.SeabedDepthAt(100.0, -100.0), -file.elevation_m[0], 1e-5);
  EXPECT_EQ(world.terrain.bathymetry_file, "sample_bay.asc");
  EXPECT_EQ(nlohmann::json::parse(DescribeWorldJson(world))["terrain"]["source"], "sample_bay.asc");
  EXPECT_EQ(world.objects.size(), 5u);
  EXPECT_EQ(ValidateSceneDescription(world.scene), "");
  // A line that does not fit this world is refused by name.
  v1::DatasetConfig too_long = config;
  too_long.mutable_survey()->set_line_length_m(190);
  try {
    Generate(too_long, 3);
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("survey.line_length_m"), std::string::npos) << error.what();
  }
}

TEST(WorldGeneratorTest, PngHeightmapWithSidecarIsUsedCentred) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("bathyray_world_png_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()));
  std::filesystem::create_directories(dir);
  // 61 x 81 pixels (rows north-south, columns west-east), 1 m apart; counts rise eastwards
  // by 10 per column: elevation = -40 + 0.01 * count, i.e. 0.1 m shallower per metre east.
  cv::Mat counts(61, 81, CV_16UC1);
  for (int r = 0; r < counts.rows; ++r) {
    for (int c = 0; c < counts.cols; ++c) counts.at<uint16_t>(r, c) = static_cast<uint16_t>(1000 + 10 * c + r);
  }
  ASSERT_TRUE(cv::imwrite((dir / "ramp.png").string(), counts));
  std::ofstream((dir / "ramp.png.yaml").string()) << "cell_size_m: 1\nelevation_scale_m: 0.01\nelevation_offset_m: -40\n";
  v1::DatasetConfig config = ParseConfig("terrain: {bathymetry_files: [ramp.png]}\nsurvey: {line_length_m: 30, run_in_s: 2}\n");
  const GeneratedWorld world = GenerateWorld(config, Catalogue(), dir.string(), 1, 0.0);
  std::filesystem::remove_all(dir);
  EXPECT_EQ(world.seabed.rows, 61);
  EXPECT_EQ(world.seabed.cols, 81);
  EXPECT_EQ(world.seabed.x0_m, -30.0);
  EXPECT_EQ(world.seabed.y0_m, -40.0);
  // Image row 0 is the north edge: row r, column c is at x = 30 - r, y = c - 40.
  for (const auto& [r, c] : {std::pair{0, 0}, std::pair{60, 80}, std::pair{30, 40}, std::pair{7, 51}}) {
    EXPECT_NEAR(world.SeabedDepthAt(30.0 - r, c - 40.0), 40.0 - 0.01 * (1000 + 10 * c + r), 1e-4) << r << ", " << c;
  }
  EXPECT_EQ(ValidateSceneDescription(world.scene), "");
}

TEST(WorldGeneratorTest, WaterIsDrawnWithinTheRanges) {
  const v1::DatasetConfig config = ParseConfig(kRichConfig);
  for (uint64_t seed = 1; seed <= 20; ++seed) {
    const WaterDrawResult water = Generate(config, seed).water;
    EXPECT_TRUE(water.has_water_type && water.has_surface_irradiance && water.has_temperature && water.has_salinity);
    EXPECT_TRUE(water.water_type == "IB" || water.water_type == "3C") << water.water_type;
    EXPECT_GE(water.surface_irradiance, 10.0);
    EXPECT_LE(water.surface_irradiance, 100.0);
    EXPECT_GE(water.lamp_intensity_scale, 0.5);
    EXPECT_LE(water.lamp_intensity_scale, 2.0);
    EXPECT_GE(water.temperature_c, 5.0);
    EXPECT_LE(water.temperature_c, 20.0);
    EXPECT_GE(water.salinity_psu, 30.0);
    EXPECT_LE(water.salinity_psu, 36.0);
  }
  const WaterDrawResult none = Generate(ParseConfig("terrain: {size_m: 100}\nsurvey: {line_length_m: 20}\n"), 1).water;
  EXPECT_FALSE(none.has_water_type || none.has_surface_irradiance || none.has_temperature || none.has_salinity);
  EXPECT_EQ(none.lamp_intensity_scale, 1.0);
}

TEST(WorldGeneratorTest, WorldJsonRecordsEveryObjectAndTheLine) {
  const GeneratedWorld world = Generate(ParseConfig(kRichConfig), 12);
  const nlohmann::json json = nlohmann::json::parse(DescribeWorldJson(world));
  EXPECT_EQ(json["format"], "bathyray.world.v1");
  ASSERT_EQ(json["objects"].size(), world.objects.size());
  const WorldObject& first = world.objects.front();
  EXPECT_EQ(json["objects"][0]["class_name"], first.class_name);
  EXPECT_EQ(json["objects"][0]["category_id"], first.category_id);
  EXPECT_EQ(json["objects"][0]["position_ned_m"][2].get<double>(), first.pose_ned.position_m().z());
  EXPECT_EQ(json["objects"][0]["burial_depth_m"].get<double>(), first.burial_depth_m);
  EXPECT_EQ(json["survey_line"]["depth_m"].get<double>(), world.line.depth_m);
  EXPECT_EQ(json["terrain"]["materials"].size(), world.seabed.materials.size());
  EXPECT_EQ(json["object_placement"]["requested"], world.objects_requested);
  EXPECT_EQ(json["water"]["water_type"], world.water.water_type);
}

std::string ConfigError(const std::string& yaml) {
  v1::DatasetConfig config;
  ParseMessageText(yaml, "bad.yaml", &config);
  try {
    ValidateDatasetWorldConfig(config, "bad.yaml");
  } catch (const std::invalid_argument& error) {
    return error.what();
  }
  return "";
}

TEST(WorldGeneratorTest, ConfigErrorsNameSourceFieldAndValue) {
  EXPECT_EQ(ConfigError("terrain: {size_m: 100}\nsurvey: {line_length_m: 20}\n"), "");
  const struct {
    const char* yaml;
    std::vector<std::string> needles;
  } cases[] = {
      {"terrain: {size_m: 100, cell_size_m: 0.3}\n", {"bad.yaml", "terrain.cell_size_m", "0.3"}},
      {"terrain: {size_m: -5}\n", {"terrain.size_m", "-5"}},
      {"terrain: {depth_m: {min: 40, max: 30}}\n", {"terrain.depth_m", "min 40", "max 30"}},
      {"terrain: {materials: {materials: [{material: steel, weight: 1}]}}\n",
       {"terrain.materials.materials[0].material", "'steel'"}},
      {"terrain: {materials: {materials: [{material: sand, weight: 0}]}}\n",
       {"terrain.materials.materials[0].weight", "0"}},
      {"terrain: {materials: {materials: [{material: sand, weight: 1}, {material: SAND, weight: 1}]}}\n",
       {"terrain.materials.materials[1].material", "twice"}},
      {"terrain: {ripples: {probability: 1, wavelength_m: {min: 0.8, max: 1}}}\n",
       {"terrain.ripples.wavelength_m", "0.8", "3 cells"}},
      {"terrain: {ripples: {probability: 1.5}}\n", {"terrain.ripples.probability", "1.5"}},
      {"terrain: {slope: {slope_deg: {min: 10, max: 60}}}\n", {"terrain.slope.slope_deg", "60"}},
      {"terrain: {fractal: {octaves: 13}}\n", {"terrain.fractal.octaves", "13"}},
      // GeoTIFFs are read through GDAL now; a file without an extension is still refused.
      {"terrain: {bathymetry_files: [seabed]}\n", {"terrain.bathymetry_files[0]", "seabed"}},
      {"objects: {burial_fraction: {min: 0.5, max: 1.5}}\n", {"objects.burial_fraction", "1.5"}},
      {"objects: {on_track_fraction: -0.1}\n", {"objects.on_track_fraction", "-0.1"}},
      {"objects: {classes: [{class_name: box, weight: -1}]}\n", {"objects.classes[0].weight", "-1"}},
      {"water: {water_types: [IB, XX]}\n", {"water.water_types[1]", "'XX'"}},
      {"water: {salinity_psu: {min: 30, max: 60}}\n", {"water.salinity_psu", "60"}},
      {"survey: {altitude_m: {min: -1, max: 5}}\n", {"survey.altitude_m", "-1"}},
      {"terrain: {size_m: 100}\nsurvey: {line_length_m: 90}\n", {"survey.line_length_m", "90"}},
  };
  for (const auto& c : cases) {
    const std::string error = ConfigError(c.yaml);
    SCOPED_TRACE(c.yaml);
    ASSERT_FALSE(error.empty());
    for (const std::string& needle : c.needles) EXPECT_NE(error.find(needle), std::string::npos) << error;
  }
  // A class the catalogue lacks is refused when the world is generated.
  const v1::DatasetConfig config = ParseConfig("objects: {count: {min: 1, max: 1}, classes: [{class_name: ufo, weight: 1}]}\n");
  try {
    Generate(config, 1);
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("objects.classes[0].class_name 'ufo'"), std::string::npos) << error.what();
  }
}

}  // namespace
}  // namespace bathyray
