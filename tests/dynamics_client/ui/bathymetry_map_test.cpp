// The console map's bathymetry: the service's raster (render_server/scene/seabed_map.h)
// as the client receives it (dynamics_client/ui/bathymetry_map.h): a flat seabed at
// depth d reads d in every cell; a plane reads its exact value at every cell centre; the
// shallowest surface wins over objects; uncovered cells are NaN.
#include "dynamics_client/ui/bathymetry_map.h"

#include <gtest/gtest.h>

#include <cmath>

#include <opencv2/imgcodecs.hpp>

#include "render_server/scene/seabed_map.h"

namespace bathyray {
namespace {

// A rectangle [n0, n1] x [e0, e1] as two triangles with depth z(n, e).
SceneMesh Quad(uint32_t id, double n0, double n1, double e0, double e1,
               const std::function<double(double, double)>& z) {
  SceneMesh mesh;
  mesh.object_id = id;
  auto& v = mesh.mesh_W.vertices_m;
  for (auto [n, e] : {std::pair{n0, e0}, {n1, e0}, {n1, e1}, {n0, e1}}) {
    v.emplace_back(static_cast<float>(n), static_cast<float>(e), static_cast<float>(z(n, e)));
  }
  mesh.mesh_W.triangles = {{0, 1, 2}, {0, 2, 3}};
  return mesh;
}

// The map through the service's message, as the console gets it.
BathymetryMap Raster(const std::vector<SceneMesh>& meshes, int max_cells_per_side) {
  return BathymetryMapFromProto(SeabedMapProto(RasteriseSeabed(meshes, max_cells_per_side)));
}

TEST(BathymetryMapTest, FlatSeabedReadsItsDepthEverywhere) {
  const BathymetryMap map =
      Raster({Quad(0, -50, 50, 0, 200, [](double, double) { return 25.0; })}, 100);
  EXPECT_EQ(map.cols, 100);
  EXPECT_EQ(map.rows, 50);
  EXPECT_DOUBLE_EQ(map.cell_m, 2.0);
  EXPECT_DOUBLE_EQ(map.north_min_m, -50);
  EXPECT_DOUBLE_EQ(map.east_max_m, 200);
  for (float d : map.depth_m) ASSERT_FLOAT_EQ(d, 25.0f);
  EXPECT_DOUBLE_EQ(map.depth_min_m, 25.0);
  EXPECT_DOUBLE_EQ(map.depth_max_m, 25.0);
  EXPECT_FLOAT_EQ(static_cast<float>(map.DepthAt(0.0, 100.0)), 25.0f);
  EXPECT_TRUE(std::isnan(map.DepthAt(60.0, 100.0)));  // outside
}

TEST(BathymetryMapTest, PlaneIsExactAtCellCentres) {
  const auto plane = [](double n, double e) { return 30.0 + 0.1 * n - 0.05 * e; };
  const BathymetryMap map = Raster({Quad(0, 0, 100, 0, 100, plane)}, 64);
  for (int i = 0; i < map.rows; ++i) {
    for (int j = 0; j < map.cols; ++j) {
      const double n = map.north_min_m + (i + 0.5) * map.cell_m;
      const double e = map.east_min_m + (j + 0.5) * map.cell_m;
      ASSERT_NEAR(map.depth_m[static_cast<size_t>(i * map.cols + j)], plane(n, e), 1e-4) << i << "," << j;
    }
  }
  EXPECT_NEAR(map.depth_min_m, plane(0.5 * map.cell_m, 100 - 0.5 * map.cell_m), 1e-4);
  EXPECT_NEAR(map.depth_max_m, plane(100 - 0.5 * map.cell_m, 0.5 * map.cell_m), 1e-4);
}

TEST(BathymetryMapTest, ShallowestSurfaceWinsAndGapsAreNan) {
  // Seabed covers only the southern half; a box top at 18 m sits on it.
  const BathymetryMap map = Raster(
      {Quad(0, 0, 50, 0, 100, [](double, double) { return 20.0; }),
       Quad(1, 10, 20, 10, 20, [](double, double) { return 18.0; })},
      50);
  // The extent is the seabed's (object 0): 50 x 100 m at 2 m cells.
  EXPECT_EQ(map.rows, 25);
  EXPECT_FLOAT_EQ(static_cast<float>(map.DepthAt(15.0, 15.0)), 18.0f);
  EXPECT_FLOAT_EQ(static_cast<float>(map.DepthAt(30.0, 15.0)), 20.0f);
  const BathymetryMap holed = Raster(
      {Quad(0, 0, 50, 0, 40, [](double, double) { return 20.0; }),
       Quad(0, 0, 50, 60, 100, [](double, double) { return 22.0; })},
      50);
  EXPECT_TRUE(std::isnan(holed.DepthAt(25.0, 50.0)));
  EXPECT_FLOAT_EQ(static_cast<float>(holed.DepthAt(25.0, 70.0)), 22.0f);
  // The image: north up, transparent where there is no seabed.
  const std::vector<uint8_t> png = BathymetryPng(holed);
  const cv::Mat image = cv::imdecode(png, cv::IMREAD_UNCHANGED);
  ASSERT_EQ(image.type(), CV_8UC4);
  EXPECT_EQ(image.rows, holed.rows);
  EXPECT_EQ(image.at<cv::Vec4b>(0, holed.cols / 2)[3], 0);
  EXPECT_EQ(image.at<cv::Vec4b>(0, 2)[3], 255);
  // Deeper is darker: the 22 m half against the 20 m half (both flat, same shade).
  EXPECT_LT(image.at<cv::Vec4b>(5, holed.cols - 3)[1], image.at<cv::Vec4b>(5, 2)[1]);
}

TEST(BathymetryMapTest, BadInputThrows) {
  EXPECT_THROW(Raster({}, 64), std::invalid_argument);
  EXPECT_THROW(Raster({Quad(1, 0, 1, 0, 1, [](double, double) { return 1.0; })}, 64),
               std::invalid_argument);  // objects only
  EXPECT_THROW(Raster({Quad(0, 0, 1, 0, 1, [](double, double) { return 1.0; })}, 1),
               std::invalid_argument);
  v1::SeabedMap short_map;
  short_map.set_rows(2);
  short_map.set_cols(2);
  short_map.add_depth_m(1.0f);
  EXPECT_THROW(BathymetryMapFromProto(short_map), std::invalid_argument);  // 4 cells, 1 depth
}

}  // namespace
}  // namespace bathyray
