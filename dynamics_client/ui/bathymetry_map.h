// The console map's bathymetry: the run's seabed (and objects) rasterised from above onto
// a regular north/east grid by the render service (DescribeSeabedMap, which says how),
// then drawn here as a hill-shaded depth image.
// Image: row 0 is the northern edge, column 0 the western one. Colour: shallow (depth_min)
// light to deep (depth_max) dark blue, times a Lambertian hill shade lit from the
// north-west at 45 degrees; cells without seabed are transparent.
// Thread safety: plain data.
#pragma once

#include <cstdint>
#include <vector>

#include "bathyray/v1/render_service.pb.h"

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

// The service's map. Throws std::invalid_argument when rows * cols is not the number of
// depths or the grid is empty.
BathymetryMap BathymetryMapFromProto(const v1::SeabedMap& map);

// RGBA PNG bytes of the map (north up).
std::vector<uint8_t> BathymetryPng(const BathymetryMap& map);

}  // namespace bathyray
