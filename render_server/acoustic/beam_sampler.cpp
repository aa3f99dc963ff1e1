#include "render_server/acoustic/beam_sampler.h"

#include <algorithm>
#include <cmath>

#include "render_server/acoustic/sonar_equation.h"

namespace bathyray {

BeamSampler::BeamSampler(const BeamPattern& pattern) : extent_rad_(RayExtentRad(pattern)) {
  const double step = 2.0 * extent_rad_ / (kPoints - 1);
  for (int i = 0; i < kPoints; ++i) {
    gain_[i] = DbToIntensity(2.0 * OneWayBeamGainDb(pattern, -extent_rad_ + i * step));
  }
  double previous = gain_[0];
  cdf_[0] = 0.0;
  for (int i = 1; i < kPoints; ++i) {
    const double g = gain_[i];
    cdf_[i] = cdf_[i - 1] + 0.5 * (previous + g) * step;  // trapezoids
    previous = g;
  }
  integral_rad_ = cdf_[kPoints - 1];
  if (!(integral_rad_ > 0.0)) return;
  for (double& c : cdf_) c /= integral_rad_;
  for (int j = 0; j < kInversePoints; ++j) {
    const double u = static_cast<double>(j) / (kInversePoints - 1);
    const auto it = std::upper_bound(cdf_.begin(), cdf_.end(), u);
    const int i = std::clamp(static_cast<int>(it - cdf_.begin()), 1, kPoints - 1);
    const double c0 = cdf_[i - 1], c1 = cdf_[i];
    const double f = c1 > c0 ? (u - c0) / (c1 - c0) : 0.5;
    inverse_[j] = -extent_rad_ + (i - 1 + f) * step;
  }
}

}  // namespace bathyray
