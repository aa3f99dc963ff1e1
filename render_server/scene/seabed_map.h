// The seabed seen from above: the scene's meshes (seabed and objects) rasterised onto a
// regular north/east grid, for the browser console's map (DescribeSeabedMap,
// render_service.proto).
//
// Grid: the seabed meshes' (object id 0) north/east bounds, cells square, the longer side
// max_cells_per_side cells. Each cell's depth is the shallowest NED z of any triangle of
// any mesh covering the cell centre (exact linear interpolation on the triangle, so a flat
// seabed at depth d reads d everywhere); NaN where no triangle covers it.
// Thread safety: pure function over immutable meshes.
#pragma once

#include <vector>

#include "bathyray/v1/render_service.pb.h"
#include "render_server/scene/scene.h"

namespace bathyray {

struct SeabedGrid {
  int rows = 0;  // along north; row 0 = south
  int cols = 0;  // along east
  double cell_m = 0.0;
  double north_min_m = 0.0, north_max_m = 0.0, east_min_m = 0.0, east_max_m = 0.0;
  double depth_min_m = 0.0, depth_max_m = 0.0;  // over the covered cells
  std::vector<float> depth_m;  // rows * cols, i * cols + j; NaN = no seabed
};

// Throws std::invalid_argument when max_cells_per_side < 2 or the scene has no seabed.
SeabedGrid RasteriseSeabed(const std::vector<SceneMesh>& meshes, int max_cells_per_side);

// The grid as the service answers it (DescribeSeabedMap).
v1::SeabedMap SeabedMapProto(const SeabedGrid& grid);

}  // namespace bathyray
