#include "render_server/camera/sensor_exposure.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <stdexcept>
#include <string>

#include "proto/random.h"
#include "render_server/camera/sensor_effects.h"

namespace bathyray {
namespace {

// Log histogram over the float bits: exponent and the top three mantissa bits, so bin b
// covers a 1/8 of an octave (linear in x within it), from 2^-40 to 2^16; bin 0 also takes
// smaller values (and zero, negative, NaN), the last bin larger ones.
constexpr int kMantissaBits = 3;
constexpr int kMinExponent = -40, kMaxExponent = 16;
constexpr int kBins = (kMaxExponent - kMinExponent) << kMantissaBits;
constexpr uint32_t kFirstBinBits = static_cast<uint32_t>(kMinExponent + 127) << 23;
constexpr int kAdcLevels = 65536;

int Bin(float x) {
  if (!(x > 0.0f)) return 0;
  const uint32_t bits = std::bit_cast<uint32_t>(x);
  if (bits < kFirstBinBits) return 0;
  return std::min(static_cast<int>((bits - kFirstBinBits) >> (23 - kMantissaBits)), kBins - 1);
}

// Lower edge of bin b (b may be kBins: the upper edge of the last).
double BinEdge(int b) {
  return static_cast<double>(std::bit_cast<float>(kFirstBinBits + (static_cast<uint32_t>(b) << (23 - kMantissaBits))));
}
double BinCentre(int b) { return 0.5 * (BinEdge(b) + BinEdge(b + 1)); }
double BinUpper(int b) { return BinEdge(b + 1); }

double Encode(double signal, double gamma) {
  return std::pow(std::clamp(signal, 0.0, 1.0), 1.0 / gamma);
}

// Mean encoded value over the channel histogram at scale s.
double EncodedMean(const std::array<uint64_t, kBins>& channels, uint64_t count, double s,
                   double gamma) {
  double sum = 0.0;
  for (int b = 0; b < kBins; ++b) {
    if (channels[b] != 0) sum += static_cast<double>(channels[b]) * Encode(s * BinCentre(b), gamma);
  }
  return sum / static_cast<double>(count);
}

}  // namespace

double SignalPerUnitRadiance(const ExposureParams& p, const ExposureSettings& settings) {
  return settings.exposure_time_s * settings.gain * p.responsivity_e /
         (4.0 * p.f_number * p.f_number * p.full_well_e);
}

ExposureSettings MeterExposure(std::span<const float> linear_rgb, const ExposureParams& p) {
  if (!p.automatic) return {p.exposure_time_s, p.gain};
  std::array<uint64_t, kBins> channels{}, brightest{};
  const size_t pixels = linear_rgb.size() / 3;
  for (size_t i = 0; i < pixels; ++i) {
    const float r = linear_rgb[3 * i], g = linear_rgb[3 * i + 1], b = linear_rgb[3 * i + 2];
    ++channels[Bin(r)];
    ++channels[Bin(g)];
    ++channels[Bin(b)];
    ++brightest[Bin(std::max({r, g, b}))];
  }
  // The clip limit: the (1 - clip_fraction) quantile of the brightest channel at 0.95.
  const uint64_t allowed = static_cast<uint64_t>(p.clip_fraction * static_cast<double>(pixels));
  uint64_t above = 0;
  int top = kBins - 1;
  for (; top > 0; --top) {
    if (above + brightest[top] > allowed) break;
    above += brightest[top];
  }
  const double s_clip = 0.95 / BinUpper(top);
  // The mean target: bisection in log2 s (the encoded mean grows with s).
  double lo = -80.0, hi = 80.0;
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (EncodedMean(channels, 3 * pixels, std::exp2(mid), p.gamma) < p.target_mean) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  const double s = pixels == 0 ? 1.0 : std::min(std::exp2(lo), s_clip);
  const double per_second = SignalPerUnitRadiance(p, {1.0, 1.0});
  ExposureSettings settings;
  settings.exposure_time_s = std::clamp(s / per_second, p.min_exposure_time_s, p.max_exposure_time_s);
  settings.gain = std::clamp(s / (per_second * settings.exposure_time_s), 1.0, p.max_gain);
  return settings;
}

ExposureStats ExposeFrame(std::span<const float> linear_rgb, const ExposureParams& p,
                          const ExposureSettings& settings, uint64_t seed, std::span<uint8_t> rgb,
                          ExposureScratch* scratch) {
  if (rgb.size() != linear_rgb.size()) {
    throw std::logic_error("ExposeFrame: " + std::to_string(linear_rgb.size()) +
                           " linear values for " + std::to_string(rgb.size()) + " bytes");
  }
  if (scratch->lut_gamma != p.gamma || scratch->lut.size() != kAdcLevels) {
    scratch->lut.resize(kAdcLevels);
    for (int q = 0; q < kAdcLevels; ++q) {
      scratch->lut[static_cast<size_t>(q)] =
          static_cast<uint8_t>(std::lround(255.0 * Encode(q / (kAdcLevels - 1.0), p.gamma)));
    }
    scratch->lut_gamma = p.gamma;
  }
  const std::span<const float> normal = StandardNormalTable();
  const uint64_t index_mask = (uint64_t{1} << kNormalTableBits) - 1;
  // electrons per unit x, and signal per electron.
  const float electrons_per_x = static_cast<float>(
      settings.exposure_time_s * p.responsivity_e / (4.0 * p.f_number * p.f_number));
  const float full_well = static_cast<float>(p.full_well_e);
  const float read_variance = static_cast<float>(p.read_noise_e * p.read_noise_e);
  const float adc_per_electron = static_cast<float>(settings.gain / p.full_well_e * (kAdcLevels - 1));
  SplitMix64 rng(MixSeed(seed, 0x6578706f7365ull));
  uint64_t bits = 0;
  int left = 0;
  auto draw = [&] {
    if (left == 0) {
      bits = rng.NextU64();
      left = 5;
    }
    const float n = normal[bits & index_mask];
    bits >>= kNormalTableBits;
    --left;
    return n;
  };
  uint64_t sum = 0, clipped = 0;
  const size_t pixels = rgb.size() / 3;
  for (size_t i = 0; i < pixels; ++i) {
    bool clip = false;
    for (size_t ch = 0; ch < 3; ++ch) {
      const float x = linear_rgb[3 * i + ch];
      // (Below 1e-30: none, and no subnormal arithmetic, which is slow.)
      const float mean_e = x > 1e-30f ? std::min(x * electrons_per_x, 4.0f * full_well) : 0.0f;
      // Poisson shot noise as N(mean, mean) and read noise, one Gaussian draw of their
      // summed variance; a saturated well reads full_well_e (and read noise).
      const bool full = mean_e >= full_well;
      const float e = (full ? full_well : mean_e) +
                      std::sqrt((full ? 0.0f : mean_e) + read_variance) * draw();
      const float adc = std::clamp(e * adc_per_electron, 0.0f, static_cast<float>(kAdcLevels - 1));
      const uint8_t v = scratch->lut[static_cast<size_t>(adc + 0.5f)];
      rgb[3 * i + ch] = v;
      sum += v;
      clip = clip || v == 255;
    }
    clipped += clip ? 1 : 0;
  }
  ExposureStats stats;
  if (pixels > 0) {
    stats.clipped_fraction = static_cast<double>(clipped) / static_cast<double>(pixels);
    stats.mean = static_cast<double>(sum) / (255.0 * 3.0 * static_cast<double>(pixels));
  }
  return stats;
}

}  // namespace bathyray
