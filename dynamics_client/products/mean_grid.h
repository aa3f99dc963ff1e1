// A north-up raster of means: values dropped at (x, y) in a grid CRS average into the
// cell they fall in; cells nothing fell in are nodata. The extent is the points' own,
// snapped outwards to whole cells (multiples of the cell size), so two products of the
// same run at the same cell size share their cell edges.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace bathyray {

// A value at a point of the grid CRS.
struct GridSample {
  double x = 0.0;
  double y = 0.0;
  float value = 0.0f;
};

struct MeanGrid {
  static constexpr float kNoData = -9999.0f;
  // Origin of the top-left corner and the cell size (GDAL's geotransform is
  // {x_min, cell, 0, y_max, 0, -cell}).
  double x_min = 0.0;
  double y_max = 0.0;
  double cell_m = 1.0;
  int cols = 0;
  int rows = 0;
  // Row-major from the top (north) row; kNoData where no sample fell.
  std::vector<float> values;
  // Samples per cell.
  std::vector<uint32_t> counts;
  uint64_t filled_cells() const;
};

// The mean grid of samples at cell_m. Throws std::invalid_argument naming `field` when
// cell_m is not > 0, or when the grid would exceed max_cells (the cell size is too fine
// for the area: the message gives the area and the cell count).
MeanGrid GridMeans(const std::vector<GridSample>& samples, double cell_m, const char* field,
                   uint64_t max_cells);

}  // namespace bathyray
