#include "render_server/camera/jerlov_water.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <numbers>
#include <string>

namespace bathyray {
namespace {


struct JerlovRow {
  const char* name;
  // Kd at 600, 550, 475 nm (Jerlov 1976, Table XXVII), 1/m.
  double kd_600, kd_550, kd_475;
  // Scattering coefficient at 550 nm, 1/m (see header).
  double b_550;
};

constexpr std::array<JerlovRow, 10> kRows = {{
    {"I", 0.235, 0.063, 0.018, 0.017},
    {"IA", 0.240, 0.067, 0.025, 0.046},
    {"IB", 0.245, 0.072, 0.033, 0.072},
    {"II", 0.260, 0.089, 0.062, 0.195},
    {"III", 0.295, 0.120, 0.116, 0.387},
    {"1C", 0.300, 0.120, 0.170, 0.40},
    {"3C", 0.330, 0.190, 0.290, 0.65},
    {"5C", 0.400, 0.300, 0.430, 1.0},
    {"7C", 0.480, 0.460, 0.710, 1.5},
    {"9C", 0.600, 0.630, 1.230, 2.1},
}};

// Pure water absorption at 600, 550, 475 nm (Pope & Fry 1997), 1/m.
constexpr double kWaterAbsorption[3] = {0.2224, 0.0565, 0.0114};
constexpr double kWavelength_nm[3] = {600.0, 550.0, 475.0};
constexpr double kBackscatterRatio = 0.019;

}  // namespace

std::optional<JerlovWater> ParseJerlovWater(std::string_view name) {
  if (name.empty()) return JerlovWater::kIB;
  std::string upper(name);
  std::transform(upper.begin(), upper.end(), upper.begin(),
                 [](unsigned char ch) { return static_cast<char>(std::toupper(ch)); });
  for (size_t i = 0; i < kRows.size(); ++i) {
    if (upper == kRows[i].name) return static_cast<JerlovWater>(i);
  }
  return std::nullopt;
}

WaterOptics JerlovOptics(JerlovWater type) {
  const JerlovRow& row = kRows[static_cast<size_t>(type)];
  WaterOptics w;
  w.diffuse_attenuation_per_m = {row.kd_600, row.kd_550, row.kd_475};
  for (int ch = 0; ch < 3; ++ch) {
    const double b = row.b_550 * 550.0 / kWavelength_nm[ch];
    const double a = w.diffuse_attenuation_per_m[ch] / 1.0395 - kBackscatterRatio * b;
    w.scattering_per_m[ch] = b;
    w.absorption_per_m[ch] = std::max(a, kWaterAbsorption[ch]);
  }
  return w;
}

Eigen::Array3d SunIrradiance(const WaterOptics& water, double surface_irradiance,
                             double depth_m) {
  return surface_irradiance * (-water.diffuse_attenuation_per_m * std::max(depth_m, 0.0)).exp();
}

Eigen::Array3d VeilScattering(const WaterOptics& water, double surface_irradiance,
                              double camera_depth_m) {
  return kVeilFactor * water.scattering_per_m / std::numbers::pi *
         SunIrradiance(water, surface_irradiance, camera_depth_m);
}

Eigen::Array3d SunVeilRadiance(const WaterOptics& water, double surface_irradiance,
                               double camera_depth_m, double distance_m, double down_cosine) {
  const Eigen::Array3d k =
      (water.beam_attenuation_per_m() + water.diffuse_attenuation_per_m * down_cosine).max(1e-4);
  return VeilScattering(water, surface_irradiance, camera_depth_m) *
         (1.0 - (-k * distance_m).exp()) / k;
}

Eigen::Array3d SunLitRadiance(const WaterOptics& water, double surface_irradiance,
                              const Eigen::Array3d& albedo, double point_depth_m,
                              double up_cosine, double distance_m, double camera_depth_m,
                              double down_cosine) {
  const Eigen::Array3d c = water.beam_attenuation_per_m();
  const Eigen::Array3d e_sun =
      SunIrradiance(water, surface_irradiance, point_depth_m) * 0.5 * (1.0 + up_cosine);
  return albedo / std::numbers::pi * e_sun * (-c * distance_m).exp() +
         SunVeilRadiance(water, surface_irradiance, camera_depth_m, distance_m, down_cosine);
}

}  // namespace bathyray
