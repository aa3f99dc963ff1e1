// The console map's bathymetry: the run's seabed (and objects) rasterised from above onto
// a regular north/east grid, then drawn as a hill-shaded depth image.
//
// Grid: the seabed meshes' (object id 0) north/east bounds, cells square, the longer side
// max_cells_per_side cells. Each cell's depth is the shallowest NED z of any triangle of
// any mesh covering the cell centre (exact linear interpolation on the triangle, so a flat
// seabed at depth d reads d everywhere); NaN where no triangle covers it.
// Image: row 0 is the northern edge, column 0 the western one. Colour: shallow (depth_min)
// light to deep (depth_max) dark blue, times a Lambertian hill shade lit from the
// north-west at 45 degrees; cells without seabed are transparent.
// Thread safety: plain data.
#pragma once

#include <cstdint>
#include <vector>

#include "render_server/scene/scene.h"

namespace bathyray {

struct BathymetryMap {
  int rows = 0;  // along north; row 0 = south
  int cols = 0;  // along east
  double cell_m = 0.0;
  double north_min_m = 0.0, north_max_m = 0.0, east_min_m = 0.0, east_max_m = 0.0;
  double depth_min_m = 0.0, depth_max_m = 0.0;  // over the covered cells
  std::vector<float> depth_m;  // rows * cols, i * cols + j; NaN = no seabed

  // Depth of the cell holding (north, east); NaN outside the grid or without seabed.
  double DepthAt(double north_m, double east_m) const;
};

// Throws std::invalid_argument when max_cells_per_side < 2 or the scene has no seabed.
BathymetryMap RasteriseSeabed(const std::vector<SceneMesh>& meshes, int max_cells_per_side);

// RGBA PNG bytes of the map (north up).
std::vector<uint8_t> BathymetryPng(const BathymetryMap& map);

}  // namespace bathyray
