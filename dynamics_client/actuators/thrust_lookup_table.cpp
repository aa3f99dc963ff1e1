#include "dynamics_client/actuators/thrust_lookup_table.h"

#include <algorithm>

namespace bathyray {

double InterpolateClamped(std::span<const double> xs, std::span<const double> ys, double x) {
  if (x <= xs.front()) return ys.front();
  if (x >= xs.back()) return ys.back();
  const auto it = std::upper_bound(xs.begin(), xs.end(), x);
  const std::size_t i = static_cast<std::size_t>(it - xs.begin());
  const double t = (x - xs[i - 1]) / (xs[i] - xs[i - 1]);
  return ys[i - 1] + t * (ys[i] - ys[i - 1]);
}

double InverseInterpolateClamped(std::span<const double> xs, std::span<const double> ys,
                                 double y) {
  const bool increasing = ys.back() >= ys.front();
  const double lo = increasing ? ys.front() : ys.back();
  const double hi = increasing ? ys.back() : ys.front();
  if (y <= lo) return increasing ? xs.front() : xs.back();
  if (y >= hi) return increasing ? xs.back() : xs.front();
  for (std::size_t i = 1; i < xs.size(); ++i) {
    const double y0 = ys[i - 1];
    const double y1 = ys[i];
    const bool inside = increasing ? (y >= y0 && y <= y1) : (y <= y0 && y >= y1);
    if (inside && y1 != y0) return xs[i - 1] + (y - y0) / (y1 - y0) * (xs[i] - xs[i - 1]);
    if (inside) return xs[i - 1];
  }
  return xs.back();
}

}  // namespace bathyray
