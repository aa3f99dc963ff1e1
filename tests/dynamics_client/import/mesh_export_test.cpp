// Writing imported geometry: a topography mesh sampled into a grid (checked against the
// plane it lies on), the grid and meshes read back by the scene loaders.
#include "dynamics_client/import/mesh_export.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "dynamics_client/import/assimp_reader.h"
#include "render_server/scene/esri_ascii_grid.h"
#include "render_server/scene/object_mesh.h"
#include "tests/dynamics_client/import/import_test_files.h"

namespace bathyray {
namespace {

// z = 2 + 0.1 x - 0.05 y over [0, 10] x [0, 6], two triangles, plus a raised square
// [4, 6] x [2, 4] at z = -1 (above the plane: the highest surface wins there).
TriangleMesh Slope() {
  TriangleMesh m;
  auto z = [](double x, double y) { return static_cast<float>(2.0 + 0.1 * x - 0.05 * y); };
  m.vertices_m = {{0, 0, z(0, 0)}, {10, 0, z(10, 0)}, {10, 6, z(10, 6)}, {0, 6, z(0, 6)},
                  {4, 2, -1}, {6, 2, -1}, {6, 4, -1}, {4, 4, -1}};
  m.triangles = {{0, 2, 1}, {0, 3, 2}, {4, 6, 5}, {4, 7, 6}};
  return m;
}

TEST(MeshExportTest, RasterisedSlopeMatchesThePlaneAndTheBlockOnIt) {
  const ElevationGrid g = RasteriseTopography(Slope(), 0.5, 100);
  ASSERT_EQ(g.rows, 20);
  ASSERT_EQ(g.cols, 12);
  for (int r = 0; r < g.rows; ++r) {
    for (int c = 0; c < g.cols; ++c) {
      const double n = g.north_of_row0_m - r * g.cell_size_m;
      const double e = g.east_of_col0_m + c * g.cell_size_m;
      const bool block = n > 4 && n < 6 && e > 2 && e < 4;
      const double expected = block ? 1.0 : -(2.0 + 0.1 * n - 0.05 * e);
      ASSERT_NEAR(g.elevation_m[static_cast<size_t>(r * g.cols + c)], expected, 1e-5) << n << ", " << e;
    }
  }
  // Read back by the terrain loader, the grid is the same.
  const ElevationGrid back = ParseEsriAsciiGrid(EsriAsciiText(g), "slope.asc");
  EXPECT_EQ(back.rows, g.rows);
  EXPECT_EQ(back.cols, g.cols);
  EXPECT_DOUBLE_EQ(back.north_of_row0_m, g.north_of_row0_m);
  EXPECT_DOUBLE_EQ(back.east_of_col0_m, g.east_of_col0_m);
  EXPECT_EQ(back.elevation_m, g.elevation_m);
}

TEST(MeshExportTest, UncoveredCellsHaveNoDataAndTooFineGridsAreRefused) {
  TriangleMesh m = Slope();
  m.triangles.erase(m.triangles.begin());  // half the plane gone
  const ElevationGrid g = RasteriseTopography(m, 0.5, 100);
  int nodata = 0;
  for (float v : g.elevation_m) nodata += std::isnan(v) ? 1 : 0;
  EXPECT_GT(nodata, 0);
  const ElevationGrid back = ParseEsriAsciiGrid(EsriAsciiText(g), "half.asc");
  int back_nodata = 0;
  for (float v : back.elevation_m) back_nodata += std::isnan(v) ? 1 : 0;
  EXPECT_EQ(back_nodata, nodata);
  EXPECT_THROW((void)RasteriseTopography(Slope(), 0.001, 1000), std::runtime_error);
  EXPECT_THROW((void)RasteriseTopography(Slope(), 0.0, 1000), std::runtime_error);
}

TEST(MeshExportTest, ObjAndMs3dRoundTrips) {
  const TriangleMesh box = ReadAssimpTriangles(import_test::Ms3dBox(1.5f, 0.5f, 0.25f), "box.ms3d");
  EXPECT_EQ(box.triangles.size(), 12u);
  const Eigen::AlignedBox3d b = Bounds(box);
  EXPECT_TRUE(b.max().isApprox(Eigen::Vector3d(1.5, 0.5, 0.25)));
  const TriangleMesh back = ParseObjectMesh(ObjText(box, "a box\nin two lines"), "box.obj");
  EXPECT_EQ(back.triangles.size(), box.triangles.size());
  EXPECT_TRUE(Bounds(back).isApprox(b));
  EXPECT_THROW((void)ReadAssimpTriangles("MS3D000000 broken", "broken.ms3d"), std::runtime_error);
}

}  // namespace
}  // namespace bathyray
