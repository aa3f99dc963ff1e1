// SeabedGrid: the generated seabed of a dataset world, one depth and one material code per
// node on a regular grid, and the exact surface the render server builds from it.
//
// Frame: NED world W, metres. Node (i, j) lies at x = x0_m + i * cell_size_m (north),
// y = y0_m + j * cell_size_m (east); row i = 0 is the SOUTH edge. depth_m is the NED z of
// the seabed (positive down). Written as an ESRI ASCII grid (EsriAsciiElevation) with
// xllcenter = y0_m, yllcenter = x0_m, elevation = -depth, grid northing = NED x and easting =
// NED y (Terrain.origin_* = 0), the server's terrain loader (render_server/scene/
// terrain_loader.h, elevation_grid.h) puts one vertex on every node and splits every cell
// along its SW-NE diagonal; DepthAt interpolates linearly on exactly those triangles, so
// it equals the depth of the server's mesh (not bilinear interpolation, which differs
// from the mesh by up to a quarter of a cell's twist).
// Thread safety: plain data; const methods are pure.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace bathyray {

// Depths are rounded to this step before they are written, so the written grid and
// DepthAt agree to float precision: 0.1 mm.
inline constexpr double kSeabedDepthQuantumM = 1e-4;

struct SeabedGrid {
  int rows = 0;  // nodes along north
  int cols = 0;  // nodes along east
  double cell_size_m = 0.0;
  double x0_m = 0.0;  // NED x of row 0 (south edge)
  double y0_m = 0.0;  // NED y of column 0 (west edge)
  std::vector<double> depth_m;         // rows * cols, index i * cols + j
  std::vector<uint8_t> material_code;  // rows * cols, index into materials
  std::vector<std::string> materials;  // seabed material names (mud, sand, gravel, rock)

  double x_max_m() const { return x0_m + (rows - 1) * cell_size_m; }
  double y_max_m() const { return y0_m + (cols - 1) * cell_size_m; }
  double Depth(int i, int j) const { return depth_m[static_cast<std::size_t>(i) * cols + j]; }

  // Seabed NED z at (x, y), linear on the server's triangles; outside the grid the
  // position is first moved to the nearest point of the grid (nearest edge).
  double DepthAt(double north_m, double east_m) const;
  // Largest DepthAt over the rectangle [x_lo, x_hi] x [y_lo, y_hi] (clamped to the grid
  // like DepthAt): exact, from the nodes inside, the corners and every crossing of the
  // rectangle's edges with the triangles' edges.
  double MaxDepthInRect(double x_lo_m, double x_hi_m, double y_lo_m, double y_hi_m) const;
  // Smallest DepthAt on the segment from (x0, y0) to (x1, y1): exact, from its ends and
  // every crossing with the triangles' edges.
  double MinDepthAlongSegment(double x0_m, double y0_m, double x1_m, double y1_m) const;
  // Rounds every depth to kSeabedDepthQuantumM.
  void Quantise();
};

// ESRI ASCII grid of elevations (-depth, 4 decimals), first data row northernmost.
std::string EsriAsciiElevation(const SeabedGrid& grid);
// ESRI ASCII grid of the material codes (integers), same header: a MaterialMap file.
std::string EsriAsciiMaterialCodes(const SeabedGrid& grid);

}  // namespace bathyray
