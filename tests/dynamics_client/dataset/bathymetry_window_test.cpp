#include "dynamics_client/dataset/bathymetry_window.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <span>
#include <sstream>

#include "dynamics_client/dataset/dataset_runner.h"
#include "dynamics_client/dataset/xtf_reader.h"
#include "proto/geodesy.h"
#include "tests/render_server/scene/synthetic_raster.h"

namespace bathyray {
namespace {

namespace fs = std::filesystem;

// 1 km x 1 km of 5 m cells in UTM 31N, centred on (690500 E, 4796500 N): a plane at
// -30 m there rising 0.02 per metre east and 0.01 per metre south.
constexpr double kXc = 690500.0, kYc = 4796500.0;
double PlaneElevationM(double x, double y) { return -30.0 + 0.02 * (x - kXc) + 0.01 * (kYc - y); }

std::string WriteRasterFile(const std::string& name, scene_test::RasterSpec spec) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path, std::ios::binary) << scene_test::WriteRaster(spec);
  return path;
}

std::string UtmPlaneFile() { return WriteRasterFile("window_plane.tif", scene_test::UtmPlane(200, -30.0, 0.02, 0.01)); }

v1::TerrainGenerator Window(double size_m, double cell_m) {
  v1::TerrainGenerator terrain;
  terrain.set_size_m(size_m);
  terrain.set_cell_size_m(cell_m);
  return terrain;
}

TEST(BathymetryWindowTest, EveryNodeIsTheRastersElevationWhereTheTangentFrameAtTheCentrePutsIt) {
  BathymetryWindowDraw draw;
  const SeabedGrid grid = LoadBathymetryWindow(UtmPlaneFile(), "terrain.bathymetry_files[0]", Window(60, 1), 7, &draw);
  ASSERT_TRUE(draw.geo_origin.has_value());
  EXPECT_EQ(draw.crs_name, "EPSG:32631");
  ASSERT_EQ(grid.rows, 61);
  ASSERT_EQ(grid.cols, 61);
  EXPECT_EQ(grid.x0_m, -30.0);
  EXPECT_EQ(grid.y0_m, -30.0);
  // The centre's UTM coordinates are the geographic origin's (PROJ, independently).
  const CrsToWgs84 utm("EPSG:32631");
  Eigen::Vector3d centre(draw.centre_x, draw.centre_y, 0.0);
  utm.Apply(std::span<Eigen::Vector3d>(&centre, 1));
  EXPECT_NEAR(centre.x(), draw.geo_origin->lat_deg(), 1e-12);
  EXPECT_NEAR(centre.y(), draw.geo_origin->lon_deg(), 1e-12);
  // Node depths: the plane at each node's UTM position (NED -> WGS 84 -> UTM), below the
  // tangent plane's height there (< 0.2 mm over 42 m); the raster stores floats and the
  // grid 0.1 mm steps.
  const LocalTangentFrame frame(*draw.geo_origin);
  double worst_m = 0.0;
  for (int i = 0; i < grid.rows; ++i) {
    for (int j = 0; j < grid.cols; ++j) {
      Eigen::Vector3d p(grid.x0_m + i * grid.cell_size_m, grid.y0_m + j * grid.cell_size_m, 0.0);
      frame.GeodeticFromNed(std::span<Eigen::Vector3d>(&p, 1));
      const double height_m = p.z();
      EXPECT_LT(std::abs(height_m), 2e-4);
      utm.Invert(std::span<Eigen::Vector3d>(&p, 1));
      worst_m = std::max(worst_m, std::abs(grid.Depth(i, j) - (height_m - PlaneElevationM(p.x(), p.y()))));
    }
  }
  EXPECT_LT(worst_m, 2e-4);
  // The centre node is the plane's depth at the drawn centre.
  EXPECT_NEAR(grid.Depth(30, 30), -PlaneElevationM(draw.centre_x, draw.centre_y), 2e-4);
  // UTM's grid north is 1.6 deg west of true north here: the depth gradient in NED is
  // the plane's (0.02 east, -0.01 north of grid) turned by it, not the raster's axes.
  const double d_north = (grid.Depth(60, 30) - grid.Depth(0, 30)) / 60.0;
  const double d_east = (grid.Depth(30, 60) - grid.Depth(30, 0)) / 60.0;
  EXPECT_NEAR(std::hypot(d_north, d_east), std::hypot(0.02, 0.01), 1e-4);
  EXPECT_GT(std::abs(std::atan2(-d_east, d_north) - std::atan2(0.02, -0.01)), 0.01);
}

TEST(BathymetryWindowTest, TheSameSeedDrawsTheSameWindowAndAnotherSeedAnother) {
  const std::string path = UtmPlaneFile();
  BathymetryWindowDraw a, b, c;
  const SeabedGrid ga = LoadBathymetryWindow(path, "f", Window(60, 1), 7, &a);
  const SeabedGrid gb = LoadBathymetryWindow(path, "f", Window(60, 1), 7, &b);
  const SeabedGrid gc = LoadBathymetryWindow(path, "f", Window(60, 1), 8, &c);
  EXPECT_EQ(ga.depth_m, gb.depth_m);
  EXPECT_EQ(a.centre_x, b.centre_x);
  EXPECT_NE(a.centre_x, c.centre_x);
  EXPECT_NE(ga.depth_m, gc.depth_m);
}

TEST(BathymetryWindowTest, AWindowLargerThanTheRasterOrOverHolesIsRefusedNamingTheField) {
  BathymetryWindowDraw draw;
  try {
    LoadBathymetryWindow(UtmPlaneFile(), "terrain.bathymetry_files[0]", Window(2000, 10), 7, &draw);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("terrain.bathymetry_files[0]"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("terrain.size_m"), std::string::npos) << e.what();
  }
  scene_test::RasterSpec holes = scene_test::UtmPlane(40, -30.0, 0.0, 0.0);
  holes.value = [](int r, int c) { return (r + c) % 7 == 0 ? scene_test::kNoData : -30.0f; };
  EXPECT_THROW(LoadBathymetryWindow(WriteRasterFile("window_holes.tif", holes), "f", Window(20, 1), 7, &draw),
               std::runtime_error);
}

TEST(BathymetryWindowTest, ARasterWithoutACrsIsReadInItsOwnMetresWithNoGeographicOrigin) {
  scene_test::RasterSpec local = scene_test::UtmPlane(200, -30.0, 0.02, 0.01);
  local.crs = "";
  BathymetryWindowDraw draw;
  const SeabedGrid grid = LoadBathymetryWindow(WriteRasterFile("window_local.tif", local), "f", Window(60, 1), 7, &draw);
  EXPECT_FALSE(draw.geo_origin.has_value());
  EXPECT_EQ(draw.crs_name, "");
  for (int i = 0; i < grid.rows; i += 10) {
    for (int j = 0; j < grid.cols; j += 10) {
      // x east = centre + east, y north = centre + north.
      EXPECT_NEAR(grid.Depth(i, j),
                  -PlaneElevationM(draw.centre_x + grid.y0_m + j, draw.centre_y + grid.x0_m + i), 2e-4);
    }
  }
}

// The tiny dataset over a window of the UTM plane: its XTF gives lat/lon (NavUnits 3)
// of every ping's sensor position through the sample's frame.
TEST(BathymetryWindowTest, ADatasetOverAGeoreferencedRasterWritesXtfInLatLon) {
  const std::string raster = UtmPlaneFile();
  std::ifstream tiny(std::string(BATHYRAY_SOURCE_DIR) + "/dynamics_client/datasets/tiny.yaml");
  std::stringstream text;
  text << tiny.rdbuf();
  std::string config = text.str();
  const std::string key = "  materials:\n";
  ASSERT_NE(config.find(key), std::string::npos);
  config.insert(config.find(key), "  bathymetry_files: [" + raster + "]\n");
  config.replace(config.find("samples: 3"), 10, "samples: 1");
  const std::string config_path = ::testing::TempDir() + "window_dataset.yaml";
  std::ofstream(config_path) << config;
  const std::string out = ::testing::TempDir() + "window_dataset";
  fs::remove_all(out);
  DatasetOptions options;
  options.config_path = config_path;
  options.out_dir = out;
  const DatasetSummary summary = RunDataset(options);
  ASSERT_EQ(summary.samples_done, 1u) << summary.first_error;

  std::ifstream world_file(out + "/samples/000000/world.json");
  const nlohmann::json world = nlohmann::json::parse(world_file);
  ASSERT_TRUE(world["terrain"].contains("window")) << world["terrain"].dump();
  v1::GeoPoint origin;
  origin.set_lat_deg(world["terrain"]["window"]["geo_origin"]["lat_deg"].get<double>());
  origin.set_lon_deg(world["terrain"]["window"]["geo_origin"]["lon_deg"].get<double>());
  const LocalTangentFrame frame(origin);

  const std::string dir = out + "/samples/000000/sensors/";
  const XtfFile xtf = ReadXtf(dir + "sidescan.xtf");
  EXPECT_EQ(xtf.info.nav_units, XtfNavUnits::kLatLonDegrees);
  std::ifstream sidecar_file(dir + "sidescan.json");
  const nlohmann::json sidecar = nlohmann::json::parse(sidecar_file);
  ASSERT_EQ(xtf.pings.size(), sidecar["pings"].size());
  ASSERT_GT(xtf.pings.size(), 0u);
  for (size_t p = 0; p < xtf.pings.size(); ++p) {
    const auto& position = sidecar["pings"][p]["vehicle_pose_ned"]["position_m"];
    Eigen::Vector3d q(position[0].get<double>(), position[1].get<double>(), position[2].get<double>());
    frame.GeodeticFromNed(std::span<Eigen::Vector3d>(&q, 1));
    EXPECT_EQ(xtf.pings[p].sensor_y, q.x()) << "ping " << p;
    EXPECT_EQ(xtf.pings[p].sensor_x, q.y()) << "ping " << p;
  }
}

}  // namespace
}  // namespace bathyray
