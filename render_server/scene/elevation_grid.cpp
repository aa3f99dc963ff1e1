#include "render_server/scene/elevation_grid.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace bathyray {

TriangleMesh MeshFromElevationGrid(const ElevationGrid& grid, const GridPlacement& placement) {
  const int64_t cells = static_cast<int64_t>(grid.rows) * grid.cols;
  if (grid.rows < 1 || grid.cols < 1 || cells > kMaxGridCells ||
      grid.elevation_m.size() != static_cast<std::size_t>(cells) ||
      !(std::isfinite(grid.cell_size_m) && grid.cell_size_m > 0.0)) {
    throw std::invalid_argument("MeshFromElevationGrid: inconsistent grid: rows " + std::to_string(grid.rows) +
                                ", cols " + std::to_string(grid.cols) + ", " +
                                std::to_string(grid.elevation_m.size()) + " values, cell_size_m " +
                                std::to_string(grid.cell_size_m));
  }

  // Vertex index of each cell, or kNoGridVertex for cells without data.
  std::vector<uint32_t> vertex_of_cell(static_cast<std::size_t>(cells), kNoGridVertex);
  TriangleMesh mesh;
  mesh.vertices_m.reserve(static_cast<std::size_t>(cells));
  for (int r = 0; r < grid.rows; ++r) {
    // Offsets are taken in double before the cast, so UTM-sized coordinates keep their detail.
    const double x_m = grid.north_of_row0_m - r * grid.cell_size_m - placement.origin_northing_m;
    for (int c = 0; c < grid.cols; ++c) {
      const std::size_t cell = static_cast<std::size_t>(r) * grid.cols + c;
      const float elevation_m = grid.elevation_m[cell];
      if (std::isnan(elevation_m)) continue;
      const double y_m = grid.east_of_col0_m + c * grid.cell_size_m - placement.origin_easting_m;
      vertex_of_cell[cell] = static_cast<uint32_t>(mesh.vertices_m.size());
      mesh.vertices_m.emplace_back(static_cast<float>(x_m), static_cast<float>(y_m), -elevation_m);
    }
  }

  TriangulateGridCells(grid.rows, grid.cols, vertex_of_cell, /*mirrored=*/false, &mesh.triangles);
  return mesh;
}

void TriangulateGridCells(int rows, int cols, const std::vector<uint32_t>& vertex_of_cell, bool mirrored,
                          std::vector<std::array<uint32_t, 3>>* triangles) {
  triangles->reserve(triangles->size() +
                     2 * static_cast<std::size_t>(std::max(rows - 1, 0)) * static_cast<std::size_t>(std::max(cols - 1, 0)));
  for (int r = 0; r + 1 < rows; ++r) {
    for (int c = 0; c + 1 < cols; ++c) {
      const std::size_t nw_cell = static_cast<std::size_t>(r) * cols + c;
      const uint32_t nw = vertex_of_cell[nw_cell];
      const uint32_t ne = vertex_of_cell[nw_cell + 1];
      const uint32_t sw = vertex_of_cell[nw_cell + cols];
      const uint32_t se = vertex_of_cell[nw_cell + cols + 1];
      if (nw == kNoGridVertex || ne == kNoGridVertex || sw == kNoGridVertex || se == kNoGridVertex) continue;
      // With x north and y east, (SW - NW) x (NE - NW) = (-h, 0, 0) x (0, h, 0) = (0, 0, -h^2): up.
      if (mirrored) {
        triangles->push_back({nw, ne, sw});
        triangles->push_back({ne, se, sw});
      } else {
        triangles->push_back({nw, sw, ne});
        triangles->push_back({ne, sw, se});
      }
    }
  }
}

}  // namespace bathyray
