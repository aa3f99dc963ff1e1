// Deterministic, platform-independent random numbers for rendering. The standard
// library's distributions differ between implementations; these do not, so the same
// request seed gives the same bytes on every server of a farm.
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>

namespace bathyray {

// SplitMix64 (Steele, Lea, Flood 2014): a small, fast generator with full 64-bit
// period, good enough for jitter and sensor noise.
class SplitMix64 {
 public:
  explicit SplitMix64(uint64_t seed) : state_(seed) {}

  uint64_t NextU64() {
    uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }

  // Uniform in [0, 1) with 53 random bits.
  double NextUniform() { return static_cast<double>(NextU64() >> 11) * 0x1.0p-53; }

  // Standard normal by Box-Muller (both values used).
  double NextGaussian() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double u1 = NextUniform();
    while (u1 <= 0.0) u1 = NextUniform();
    const double u2 = NextUniform();
    const double radius = std::sqrt(-2.0 * std::log(u1));
    const double angle = 2.0 * std::numbers::pi * u2;
    spare_ = radius * std::sin(angle);
    has_spare_ = true;
    return radius * std::cos(angle);
  }

 private:
  uint64_t state_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

// Mixes several values into one seed (per sensor, per frame).
inline uint64_t MixSeed(uint64_t a, uint64_t b) {
  SplitMix64 mixer(a ^ (b + 0x9E3779B97F4A7C15ull + (a << 6) + (a >> 2)));
  return mixer.NextU64();
}

}  // namespace bathyray
