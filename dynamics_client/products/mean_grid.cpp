#include "dynamics_client/products/mean_grid.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "proto/checks.h"

namespace bathyray {

uint64_t MeanGrid::filled_cells() const {
  return static_cast<uint64_t>(std::count_if(counts.begin(), counts.end(), [](uint32_t n) { return n > 0; }));
}

MeanGrid GridMeans(const std::vector<GridSample>& samples, double cell_m, const char* field,
                   uint64_t max_cells) {
  RequirePositive(cell_m, field);
  RequireFinite(cell_m, field);
  MeanGrid grid;
  grid.cell_m = cell_m;
  if (samples.empty()) return grid;
  double x_lo = std::numeric_limits<double>::infinity(), x_hi = -x_lo;
  double y_lo = x_lo, y_hi = -x_lo;
  for (const GridSample& s : samples) {
    x_lo = std::min(x_lo, s.x);
    x_hi = std::max(x_hi, s.x);
    y_lo = std::min(y_lo, s.y);
    y_hi = std::max(y_hi, s.y);
  }
  grid.x_min = std::floor(x_lo / cell_m) * cell_m;
  grid.y_max = (std::floor(y_hi / cell_m) + 1.0) * cell_m;
  const double cols = std::floor((x_hi - grid.x_min) / cell_m) + 1.0;
  const double rows = std::floor((grid.y_max - y_lo) / cell_m) + 1.0;
  if (!(cols * rows <= static_cast<double>(max_cells))) {
    std::ostringstream os;
    os << field << " " << cell_m << " m grids " << (x_hi - x_lo) << " x " << (y_hi - y_lo)
       << " m into " << cols << " x " << rows << " cells; the limit is " << max_cells
       << " cells (use a coarser cell)";
    throw std::invalid_argument(os.str());
  }
  grid.cols = static_cast<int>(cols);
  grid.rows = static_cast<int>(rows);
  const size_t cells = static_cast<size_t>(grid.cols) * static_cast<size_t>(grid.rows);
  std::vector<double> sums(cells, 0.0);
  grid.counts.assign(cells, 0);
  for (const GridSample& s : samples) {
    const int c = std::clamp(static_cast<int>(std::floor((s.x - grid.x_min) / cell_m)), 0, grid.cols - 1);
    const int r = std::clamp(static_cast<int>(std::floor((grid.y_max - s.y) / cell_m)), 0, grid.rows - 1);
    const size_t i = static_cast<size_t>(r) * static_cast<size_t>(grid.cols) + static_cast<size_t>(c);
    sums[i] += s.value;
    ++grid.counts[i];
  }
  grid.values.assign(cells, MeanGrid::kNoData);
  for (size_t i = 0; i < cells; ++i) {
    if (grid.counts[i] > 0) grid.values[i] = static_cast<float>(sums[i] / grid.counts[i]);
  }
  return grid;
}

}  // namespace bathyray
