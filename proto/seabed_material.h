// Seabed materials and their backscatter under Lambert's law.
//
// Lambert's law: the backscattering cross-section per unit area per unit solid angle is
// mu sin(grazing_in) sin(grazing_out); for monostatic sonar both angles are the grazing
// angle, so BS = 10 log10(mu) + 10 log10(sin^2(grazing)) dB re 1 m^2/(m^2 sr). It fits
// measured seabed backscatter reasonably between about 5 and 60 degrees grazing and misses
// the specular peak near normal incidence.
//
// Thread safety: pure functions. Nothing here throws or allocates.
#pragma once

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <string>
#include <string_view>

namespace bathyray {

enum class SeabedMaterial { kMud, kSand, kGravel, kRock, kObject };

// "mud", "sand", "gravel", "rock", "object", in any letter case; "" is sand (the terrain
// default of scene.proto). The man-made materials "steel", "iron", "aluminium", "metal",
// "concrete", "rubber", "plastic", "wood" are "object". nullopt for any other name:
// scenes naming one are refused (scene_builder.h).
std::optional<SeabedMaterial> ParseSeabedMaterial(std::string_view name);

// Every name ParseSeabedMaterial accepts, comma separated, for error messages.
std::string KnownMaterialNames();

// The lower-case name ParseSeabedMaterial accepts.
std::string_view MaterialName(SeabedMaterial material);

// Lambert coefficient 10 log10(mu), dB. Representative high-frequency (tens to hundreds
// of kHz) values, ordered mud < sand < gravel < rock < object:
//   mud -38, sand -29, gravel -24, rock -18 dB. Seabed backscatter at oblique incidence
//   spans roughly -40 dB (soft mud) to -10 dB (rough rock) in the APL-UW High-Frequency
//   Ocean Environmental Acoustic Models Handbook (APL-UW TR 9407, 1994), Jackson &
//   Richardson, High-Frequency Seafloor Acoustics (Springer 2007) and Lurton, An
//   Introduction to Underwater Acoustics (2nd ed., Springer 2010, ch. 3); the sand value
//   is close to Mackenzie's classic deep-sea -27 dB (JASA 33, 1498, 1961), and the 20 dB
//   from mud to rock is of the order of the 25 dB measured from clay to rock at 48 kHz
//   ("Bottom backscattering near grazing incidence in shallow water", JASA 44(6), 1713,
//   1968). Real seabeds scatter several dB about these.
//   object -12 dB: a hard (metal, concrete) target, brighter than any sediment.
constexpr double LambertCoefficientDb(SeabedMaterial material) {
  switch (material) {
    case SeabedMaterial::kMud:
      return -38.0;
    case SeabedMaterial::kSand:
      return -29.0;
    case SeabedMaterial::kGravel:
      return -24.0;
    case SeabedMaterial::kRock:
      return -18.0;
    case SeabedMaterial::kObject:
      return -12.0;
  }
  return -29.0;
}

// Grazing angles below this (including negative ones and NaN) are raised to it, so
// backscatter stays finite at grazing incidence: 1 mrad is 60 dB below Lambert's mu.
inline constexpr double kMinGrazingAngleRad = 1e-3;

// Backscattering strength, dB re 1 m^2/(m^2 sr), at grazing_angle_rad (angle between the
// ray and the surface, pi/2 at normal incidence): 10 log10(mu) + 20 log10(sin(grazing)),
// with grazing clamped to [kMinGrazingAngleRad, pi/2].
inline double BackscatterStrengthDb(SeabedMaterial material, double grazing_angle_rad) {
  constexpr double kHalfPi = std::numbers::pi / 2;
  double grazing = grazing_angle_rad;
  if (!(grazing > kMinGrazingAngleRad)) grazing = kMinGrazingAngleRad;
  grazing = std::min(grazing, kHalfPi);
  return LambertCoefficientDb(material) + 20.0 * std::log10(std::sin(grazing));
}

}  // namespace bathyray
