// Seeded Rayleigh speckle. A resolution cell holding many random scatterers returns the
// sum of many random phasors: fully developed speckle, whose amplitude is Rayleigh and
// whose intensity is exponential. Applied as a multiplicative factor with unit mean, it
// leaves the mean echo level of the sonar equation unchanged.
//
// Both draws take one uniform from rng (inverse-CDF sampling), so a ray's speckle depends
// only on the seed and the number of draws before it, identically on every server.
// Thread safety: pure apart from advancing *rng, which belongs to one thread. Nothing here
// throws or allocates.
#pragma once

#include <cmath>

#include "proto/random.h"

namespace bathyray {

// Exponential with unit mean: -ln(u), u uniform in (0, 1] (one minus NextUniform, which
// is in [0, 1), so the logarithm never sees 0). Finite (at most 36.8). Inline: every
// range bin of every ping draws it.
inline double SpeckleIntensityFactor(SplitMix64& rng) { return -std::log(1.0 - rng.NextUniform()); }

// Rayleigh with scale sigma (mode sigma, mean sigma sqrt(pi/2), mean square 2 sigma^2):
// sigma sqrt(-2 ln(u)), u uniform in (0, 1]. sigma >= 0. With sigma = 1/sqrt(2) its square
// is SpeckleIntensityFactor of the same draw.
double RayleighAmplitude(SplitMix64& rng, double sigma);

}  // namespace bathyray
