// The active sonar equation in dB, time-varied gain and quantisation of the result: the
// "energy into a reading" step of the acoustic sensors.
//
//   EL = SL - TL_two_way + BS + 10 log10(A) + G_beam
//
// SL source level (dB re 1 uPa at 1 m), TL_two_way the out-and-back transmission loss
// (spherical spreading and absorption), BS the backscattering strength (dB re
// 1 m^2/(m^2 sr)), A the insonified area (m^2) and G_beam the two-way beam pattern gain
// (dB, <= 0). Ranges are slant ranges in metres; absorption is in dB/m (dB/km / 1000).
//
// These run per ray and per sample: all inline, no allocation, nothing throws.
// Thread safety: pure functions.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string_view>

namespace bathyray {

// Ranges below this are raised to it, so spreading loss stays finite at r = 0.
inline constexpr double kMinSonarRangeM = 1e-3;

// Out-and-back loss, dB: 40 log10(r / 1 m) + 2 alpha r (spherical spreading both ways
// plus absorption both ways). range_m is clamped below at kMinSonarRangeM;
// absorption_db_per_m >= 0.
inline double TwoWayTransmissionLossDb(double range_m, double absorption_db_per_m) {
  const double r = std::max(range_m, kMinSonarRangeM);
  return 40.0 * std::log10(r) + 2.0 * absorption_db_per_m * r;
}

// Time-varied gain laws. The 20 and 30 log laws compensate spreading only (volume and
// typical side-scan seabed returns); the 40 log law also compensates absorption and
// exactly undoes TwoWayTransmissionLossDb (point targets).
enum class TvgMode { kOff, k20LogR, k30LogR, k40LogRPlusAlpha };

// "off", "20log", "30log", "40log", in any letter case; nullopt otherwise (including "").
std::optional<TvgMode> ParseTvgMode(std::string_view name);

// Gain, dB, applied at range_m (clamped below at kMinSonarRangeM like the loss):
// off 0, 20log 20 log10 r, 30log 30 log10 r, 40log 40 log10 r + 2 alpha r.
inline double TvgGainDb(TvgMode mode, double range_m, double absorption_db_per_m) {
  const double r = std::max(range_m, kMinSonarRangeM);
  switch (mode) {
    case TvgMode::kOff:
      return 0.0;
    case TvgMode::k20LogR:
      return 20.0 * std::log10(r);
    case TvgMode::k30LogR:
      return 30.0 * std::log10(r);
    case TvgMode::k40LogRPlusAlpha:
      return TwoWayTransmissionLossDb(r, absorption_db_per_m);
  }
  return 0.0;
}

// Levels at or below this mean "no energy" (IntensityToDb of 0).
inline constexpr double kIntensityFloorDb = -300.0;

// 10^(db / 10).
inline double DbToIntensity(double db) { return std::pow(10.0, 0.1 * db); }

// 10 log10(intensity), never below floor_db; intensity <= 0 or NaN gives floor_db.
inline double IntensityToDb(double intensity, double floor_db = kIntensityFloorDb) {
  if (!(intensity > 0.0)) return floor_db;
  return std::max(10.0 * std::log10(intensity), floor_db);
}

// Echo level, dB re 1 uPa: SL - TL_two_way + BS + 10 log10(A) + beam gain. The area term
// uses IntensityToDb, so a zero area gives a level near kIntensityFloorDb, not -inf.
inline double EchoLevelDb(double source_level_db, double two_way_tl_db,
                          double backscatter_strength_db, double insonified_area_m2,
                          double two_way_beam_gain_db) {
  return source_level_db - two_way_tl_db + backscatter_strength_db +
         IntensityToDb(insonified_area_m2) + two_way_beam_gain_db;
}

// Linear mapping of levels to codes: min_db -> 0, max_db -> full scale. max_db > min_db.
struct Quantisation {
  double min_db;
  double max_db;
};

namespace internal {

template <typename Code>
Code QuantiseLinearDb(double level_db, const Quantisation& q) {
  constexpr double kFullScale = static_cast<double>(std::numeric_limits<Code>::max());
  if (std::isnan(level_db)) return 0;
  const double span_db = q.max_db - q.min_db;
  // A degenerate span is a threshold at max_db rather than a division by zero.
  const double x = span_db > 0.0 ? (level_db - q.min_db) / span_db
                                 : (level_db >= q.max_db ? 1.0 : 0.0);
  // Round half away from zero (std::lround) of y >= 0, without the library call: y - t is
  // exact for the integer t = trunc(y) <= y.
  const double y = std::clamp(x, 0.0, 1.0) * kFullScale;
  const auto t = static_cast<int64_t>(y);
  return static_cast<Code>(t + (y - static_cast<double>(t) >= 0.5 ? 1 : 0));
}

}  // namespace internal

// Code for level_db: linear in dB between q.min_db (0) and q.max_db (255 / 65535),
// clamped to the code range, rounded to nearest; NaN gives 0.
inline uint8_t QuantiseTo8Bit(double level_db, const Quantisation& q) {
  return internal::QuantiseLinearDb<uint8_t>(level_db, q);
}
inline uint16_t QuantiseTo16Bit(double level_db, const Quantisation& q) {
  return internal::QuantiseLinearDb<uint16_t>(level_db, q);
}

}  // namespace bathyray
