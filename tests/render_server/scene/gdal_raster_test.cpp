#include "render_server/scene/gdal_raster.h"

#include <cmath>
#include <functional>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "proto/number_text.h"
#include "render_server/scene/embree_scene.h"
#include "proto/geodesy.h"
#include "render_server/scene/scene_builder.h"
#include "render_server/scene/scene_error.h"
#include "render_server/scene/scene_memory_estimate.h"
#include "render_server/scene/scene_store.h"
#include "render_server/scene/terrain_loader.h"
#include "tests/render_server/scene/mesh_checks.h"
#include "tests/render_server/scene/synthetic_raster.h"

namespace bathyray {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

using scene_test::kNoData;
using scene_test::RasterSpec;
using scene_test::WriteRaster;

v1::Terrain TerrainOf(const std::string& name, const std::string& content) {
  v1::Terrain terrain;
  terrain.mutable_file()->set_name(name);
  terrain.mutable_file()->set_content(content);
  return terrain;
}

// Local metres, square 2 m cells, north-up, 7 rows x 5 columns; row r column c holds
// -(10 + r + 0.25 c), and cell (3, 2) has no data.
float LocalValue(int r, int c) { return r == 3 && c == 2 ? kNoData : -(10.0f + r + 0.25f * c); }

RasterSpec LocalSpec() {
  RasterSpec spec;
  spec.rows = 7;
  spec.cols = 5;
  spec.geotransform = {1000.0, 2.0, 0.0, 514.0, 0.0, -2.0};
  spec.value = LocalValue;
  return spec;
}

std::string LocalAsc() {
  std::string asc = "ncols 5\nnrows 7\nxllcorner 1000\nyllcorner 500\ncellsize 2\nNODATA_value -9999\n";
  for (int r = 0; r < 7; ++r) {
    for (int c = 0; c < 5; ++c) asc += ExactNumber(LocalValue(r, c)) + (c == 4 ? "\n" : " ");
  }
  return asc;
}

void ExpectSameMesh(const TriangleMesh& a, const TriangleMesh& b) {
  ASSERT_EQ(a.vertices_m.size(), b.vertices_m.size());
  ASSERT_EQ(a.triangles.size(), b.triangles.size());
  for (size_t i = 0; i < a.vertices_m.size(); ++i) EXPECT_EQ(a.vertices_m[i], b.vertices_m[i]) << "vertex " << i;
  EXPECT_EQ(a.triangles, b.triangles);
}

TEST(GdalRasterTest, AnAscThroughGdalGivesTheMeshOfTheAscReader) {
  const GridPlacement placement{505.0, 1003.0};
  const TriangleMesh direct = LoadTerrainMesh("site.asc", LocalAsc(), "", placement);
  // 35 cells, one without data; the quads touching it (4) have no triangles.
  EXPECT_EQ(direct.vertices_m.size(), 34u);
  EXPECT_EQ(direct.triangles.size(), 2u * (6 * 4 - 4));

  // Bounds covering the whole grid send the .asc through GDAL (AAIGrid).
  v1::Terrain terrain = TerrainOf("site.asc", LocalAsc());
  terrain.set_origin_northing_m(placement.origin_northing_m);
  terrain.set_origin_easting_m(placement.origin_easting_m);
  terrain.mutable_bounds()->set_x_min(0);
  terrain.mutable_bounds()->set_y_min(0);
  terrain.mutable_bounds()->set_x_max(1e6);
  terrain.mutable_bounds()->set_y_max(1e6);
  const LoadedTerrain via_gdal = LoadTerrain(terrain);
  ExpectSameMesh(via_gdal.mesh_W, direct);
  EXPECT_EQ(via_gdal.crs_wkt, "");
  ASSERT_EQ(via_gdal.warnings.size(), 1u);
  EXPECT_THAT(via_gdal.warnings[0], HasSubstr("site.asc: the raster (AAIGrid) has no geographic or projected CRS"));

  // The same cells as a GeoTIFF.
  v1::Terrain tif = TerrainOf("site.tif", WriteRaster(LocalSpec()));
  tif.set_origin_northing_m(placement.origin_northing_m);
  tif.set_origin_easting_m(placement.origin_easting_m);
  ExpectSameMesh(LoadTerrain(tif).mesh_W, direct);
  // A local (engineering) CRS, as gdal_translate writes for an .asc, is local metres too.
  RasterSpec engineering = LocalSpec();
  engineering.crs = R"(LOCAL_CS["unnamed",UNIT["metre",1]])";
  v1::Terrain local = TerrainOf("local.tif", WriteRaster(engineering));
  local.set_origin_northing_m(placement.origin_northing_m);
  local.set_origin_easting_m(placement.origin_easting_m);
  const LoadedTerrain local_loaded = LoadTerrain(local);
  ExpectSameMesh(local_loaded.mesh_W, direct);
  EXPECT_EQ(local_loaded.crs_wkt, "");
}

TEST(GdalRasterTest, ReadsAWindowAndAnOverview) {
  RasterSpec spec;
  spec.rows = 64;
  spec.cols = 48;
  spec.geotransform = {0.0, 1.0, 0.0, 64.0, 0.0, -1.0};
  spec.value = [](int r, int c) { return static_cast<float>(-(100 * r + c)); };
  spec.overview_factors = {2, 4};
  const std::string content = WriteRaster(spec);

  v1::Terrain terrain = TerrainOf("big.tif", content);
  // Cell centres x in [10.5, 19.5] (columns 10..19), y in [40.5, 54.5]: rows 9..23.
  terrain.mutable_bounds()->set_x_min(10.2);
  terrain.mutable_bounds()->set_x_max(19.7);
  terrain.mutable_bounds()->set_y_min(40.3);
  terrain.mutable_bounds()->set_y_max(54.6);
  const GdalRaster window = ReadGdalRaster(content, terrain);
  EXPECT_EQ(window.window.rows, 15);
  EXPECT_EQ(window.window.cols, 10);
  EXPECT_EQ(window.elevation_m.front(), -(100.0f * 9 + 10));
  EXPECT_EQ(window.elevation_m.back(), -(100.0f * 23 + 19));
  EXPECT_EQ(window.window.geotransform[0], 10.0);
  EXPECT_EQ(window.window.geotransform[3], 55.0);
  EXPECT_EQ(MeasureGdalRaster(content, terrain).description,
            "scene.terrain.bounds [10.2, 40.3, 19.7, 54.6]: 15 x 10 cells");

  terrain.clear_bounds();
  terrain.set_overview_level(2);
  const GdalRaster overview = ReadGdalRaster(content, terrain);
  EXPECT_EQ(overview.window.rows, 16);
  EXPECT_EQ(overview.window.cols, 12);
  EXPECT_EQ(overview.window.geotransform[1], 4.0);
  EXPECT_EQ(overview.window.geotransform[5], -4.0);
  // Nearest resampling keeps the first cell of each 4 x 4 block.
  EXPECT_EQ(overview.elevation_m[1 * 12 + 2], -(100.0f * 4 + 8));

  terrain.set_overview_level(3);
  EXPECT_THAT([&] { MeasureGdalRaster(content, terrain); },
              ThrowsMessage<SceneError>(HasSubstr("big.tif: scene.terrain.overview_level 3 is beyond the "
                                                  "raster's 2 overviews")));
  terrain.set_overview_level(0);
  terrain.mutable_bounds()->set_x_min(100);
  terrain.mutable_bounds()->set_x_max(200);
  terrain.mutable_bounds()->set_y_min(0);
  terrain.mutable_bounds()->set_y_max(10);
  EXPECT_THAT([&] { MeasureGdalRaster(content, terrain); },
              ThrowsMessage<SceneError>(HasSubstr("big.tif: scene.terrain.bounds [100, 0, 200, 10] hold no "
                                                  "cell centre of the raster, which spans x 0 to 48, y 64 to 0")));
}

TEST(GdalRasterTest, RefusesWhatItCannotRead) {
  EXPECT_THAT([] { ReadGdalRaster("not a raster", TerrainOf("junk.tif", "not a raster")); },
              ThrowsMessage<SceneError>(HasSubstr("junk.tif: GDAL cannot read this file as a raster")));
  v1::Terrain terrain = TerrainOf("site.tif", WriteRaster(LocalSpec()));
  terrain.set_crs("EPSG:999999");
  EXPECT_THAT([&] { ReadGdalRaster(terrain.file().content(), terrain); },
              ThrowsMessage<SceneError>(HasSubstr("site.tif: scene.terrain.crs 'EPSG:999999' is not a CRS")));
  terrain.clear_crs();
  terrain.mutable_geo_origin()->set_lat_deg(43.0);
  EXPECT_THAT([&] { LoadTerrain(terrain); },
              ThrowsMessage<SceneError>(HasSubstr("scene.terrain.geo_origin is set, but the raster has no CRS")));
}

// 30000 x 30000 cells, sparse: a few KiB of file, 900 M cells to read.
std::string HugeSparseTif() {
  RasterSpec spec;
  spec.rows = 30000;
  spec.cols = 30000;
  spec.geotransform = {0.0, 1.0, 0.0, 30000.0, 0.0, -1.0};
  spec.options = {"SPARSE_OK=TRUE", "TILED=YES", "COMPRESS=DEFLATE"};
  return WriteRaster(spec);
}

TEST(GdalRasterTest, AWindowBeyondTheBudgetIsRefusedBeforeItIsRead) {
  v1::SceneDescription scene;
  *scene.mutable_terrain() = TerrainOf("gebco.tif", HugeSparseTif());
  EXPECT_LT(scene.terrain().file().content().size(), 1u << 20);
  scene.mutable_terrain()->mutable_bounds()->set_x_min(0);
  scene.mutable_terrain()->mutable_bounds()->set_y_min(0);
  scene.mutable_terrain()->mutable_bounds()->set_x_max(20000);
  scene.mutable_terrain()->mutable_bounds()->set_y_max(20000);
  const SceneMemoryEstimate estimate = EstimateSceneMemory(scene, 0);
  EXPECT_EQ(estimate.largest_shape, "scene.terrain.bounds [0, 0, 20000, 20000]: 20000 x 20000 cells");
  EXPECT_GT(estimate.build_bytes, 20000ull * 20000 * (8 + 24 + 12));

  SceneStore store("", 4, 1ull << 30);
  EXPECT_THAT([&] { store.Load(scene); },
              ThrowsMessage<SceneStoreFull>(
                  AllOf(HasSubstr("gebco.tif: scene.terrain.bounds [0, 0, 20000, 20000]: 20000 x 20000 cells need"),
                        HasSubstr("the scene budget is 1.0 GiB"))));
  // Past the admission (a huge budget), the reader's own cell limit refuses it.
  EXPECT_THAT([&] { ReadGdalRaster(scene.terrain().file().content(), scene.terrain()); },
              ThrowsMessage<SceneError>(HasSubstr("are more than the limit of 100000000 cells")));
}

// A surface given as a function of latitude and longitude, sampled on a geographic grid
// and on a UTM grid of about the same resolution: an echo straight down at the same
// lat/lon ranges the same in both scenes.
TEST(GdalRasterTest, AnEchoOverEpsg4326AndOverUtmRangesTheSameAtTheSameLatLon) {
  const double lat0 = 43.30, lon0 = 5.35;
  // A smooth seabed about 40 m deep, sloping 20 m over 0.02 deg of latitude.
  const auto depth_at = [&](double lat, double lon) {
    return 40.0 + 1000.0 * (lat - lat0) + 300.0 * (lon - lon0) + 50.0 * (lat - lat0) * (lon - lon0) * 100.0;
  };
  const double step_deg = 0.0002;  // about 22 m north-south, 16 m east-west
  RasterSpec geographic;
  geographic.rows = 120;
  geographic.cols = 120;
  geographic.crs = "EPSG:4326";
  geographic.geotransform = {lon0 - 60 * step_deg, step_deg, 0.0, lat0 + 60 * step_deg, 0.0, -step_deg};
  geographic.value = [&](int r, int c) {
    return static_cast<float>(-depth_at(lat0 + (60 - r - 0.5) * step_deg, lon0 + (c - 60 + 0.5) * step_deg));
  };
  const CrsToWgs84 utm_to_wgs84("EPSG:32631");
  Eigen::Vector3d corner(lat0 + 0.01, lon0 - 0.01, 0.0);
  utm_to_wgs84.Invert(std::span(&corner, 1));
  RasterSpec utm;
  utm.rows = 150;
  utm.cols = 150;
  utm.crs = "EPSG:32631";
  const double cell_m = 15.0;
  utm.geotransform = {std::floor(corner.x()), cell_m, 0.0, std::ceil(corner.y()), 0.0, -cell_m};
  utm.value = [&](int r, int c) {
    Eigen::Vector3d p(utm.geotransform[0] + (c + 0.5) * cell_m, utm.geotransform[3] - (r + 0.5) * cell_m, 0.0);
    utm_to_wgs84.Apply(std::span(&p, 1));
    return static_cast<float>(-depth_at(p.x(), p.y()));
  };

  v1::GeoPoint origin;
  origin.set_lat_deg(lat0);
  origin.set_lon_deg(lon0);
  const LocalTangentFrame frame(origin);
  const auto scene_of = [&](const RasterSpec& spec, const std::string& name) {
    v1::Terrain terrain = TerrainOf(name, WriteRaster(spec));
    *terrain.mutable_geo_origin() = origin;
    LoadedTerrain loaded = LoadTerrain(terrain);
    EXPECT_THAT(loaded.crs_wkt, HasSubstr(spec.crs == "EPSG:4326" ? "WGS 84" : "UTM zone 31N"));
    EXPECT_EQ(scene_test::CountNotFacingUp(loaded.mesh_W), 0);
    return loaded;
  };
  const LoadedTerrain a = scene_of(geographic, "gebco.tif");
  const LoadedTerrain b = scene_of(utm, "utm.tif");
  const std::vector<const TriangleMesh*> meshes_a{&a.mesh_W}, meshes_b{&b.mesh_W};
  const std::vector<uint32_t> ids{0};
  const EmbreeScene bvh_a(meshes_a, ids), bvh_b(meshes_b, ids);
  double max_difference_m = 0.0;
  int echoes = 0;
  for (int i = -4; i <= 4; ++i) {
    for (int j = -4; j <= 4; ++j) {
      const double dlat = 0.002 * i, dlon = 0.002 * j;
      // 10 m below the sea surface, straight down along the local normal (W's z at the
      // origin; the normal there differs from it by < 0.01 deg, a range change < 1e-6).
      std::array<Eigen::Vector3d, 2> p{Eigen::Vector3d(lat0 + dlat, lon0 + dlon, -10.0),
                                       Eigen::Vector3d(lat0 + dlat, lon0 + dlon, -11.0)};
      frame.NedFromGeodetic(p);
      const Eigen::Vector3f origin_W = p[0].cast<float>();
      const Eigen::Vector3f down_W = (p[1] - p[0]).normalized().cast<float>();
      const RayHit hit_a = bvh_a.Intersect(origin_W, down_W, 500.0f);
      const RayHit hit_b = bvh_b.Intersect(origin_W, down_W, 500.0f);
      ASSERT_TRUE(hit_a.hit() && hit_b.hit()) << dlat << " " << dlon;
      // The surface's true depth there, 10 m below the sensor less.
      EXPECT_NEAR(hit_a.distance_m, depth_at(lat0 + dlat, lon0 + dlon) - 10.0, 0.02);
      max_difference_m = std::max(max_difference_m, static_cast<double>(std::abs(hit_a.distance_m - hit_b.distance_m)));
      ++echoes;
    }
  }
  EXPECT_EQ(echoes, 81);
  // Both grids interpolate the same surface linearly; its curvature over a cell bounds
  // the difference (50 * 100 * dlat * dlon over 22 m x 16 m cells: < 2 cm).
  EXPECT_LT(max_difference_m, 0.02);
}

}  // namespace
}  // namespace bathyray

namespace bathyray {
namespace {

// A material map over a UTM raster is in UTM: 2 x 2 cells of 150 m over the plane's
// 300 m square, sand west of easting 690150 and rock east of it. Every seabed triangle
// goes to the material of the cell its centroid's UTM position falls in (W -> WGS 84 ->
// UTM 31N through PROJ), so the split follows the grid's easting, not W's.
TEST(GdalRasterMaterialTest, AMaterialMapOverAUtmRasterSplitsTheSeabedByUtmEasting) {
  v1::SceneDescription scene = scene_test::SceneOfRaster("plane.tif", scene_test::UtmPlane(60, -30.0, 0.0, 0.0));
  v1::MaterialMap* map = scene.mutable_terrain()->mutable_material_map();
  map->mutable_file()->set_name("materials.asc");
  map->mutable_file()->set_content("ncols 2\nnrows 2\nxllcorner 690000\nyllcorner 4796700\ncellsize 150\n0 1\n0 1\n");
  map->add_materials("sand");
  map->add_materials("rock");
  const std::shared_ptr<const Scene> built = BuildScene(scene);
  ASSERT_EQ(built->meshes().size(), 2u);
  const CrsToWgs84 utm("EPSG:32631");
  ASSERT_TRUE(built->georeferenced());
  const LocalTangentFrame frame(built->info().geo_origin());
  for (const SceneMesh& mesh : built->meshes()) {
    ASSERT_TRUE(mesh.material == "sand" || mesh.material == "rock") << mesh.material;
    EXPECT_GT(mesh.mesh_W.triangles.size(), 1000u);
    for (const auto& triangle : mesh.mesh_W.triangles) {
      Eigen::Vector3d c = Eigen::Vector3d::Zero();
      for (uint32_t v : triangle) c += mesh.mesh_W.vertices_m[v].cast<double>() / 3.0;
      frame.GeodeticFromNed(std::span<Eigen::Vector3d>(&c, 1));
      utm.Invert(std::span<Eigen::Vector3d>(&c, 1));
      if (mesh.material == "sand") {
        ASSERT_LT(c.x(), 690150.0 + 1e-3);
      } else {
        ASSERT_GE(c.x(), 690150.0 - 1e-3);
      }
    }
  }
}

}  // namespace
}  // namespace bathyray
