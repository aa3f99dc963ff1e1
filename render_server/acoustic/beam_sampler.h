// Importance sampling of a beam pattern: off-axis angles drawn with density
// proportional to the two-way intensity gain g(theta) = 10^(2 G(theta) / 10), so every
// ray carries the same weight, the pattern's integral. Far fewer rays are then wasted
// on the weak edges of the beam than with uniform sampling, for the same estimate.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>

#include "render_server/acoustic/beam_pattern.h"

namespace bathyray {

class BeamSampler {
 public:
  BeamSampler() = default;
  // Tabulates the pattern over +-RayExtentRad(pattern).
  explicit BeamSampler(const BeamPattern& pattern);

  // Off-axis angle, radians, for u in [0, 1): the inverse CDF, tabulated at evenly
  // spaced u and interpolated linearly, so a draw costs O(1) per ray.
  // Inline: it runs once or twice per ray.
  double Sample(double u) const {
    if (!(integral_rad_ > 0.0)) return 0.0;
    const double x = std::clamp(u, 0.0, 1.0) * (kInversePoints - 1);
    const int i = std::min(static_cast<int>(x), kInversePoints - 2);
    const double f = x - i;
    return inverse_[i] + f * (inverse_[i + 1] - inverse_[i]);
  }
  // Two-way intensity gain at theta (linear, 1 on axis), interpolated from the table;
  // 0 beyond the extent.
  double TwoWayGain(double off_axis_rad) const {
    if (!(extent_rad_ > 0.0) || !(std::abs(off_axis_rad) <= extent_rad_)) return 0.0;
    const double x = (off_axis_rad + extent_rad_) / (2.0 * extent_rad_) * (kPoints - 1);
    const int i = std::min(static_cast<int>(x), kPoints - 2);
    const double f = x - i;
    return gain_[i] + f * (gain_[i + 1] - gain_[i]);
  }
  // Integral of the two-way intensity gain over the extent, radians.
  double integral_rad() const { return integral_rad_; }
  double extent_rad() const { return extent_rad_; }

 private:
  static constexpr int kPoints = 513;
  std::array<double, kPoints> cdf_{};  // normalised, cdf_[0] = 0, cdf_[kPoints - 1] = 1
  std::array<double, kPoints> gain_{};
  static constexpr int kInversePoints = 2049;
  std::array<double, kInversePoints> inverse_{};  // angle at u = i / (kInversePoints - 1)
  double extent_rad_ = 0.0;
  double integral_rad_ = 0.0;
};

}  // namespace bathyray
