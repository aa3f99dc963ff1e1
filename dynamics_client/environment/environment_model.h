// The immutable environment of a run (from a validated EnvironmentSpec): water density
// and the parameters of the ocean current. Shared read-only; the evolving current is
// OceanCurrent (ocean_current.h).
//
// Frames and units: W is local NED; the current is horizontal, SI units, angles in rad.
#pragma once

#include <vector>

#include "bathyray/v1/environment.pb.h"

namespace bathyray {

inline constexpr double kDefaultWaterDensityKgpm3 = 1026.0;

struct CurrentProfileSample {
  double depth_m = 0.0;
  double speed_factor = 1.0;
};

struct CurrentModel {
  double speed_mps = 0.0;
  // Direction the water flows towards, rad clockwise from north (NED x towards y).
  double direction_rad = 0.0;
  // Gauss-Markov deviations x' + mu x = w; sigma in unit / sqrt(s).
  double speed_mu_per_s = 0.0;
  double speed_sigma_mps_per_sqrt_s = 0.0;
  double speed_min_mps = 0.0;
  double speed_max_mps = 0.0;  // 0 = unbounded above
  double direction_mu_per_s = 0.0;
  double direction_sigma_rad_per_sqrt_s = 0.0;
  std::vector<CurrentProfileSample> profile;  // empty = uniform with depth
};

struct EnvironmentModel {
  double water_density_kgpm3 = kDefaultWaterDensityKgpm3;
  CurrentModel current;
};

// Validates and converts. Throws std::invalid_argument naming the field and value
// (e.g. "current.speed_mu_per_s must be finite and >= 0, got -1") when: density is not
// 0 or in (900, 1100]; a speed, bound, mu or sigma is negative or non-finite; sigma > 0
// with speed_max_mps not 0 and not > speed_min_mps, or speed_mps outside the bounds;
// profile depths are not strictly increasing or a factor is negative.
EnvironmentModel MakeEnvironmentModel(const v1::EnvironmentSpec& spec);

}  // namespace bathyray
