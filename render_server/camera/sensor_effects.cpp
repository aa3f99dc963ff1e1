#include "render_server/camera/sensor_effects.h"

#include <array>
#include <cmath>
#include <numbers>

#include "proto/random.h"

namespace bathyray {
namespace {

constexpr int kTableBits = kNormalTableBits;
constexpr int kTableSize = 1 << kTableBits;

// Inverse of the standard normal CDF (Acklam's rational approximation, |error| < 1.2e-9
// relative), refined by one Halley step.
double NormalQuantile(double p) {
  static constexpr double a[] = {-3.969683028665376e+01, 2.209460984245205e+02,
                                 -2.759285104469687e+02, 1.383577518672690e+02,
                                 -3.066479806614716e+01, 2.506628277459239e+00};
  static constexpr double b[] = {-5.447609879822406e+01, 1.615858368580409e+02,
                                 -1.556989798598866e+02, 6.680131188771972e+01,
                                 -1.328068155288572e+01};
  static constexpr double c[] = {-7.784894002430293e-03, -3.223964580411365e-01,
                                 -2.400758277161838e+00, -2.549732539343734e+00,
                                 4.374664141464968e+00,  2.938163982698783e+00};
  static constexpr double d[] = {7.784695709041462e-03, 3.224671290700398e-01,
                                 2.445134137142996e+00, 3.754408661907416e+00};
  double x;
  if (p < 0.02425) {
    const double q = std::sqrt(-2 * std::log(p));
    x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1);
  } else if (p <= 1 - 0.02425) {
    const double q = p - 0.5, r = q * q;
    x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
        (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1);
  } else {
    const double q = std::sqrt(-2 * std::log(1 - p));
    x = -(((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1);
  }
  const double e = 0.5 * std::erfc(-x / std::sqrt(2.0)) - p;
  const double u = e * std::sqrt(2 * std::numbers::pi) * std::exp(x * x / 2);
  return x - u / (1 + x * u / 2);
}

const std::array<float, kTableSize>& GaussianTable() {
  static const std::array<float, kTableSize> table = [] {
    std::array<float, kTableSize> t{};
    for (int i = 0; i < kTableSize; ++i) {
      t[static_cast<size_t>(i)] = static_cast<float>(NormalQuantile((i + 0.5) / kTableSize));
    }
    return t;
  }();
  return table;
}

uint8_t ClampToByte(float v) {
  return static_cast<uint8_t>(v <= 0.f ? 0.f : (v >= 255.f ? 255.f : std::nearbyint(v)));
}

}  // namespace

std::span<const float> StandardNormalTable() { return GaussianTable(); }

void ApplySensorNoise(std::span<uint8_t> rgb, int channels, double gaussian_stddev_dn,
                      double salt_pepper_fraction, uint64_t seed) {
  if (gaussian_stddev_dn > 0.0) {
    const auto& table = GaussianTable();
    const float sigma = static_cast<float>(gaussian_stddev_dn);
    SplitMix64 rng(MixSeed(seed, 0x6761757373ull));
    uint64_t bits = 0;
    int left = 0;
    for (uint8_t& value : rgb) {
      if (left == 0) {
        bits = rng.NextU64();
        left = 5;
      }
      const float n = table[bits & (kTableSize - 1)];
      bits >>= kTableBits;
      --left;
      value = ClampToByte(static_cast<float>(value) + sigma * n);
    }
  }
  if (salt_pepper_fraction > 0.0) {
    SplitMix64 rng(MixSeed(seed, 0x73616c74ull));
    const size_t pixels = rgb.size() / static_cast<size_t>(channels);
    // Threshold on 32 random bits: P(hit) = fraction.
    const uint64_t threshold = static_cast<uint64_t>(salt_pepper_fraction * 4294967296.0);
    for (size_t i = 0; i < pixels; ++i) {
      const uint64_t r = rng.NextU64();
      if ((r & 0xFFFFFFFFull) >= threshold) continue;
      const uint8_t value = (r >> 32) & 1 ? 255 : 0;
      for (int ch = 0; ch < channels; ++ch) rgb[i * static_cast<size_t>(channels) + ch] = value;
    }
  }
}

}  // namespace bathyray
