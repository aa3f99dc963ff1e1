// ElevationGrid: a regular bathymetry grid as the grid readers (.asc, .png) produce it, and
// its triangulation into a terrain mesh in the world frame W (NED).
//
// Grid coordinates are a local map frame in metres: northing positive north, easting
// positive east, elevation positive up with 0 at the mean sea surface (GEBCO/GDAL style,
// so a seabed 30 m deep is -30). Thread safety: plain data and pure functions.
#pragma once

#include <cstdint>
#include <vector>

#include "render_server/scene/triangle_mesh.h"

namespace bathyray {

// Largest grid the readers accept (rows * cols), so that a corrupt or hostile header
// cannot make the server allocate gigabytes.
inline constexpr int64_t kMaxGridCells = 100'000'000;

struct ElevationGrid {
  int rows = 0;
  int cols = 0;
  double cell_size_m = 0.0;
  // Grid coordinates of the centre of cell (row 0, col 0), the north-west cell. Cell
  // (r, c) is centred at northing north_of_row0_m - r * cell_size_m and easting
  // east_of_col0_m + c * cell_size_m.
  double north_of_row0_m = 0.0;
  double east_of_col0_m = 0.0;
  // rows * cols values, row-major; row 0 is the NORTH edge. NaN = no data.
  std::vector<float> elevation_m;
};

// A grid's dimensions as a file's header declares them, before anything is read.
struct GridSize {
  int64_t rows = 0;
  int64_t cols = 0;
};

// Where the NED origin of W lies in grid coordinates.
struct GridPlacement {
  double origin_northing_m = 0;
  double origin_easting_m = 0;
};

// One vertex per grid cell centre that has data (cells without data get none, so vertex
// indices skip them), at x = northing - origin_northing_m, y = easting - origin_easting_m,
// z = -elevation. Two triangles per cell quad whose 4 corners all have data, split along
// the NE-SW diagonal, wound so that (v1 - v0) x (v2 - v0) points up (negative z).
// A full grid gives rows * cols vertices and 2 (rows - 1)(cols - 1) triangles.
// Throws std::invalid_argument when the grid is inconsistent (size of elevation_m is not
// rows * cols, rows or cols < 1, more than kMaxGridCells cells, or cell_size_m not > 0).
TriangleMesh MeshFromElevationGrid(const ElevationGrid& grid, const GridPlacement& placement);

// The vertex index of a grid cell without data in a vertex_of_cell list.
inline constexpr uint32_t kNoGridVertex = 0xFFFFFFFFu;

// The triangles MeshFromElevationGrid makes for a rows x cols grid whose cell
// r * cols + c has vertex vertex_of_cell[r * cols + c] (kNoGridVertex: none), appended to
// *triangles. mirrored: the grid's rows and columns map onto north and east mirrored
// (rows running north, or columns west), so each triangle is wound the other way round
// to face up. Precondition: vertex_of_cell.size() == rows * cols.
void TriangulateGridCells(int rows, int cols, const std::vector<uint32_t>& vertex_of_cell, bool mirrored,
                          std::vector<std::array<uint32_t, 3>>* triangles);

}  // namespace bathyray
