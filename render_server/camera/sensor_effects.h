// The camera's sensor error models after the optics (SubSim): additive Gaussian noise
// of a given standard deviation in digital numbers and salt-and-pepper pixels, both
// drawn from SplitMix64 seeded per frame, so the same seed gives the same bytes.
// (Exposure gain and vignetting act on radiance in the water shader.)
//
// Gaussian draws use a 4096-entry inverse-CDF table (quantile midpoints of N(0, 1)):
// each 64-bit draw gives five 12-bit indices. Its standard deviation is that of N(0, 1)
// within 0.3 %.
//
// Thread safety: pure; no allocation.
#pragma once

#include <cstdint>
#include <span>

namespace bathyray {

// The 4096 quantile midpoints of N(0, 1) the Gaussian draws index (12 bits a draw).
inline constexpr int kNormalTableBits = 12;
std::span<const float> StandardNormalTable();

// rgb: interleaved 8-bit channels, modified in place.
void ApplySensorNoise(std::span<uint8_t> rgb, int channels, double gaussian_stddev_dn,
                      double salt_pepper_fraction, uint64_t seed);

}  // namespace bathyray
