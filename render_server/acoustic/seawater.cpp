#include "render_server/acoustic/seawater.h"

#include <cmath>

#include "proto/text_scan.h"

namespace bathyray {

double MackenzieSoundSpeedMps(double temperature_c, double salinity_psu, double depth_m) {
  const double t = temperature_c;
  const double ds = salinity_psu - 35.0;
  const double d = depth_m;
  return 1448.96 + 4.591 * t - 5.304e-2 * t * t + 2.374e-4 * t * t * t + 1.340 * ds +
         1.630e-2 * d + 1.675e-7 * d * d - 1.025e-2 * t * ds - 7.139e-13 * t * d * d * d;
}

double FrancoisGarrisonAbsorptionDbPerKm(double frequency_hz, const WaterProperties& water) {
  const double f_khz = frequency_hz * 1e-3;
  const double f2_khz2 = f_khz * f_khz;
  const double t = water.temperature_c;
  const double s = water.salinity_psu;
  const double d = water.depth_m;
  // F&G write the absolute temperature as 273 + t.
  const double t_kelvin = 273.0 + t;
  const double c_mps = 1412.0 + 3.21 * t + 1.19 * s + 0.0167 * d;

  // Boric acid; no pressure dependence (P1 = 1).
  const double a1 = 8.86 / c_mps * std::pow(10.0, 0.78 * water.ph - 5.0);
  const double f1_khz = 2.8 * std::sqrt(s / 35.0) * std::pow(10.0, 4.0 - 1245.0 / t_kelvin);
  const double boric = a1 * f1_khz * f2_khz2 / (f1_khz * f1_khz + f2_khz2);

  // Magnesium sulphate.
  const double a2 = 21.44 * s / c_mps * (1.0 + 0.025 * t);
  const double p2 = 1.0 - 1.37e-4 * d + 6.2e-9 * d * d;
  const double f2_khz =
      8.17 * std::pow(10.0, 8.0 - 1990.0 / t_kelvin) / (1.0 + 0.0018 * (s - 35.0));
  const double magnesium = a2 * p2 * f2_khz * f2_khz2 / (f2_khz * f2_khz + f2_khz2);

  // Pure water: two fits that meet (to 0.05 %) at 20 C.
  const double a3 = t <= 20.0
                        ? 4.937e-4 - 2.59e-5 * t + 9.11e-7 * t * t - 1.50e-8 * t * t * t
                        : 3.964e-4 - 1.146e-5 * t + 1.45e-7 * t * t - 6.5e-10 * t * t * t;
  const double p3 = 1.0 - 3.83e-5 * d + 4.9e-10 * d * d;
  const double water_viscous = a3 * p3 * f2_khz2;

  return boric + magnesium + water_viscous;
}

namespace {

// "" when lo <= value <= hi (false for NaN), else the message.
std::string CheckRange(std::string_view field, std::string_view name, double value, double lo,
                       double hi, std::string_view unit) {
  if (value >= lo && value <= hi) return "";
  std::string message(field);
  if (!message.empty()) message += '.';
  message += name;
  message += " must be in [" + FormatNumber(lo) + ", " + FormatNumber(hi) + "]";
  if (!unit.empty()) {
    message += ' ';
    message += unit;
  }
  message += ", got " + FormatNumber(value);
  return message;
}

}  // namespace

std::string ValidateWaterProperties(const WaterProperties& water, std::string_view field) {
  std::string error = CheckRange(field, "temperature_c", water.temperature_c,
                                 kMinWaterTemperatureC, kMaxWaterTemperatureC, "C");
  if (error.empty()) {
    error = CheckRange(field, "salinity_psu", water.salinity_psu, kMinSalinityPsu,
                       kMaxSalinityPsu, "PSU");
  }
  if (error.empty()) {
    error = CheckRange(field, "depth_m", water.depth_m, kMinWaterDepthM, kMaxWaterDepthM, "m");
  }
  if (error.empty()) error = CheckRange(field, "ph", water.ph, kMinWaterPh, kMaxWaterPh, "");
  return error;
}

}  // namespace bathyray
