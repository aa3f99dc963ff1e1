// SeabedGrid: interpolation on the server's triangles, the exact extrema over a rectangle
// and along a segment, and the ESRI grid text.
#include "dynamics_client/dataset/seabed_grid.h"

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "proto/random.h"
#include "render_server/scene/esri_ascii_grid.h"

namespace bathyray {
namespace {

// A rough 21 x 31 grid of random depths (the worst case for interpolation).
SeabedGrid RandomGrid(uint64_t seed) {
  SeabedGrid grid;
  grid.rows = 21;
  grid.cols = 31;
  grid.cell_size_m = 0.5;
  grid.x0_m = -5.0;
  grid.y0_m = -7.5;
  SplitMix64 random(seed);
  for (int n = 0; n < grid.rows * grid.cols; ++n) grid.depth_m.push_back(20.0 + random.NextUniform());
  grid.material_code.assign(grid.depth_m.size(), 0);
  grid.materials = {"sand"};
  grid.Quantise();
  return grid;
}

TEST(SeabedGridTest, DepthAtIsLinearOnTheSouthWestNorthEastSplitTriangles) {
  const SeabedGrid grid = RandomGrid(1);
  const double h = grid.cell_size_m;
  for (int i = 0; i + 1 < grid.rows; i += 3) {
    for (int j = 0; j + 1 < grid.cols; j += 4) {
      const double x = grid.x0_m + i * h, y = grid.y0_m + j * h;
      EXPECT_DOUBLE_EQ(grid.DepthAt(x, y), grid.Depth(i, j));
      // The SW-NE diagonal is a triangle edge: its midpoint is the mean of SW and NE;
      // the NW-SE one is not (the quad's other diagonal).
      EXPECT_NEAR(grid.DepthAt(x + 0.5 * h, y + 0.5 * h), 0.5 * (grid.Depth(i, j) + grid.Depth(i + 1, j + 1)), 1e-12);
      // Inside the NW triangle (north of the diagonal): the plane through SW, NW, NE.
      const double u = 0.7, v = 0.2;
      const double expected = grid.Depth(i, j) + u * (grid.Depth(i + 1, j) - grid.Depth(i, j)) +
                              v * (grid.Depth(i + 1, j + 1) - grid.Depth(i + 1, j));
      EXPECT_NEAR(grid.DepthAt(x + u * h, y + v * h), expected, 1e-12);
      // And the SE triangle: through SW, SE, NE.
      const double expected_se = grid.Depth(i, j) + u * (grid.Depth(i, j + 1) - grid.Depth(i, j)) +
                                 v * (grid.Depth(i + 1, j + 1) - grid.Depth(i, j + 1));
      EXPECT_NEAR(grid.DepthAt(x + v * h, y + u * h), expected_se, 1e-12);
    }
  }
  // Outside: the nearest edge point.
  EXPECT_DOUBLE_EQ(grid.DepthAt(-100.0, -100.0), grid.Depth(0, 0));
  EXPECT_DOUBLE_EQ(grid.DepthAt(grid.x_max_m() + 3.0, grid.y0_m + 2.25), grid.DepthAt(grid.x_max_m(), grid.y0_m + 2.25));
}

TEST(SeabedGridTest, ExtremaAreExactAgainstDenseSampling) {
  SplitMix64 random(7);
  for (uint64_t seed = 1; seed <= 5; ++seed) {
    const SeabedGrid grid = RandomGrid(seed);
    for (int k = 0; k < 40; ++k) {
      const double xa = grid.x0_m - 1.0 + 12.0 * random.NextUniform(), xb = xa + 3.0 * random.NextUniform();
      const double ya = grid.y0_m - 1.0 + 17.0 * random.NextUniform(), yb = ya + 3.0 * random.NextUniform();
      double dense_max = -INFINITY;
      for (int a = 0; a <= 300; ++a) {
        for (int b = 0; b <= 300; ++b) dense_max = std::max(dense_max, grid.DepthAt(xa + (xb - xa) * a / 300.0, ya + (yb - ya) * b / 300.0));
      }
      const double exact_max = grid.MaxDepthInRect(xa, xb, ya, yb);
      EXPECT_GE(exact_max, dense_max - 1e-12);
      // A piecewise-linear surface of slope <= 2 m/m here: dense sampling misses by < 2 * step.
      EXPECT_LE(exact_max, dense_max + 2.0 * std::hypot(xb - xa, yb - ya) / 300.0 + 1e-12);

      double dense_min = INFINITY;
      for (int a = 0; a <= 20000; ++a) {
        dense_min = std::min(dense_min, grid.DepthAt(xa + (xb - xa) * a / 20000.0, ya + (yb - ya) * a / 20000.0));
      }
      const double exact_min = grid.MinDepthAlongSegment(xa, ya, xb, yb);
      EXPECT_LE(exact_min, dense_min + 1e-12);
      EXPECT_GE(exact_min, dense_min - 2.0 * std::hypot(xb - xa, yb - ya) / 20000.0 - 1e-12);
    }
  }
}

TEST(SeabedGridTest, EsriTextRoundTripsThroughTheServerReader) {
  SeabedGrid grid = RandomGrid(3);
  grid.depth_m[0] = 0.0;  // written as 0.0000, never -0.0000
  grid.material_code[5] = 2;
  grid.materials = {"mud", "sand", "rock"};
  const std::string text = EsriAsciiElevation(grid);
  EXPECT_EQ(text.find("-0.0000"), std::string::npos);
  EXPECT_EQ(text.rfind("ncols 31\nnrows 21\nxllcenter -7.5\nyllcenter -5\ncellsize 0.5\n", 0), 0u);
  const ElevationGrid parsed = ParseEsriAsciiGrid(text, "terrain.asc");
  ASSERT_EQ(parsed.rows, grid.rows);
  ASSERT_EQ(parsed.cols, grid.cols);
  EXPECT_DOUBLE_EQ(parsed.north_of_row0_m, grid.x_max_m());
  EXPECT_DOUBLE_EQ(parsed.east_of_col0_m, grid.y0_m);
  for (int r = 0; r < parsed.rows; ++r) {
    for (int c = 0; c < parsed.cols; ++c) {
      ASSERT_EQ(parsed.elevation_m[static_cast<std::size_t>(r) * parsed.cols + c],
                static_cast<float>(-grid.Depth(grid.rows - 1 - r, c)));
    }
  }
  const ElevationGrid codes = ParseEsriAsciiGrid(EsriAsciiMaterialCodes(grid), "material_map.asc");
  EXPECT_EQ(codes.elevation_m[static_cast<std::size_t>(grid.rows - 1) * grid.cols + 5], 2.0f);
  EXPECT_EQ(codes.elevation_m[0], 0.0f);
}

}  // namespace
}  // namespace bathyray
