#include "dynamics_client/products/run_products.h"

#include <gdal_priv.h>
#include <ogr_spatialref.h>

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <fstream>
#include <vector>

#include "dynamics_client/mission/mission_runner.h"
#include "dynamics_client/products/geotiff_file.h"
#include "dynamics_client/products/grid_frame.h"
#include "dynamics_client/products/mean_grid.h"
#include "dynamics_client/products/side_scan_mosaic.h"
#include "dynamics_client/sensors/default_specs.h"
#include "proto/frames.h"
#include "proto/proto_conversions.h"
#include "tests/render_server/scene/synthetic_raster.h"

namespace bathyray {
namespace {

const std::string kSource = BATHYRAY_SOURCE_DIR;

TEST(SideScanMosaicTest, FirstReturnIsWhereTheLevelRisesHalfwayToThePeak) {
  std::vector<float> levels(1000, 60.0f);
  for (size_t k = 400; k < levels.size(); ++k) levels[k] = 120.0f - 0.01f * static_cast<float>(k - 400);
  const std::optional<double> range_m = FirstReturnRange(levels, 0.05);
  ASSERT_TRUE(range_m.has_value());
  EXPECT_DOUBLE_EQ(*range_m, 400 * 0.05);
  // No bottom: flat water column, nothing rises 6 dB.
  EXPECT_FALSE(FirstReturnRange(std::vector<float>(1000, 60.0f), 0.05).has_value());
}

TEST(SideScanMosaicTest, SamplesLandAtGroundRangeAlongTheAcousticAxisOnAFlatSeabed) {
  // Starboard transducer at 10 m depth heading north, looking east 15 deg down; the
  // seabed 20 m below it (first return at slant range 20 m).
  v1::SideScanResult ping;
  ping.set_sample_spacing_m(0.05);
  for (int k = 0; k < 1000; ++k) ping.add_starboard(k < 400 ? 60.0f : 120.0f);
  *ping.mutable_starboard_pose_ned() =
      MakePoseProto({5.0, 0.0, 10.0}, RollPitchYaw{0.0, -0.26, std::numbers::pi / 2});
  std::vector<Eigen::Vector3d> points_W;
  std::vector<float> levels_db;
  AppendMosaicSamples(ping, &points_W, &levels_db);
  ASSERT_EQ(points_W.size(), 600u);  // samples 400 .. 999; the port channel is empty
  for (size_t i = 0; i < points_W.size(); ++i) {
    const double r = (400.5 + static_cast<double>(i)) * 0.05;
    EXPECT_NEAR(points_W[i].x(), 5.0, 1e-9);
    EXPECT_NEAR(points_W[i].y(), std::sqrt(r * r - 20.0 * 20.0), 1e-9);
    EXPECT_NEAR(points_W[i].z(), 30.0, 1e-9);
    EXPECT_EQ(levels_db[i], 120.0f);
  }
}

TEST(MeanGridTest, CellsAverageTheirSamplesOnWholeCellEdges) {
  const MeanGrid grid = GridMeans({{0.2, 0.2, 1.0f}, {0.7, 0.9, 3.0f}, {2.5, -0.5, 5.0f}}, 1.0, "cell", 100);
  EXPECT_EQ(grid.x_min, 0.0);
  EXPECT_EQ(grid.y_max, 1.0);
  ASSERT_EQ(grid.cols, 3);
  ASSERT_EQ(grid.rows, 2);
  EXPECT_EQ(grid.values[0], 2.0f);  // (0.2, 0.2) and (0.7, 0.9)
  EXPECT_EQ(grid.values[1], MeanGrid::kNoData);
  EXPECT_EQ(grid.values[5], 5.0f);
  EXPECT_EQ(grid.filled_cells(), 2u);
  EXPECT_THROW(GridMeans({{0, 0, 1.0f}, {1000, 1000, 1.0f}}, 0.01, "--mosaic-cell-m", 1000), std::invalid_argument);
  EXPECT_THROW(GridMeans({{0, 0, 1.0f}}, 0.0, "--mosaic-cell-m", 1000), std::invalid_argument);
}

TEST(GridFrameTest, AGeographicSceneIsGriddedInTheUtmZoneOfItsOrigin) {
  EXPECT_EQ(UtmZoneEpsg(43.3, 5.35), 32631);
  EXPECT_EQ(UtmZoneEpsg(-33.9, 151.2), 32756);
  const GridFrame frame("EPSG:4326", 43.3, 5.35);
  EXPECT_EQ(frame.crs_name(), "EPSG:32631");
  // The origin of W is (43.3 N, 5.35 E) on the ellipsoid: PROJ puts it at
  // (690 213.8 E, 4 796 941.9 N) in UTM 31N (cs2cs EPSG:4326 EPSG:32631).
  std::vector<Eigen::Vector3d> p = {{0.0, 0.0, 30.0}};
  frame.GridFromNed(p);
  const CrsToWgs84 utm("EPSG:32631");
  std::vector<Eigen::Vector3d> q = {{43.3, 5.35, -30.0}};
  utm.Invert(q);
  EXPECT_NEAR(p[0].x(), q[0].x(), 1e-6);
  EXPECT_NEAR(p[0].y(), q[0].y(), 1e-6);
  EXPECT_NEAR(p[0].z(), -30.0, 1e-6);
  // Local metres: x east, y north, height -z.
  std::vector<Eigen::Vector3d> local = {{10.0, 20.0, 30.0}};
  GridFrame().GridFromNed(local);
  EXPECT_EQ(local[0], Eigen::Vector3d(20.0, 10.0, -30.0));
}

struct Raster {
  std::array<double, 6> geotransform{};
  std::string wkt;
  int cols = 0, rows = 0;
  double nodata = 0.0;
  std::vector<float> values;
  std::string description, unit;
};

Raster ReadRaster(const std::string& path) {
  GDALAllRegister();
  GDALDataset* dataset = GDALDataset::Open(path.c_str(), GDAL_OF_RASTER);
  EXPECT_NE(dataset, nullptr) << path;
  Raster r;
  if (dataset == nullptr) return r;
  dataset->GetGeoTransform(r.geotransform.data());
  if (const OGRSpatialReference* srs = dataset->GetSpatialRef()) {
    const char* code = srs->GetAuthorityCode(nullptr);
    r.wkt = code != nullptr ? code : "";
  }
  r.cols = dataset->GetRasterXSize();
  r.rows = dataset->GetRasterYSize();
  GDALRasterBand* band = dataset->GetRasterBand(1);
  r.nodata = band->GetNoDataValue();
  r.description = band->GetDescription();
  r.unit = band->GetUnitType();
  r.values.resize(static_cast<size_t>(r.cols) * r.rows);
  EXPECT_EQ(band->RasterIO(GF_Read, 0, 0, r.cols, r.rows, r.values.data(), r.cols, r.rows, GDT_Float32, 0, 0,
                           nullptr),
            CE_None);
  GDALClose(dataset);
  return r;
}

TEST(GeoTiffFileTest, RoundTripsThroughGdalWithItsCrsGeotransformAndNodata) {
  MeanGrid grid;
  grid.x_min = 690000.0;
  grid.y_max = 4797000.0;
  grid.cell_m = 0.5;
  grid.cols = 3;
  grid.rows = 2;
  grid.values = {1.0f, 2.0f, MeanGrid::kNoData, -4.5f, 5.0f, 6.25f};
  const GridFrame frame("EPSG:32631", 43.3, 5.35);
  const std::string path = ::testing::TempDir() + "products_round_trip.tif";
  WriteGeoTiff(path, grid, frame.crs_wkt(), {"elevation", "metre"});
  const Raster r = ReadRaster(path);
  EXPECT_EQ(r.wkt, "32631");
  EXPECT_EQ(r.geotransform, (std::array<double, 6>{690000.0, 0.5, 0.0, 4797000.0, 0.0, -0.5}));
  EXPECT_EQ(r.cols, 3);
  EXPECT_EQ(r.rows, 2);
  EXPECT_EQ(r.values, grid.values);
  EXPECT_EQ(r.nodata, MeanGrid::kNoData);
  EXPECT_EQ(r.description, "elevation");
  EXPECT_EQ(r.unit, "metre");
}

// URIS surging north for 20 s at 5 m depth over a UTM plane sloping up to the east, with
// a multibeam and a side-scan: the bathymetry is the raster's own surface.
TEST(RunProductsTest, MultibeamBathymetryOfAUtmRunIsTheRastersSurfaceAndTheMosaicCoversTheSwath) {
  const scene_test::RasterSpec plane = scene_test::UtmPlane(80, -30.0, 0.02, 0.0);
  const v1::SceneDescription scene = scene_test::SceneOfRaster("plane.tif", plane);
  const std::string raster_bytes = scene.terrain().file().content();
  RunSetup setup = MakeOpenLoopRun(kSource + "/dynamics_client/vehicles/uris.yaml", 20.0,
                                   {{"motor0", 1000}, {"motor1", 1000}}, kSource + "/terrains/flat_30m.asc");
  setup.scene = scene;
  setup.vehicles[0].initial_pose_ned = MakePoseProto({-40.0, 0.0, 5.0}, RollPitchYaw{});
  setup.vehicles[0].sensors.clear();
  v1::SensorConfig multibeam;
  multibeam.set_name("mbes");
  multibeam.set_rate_hz(2.0);
  *multibeam.mutable_multibeam() = DefaultMultibeamSpec();
  setup.vehicles[0].sensors.push_back(multibeam);
  v1::SensorConfig side_scan;
  side_scan.set_name("sss");
  side_scan.set_rate_hz(2.0);
  *side_scan.mutable_side_scan() = DefaultSideScanSpec();
  setup.vehicles[0].sensors.push_back(side_scan);

  const std::string run = ::testing::TempDir() + "products_run";
  std::filesystem::remove_all(run);
  auto connection = RenderConnection::Open("");
  const RunSummary summary = RunMission(setup, *connection, run);
  ASSERT_EQ(summary.frames_failed, 0u);
  WriteRunJson(setup, summary, run + "/run.json");

  ProductsOptions options;
  options.run_dir = run;
  const ProductsReport report = MakeRunProducts(options);
  EXPECT_EQ(report.crs_name, "EPSG:32631");
  ASSERT_EQ(report.products.size(), 2u);
  EXPECT_EQ(report.products[0].file, "mbes_bathymetry.tif");
  EXPECT_EQ(report.products[1].file, "sss_mosaic.tif");
  EXPECT_EQ(report.products[0].frames, 41u);
  EXPECT_EQ(report.products[1].frames, 41u);

  // Every filled 1 m cell's mean elevation is GDAL's value of the raster at the cell's
  // centre: the plane's slope (0.02) spreads a cell by +-1 cm, the detections by a few
  // centimetres more.
  const Raster bathy = ReadRaster(run + "/products/mbes_bathymetry.tif");
  EXPECT_EQ(bathy.wkt, "32631");
  EXPECT_EQ(bathy.geotransform[1], 1.0);
  size_t checked = 0;
  double worst_m = 0.0;
  for (int row = 0; row < bathy.rows; ++row) {
    for (int col = 0; col < bathy.cols; ++col) {
      const float value = bathy.values[static_cast<size_t>(row) * bathy.cols + col];
      if (value == MeanGrid::kNoData) continue;
      const double x = bathy.geotransform[0] + (col + 0.5) * bathy.geotransform[1];
      const double y = bathy.geotransform[3] + (row + 0.5) * bathy.geotransform[5];
      worst_m = std::max(worst_m, std::abs(value - scene_test::GdalValueAt(raster_bytes, x, y)));
      ++checked;
    }
  }
  EXPECT_GT(checked, 500u);
  EXPECT_LT(worst_m, 0.1) << "over " << checked << " cells";

  // The mosaic spans the swath across the track: the plane is 25 m below at the start
  // and the side-scan reaches further out on both sides than the multibeam.
  const Raster mosaic = ReadRaster(run + "/products/sss_mosaic.tif");
  EXPECT_EQ(mosaic.wkt, "32631");
  EXPECT_EQ(mosaic.geotransform[1], 0.25);
  EXPECT_GT(mosaic.cols * mosaic.geotransform[1], bathy.cols * bathy.geotransform[1]);
  EXPECT_GT(report.products[1].filled_cells, 10000u);

  std::ifstream json(run + "/products/products.json");
  EXPECT_TRUE(json.good());
}

TEST(RunProductsTest, AFolderWithoutRunJsonIsRefusedNamingIt) {
  ProductsOptions options;
  options.run_dir = ::testing::TempDir() + "no_such_run";
  std::filesystem::create_directories(options.run_dir);
  try {
    MakeRunProducts(options);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("run.json"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace bathyray
