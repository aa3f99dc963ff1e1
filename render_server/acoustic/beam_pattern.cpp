#include "render_server/acoustic/beam_pattern.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace bathyray {
namespace {

// sinc(x) = 0.1 (-20 dB) inside the main lobe.
constexpr double kSincMinus20DbArgument = 0.9079286237796667;
// The second side lobe ends at the third null.
constexpr double kSincEndOfSecondSideLobe = 3.0;

}  // namespace

double OneWayBeamGainDb(const BeamPattern& beam, double off_axis_rad) {
  const double theta = std::abs(off_axis_rad);
  if (!(beam.beamwidth_rad > 0.0)) return theta == 0.0 ? 0.0 : kBeamGainFloorDb;
  const double q = 2.0 * theta / beam.beamwidth_rad;  // 1 at the -3 dB point
  switch (beam.shape) {
    case BeamShape::kGaussian:
      return std::max(-3.0 * q * q, kBeamGainFloorDb);
    case BeamShape::kSinc: {
      const double x = kSincMinus3DbArgument * q;
      if (x == 0.0) return 0.0;
      if (x >= 1.0 && !beam.side_lobes) return kBeamGainFloorDb;
      const double sinc = std::sin(std::numbers::pi * x) / (std::numbers::pi * x);
      // At a null log10(0) is -inf, which the floor catches.
      return std::max(20.0 * std::log10(std::abs(sinc)), kBeamGainFloorDb);
    }
  }
  return kBeamGainFloorDb;
}

double RayExtentRad(const BeamPattern& beam) {
  if (!(beam.beamwidth_rad > 0.0)) return 0.0;
  const double half_width_rad = 0.5 * beam.beamwidth_rad;
  double extent_rad = 0.0;
  switch (beam.shape) {
    case BeamShape::kGaussian:
      extent_rad = half_width_rad * std::sqrt(kRayExtentLevelDb / -3.0);
      break;
    case BeamShape::kSinc: {
      const double x = beam.side_lobes ? kSincEndOfSecondSideLobe : kSincMinus20DbArgument;
      extent_rad = half_width_rad * x / kSincMinus3DbArgument;
      break;
    }
  }
  return std::min(extent_rad, 0.5 * std::numbers::pi);
}

}  // namespace bathyray
