// Sine and cosine for the off-axis angles of ray fans: a Taylor polynomial for the
// small angles narrow beams produce (|a| <= 0.05 rad: error below 3e-12, far under the
// float precision of ray directions), the library's sincos otherwise. The polynomial's
// coefficients are reciprocals known at compile time, so a call costs multiplications
// only (no division), and it inlines into the per-ray loops.
#pragma once

#include <cmath>

namespace bathyray {

inline void SinCos(double angle_rad, double* sin_out, double* cos_out) {
  if (std::abs(angle_rad) <= 0.05) {
    const double a2 = angle_rad * angle_rad;
    *sin_out = angle_rad * (1.0 - a2 * (1.0 / 6.0) * (1.0 - a2 * (1.0 / 20.0) * (1.0 - a2 * (1.0 / 42.0))));
    *cos_out = 1.0 - a2 * 0.5 * (1.0 - a2 * (1.0 / 12.0) * (1.0 - a2 * (1.0 / 30.0) * (1.0 - a2 * (1.0 / 56.0))));
    return;
  }
  *sin_out = std::sin(angle_rad);
  *cos_out = std::cos(angle_rad);
}

}  // namespace bathyray
