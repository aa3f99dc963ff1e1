#include "render_server/acoustic/speckle.h"

#include <cmath>

namespace bathyray {
namespace {

// Uniform in (0, 1]: NextUniform is in [0, 1), so the logarithm below never sees 0.
double NextUniformOpenZero(SplitMix64& rng) { return 1.0 - rng.NextUniform(); }

}  // namespace

double RayleighAmplitude(SplitMix64& rng, double sigma) {
  return sigma * std::sqrt(-2.0 * std::log(NextUniformOpenZero(rng)));
}

}  // namespace bathyray
