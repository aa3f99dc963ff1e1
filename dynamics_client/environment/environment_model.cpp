#include "dynamics_client/environment/environment_model.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "proto/checks.h"
#include "proto/units.h"

namespace bathyray {

EnvironmentModel MakeEnvironmentModel(const v1::EnvironmentSpec& spec) {
  EnvironmentModel env;
  const double rho = spec.water_density_kgpm3();
  if (rho != 0.0) {
    if (!(rho > 900.0 && rho <= 1100.0)) {
      ThrowInvalidArgument("water_density_kgpm3 must be 0 (1026) or in (900, 1100], got ", rho);
    }
    env.water_density_kgpm3 = rho;
  }
  const v1::CurrentSpec& c = spec.current();
  CurrentModel& m = env.current;
  m.speed_mps = RequireNonNegative(c.speed_mps(), "current.speed_mps");
  m.direction_rad = RequireFinite(c.direction_deg(), "current.direction_deg") * kDegToRad;
  m.speed_mu_per_s = RequireNonNegative(c.speed_mu_per_s(), "current.speed_mu_per_s");
  m.speed_sigma_mps_per_sqrt_s =
      RequireNonNegative(c.speed_sigma_mps_per_sqrt_s(), "current.speed_sigma_mps_per_sqrt_s");
  m.speed_min_mps = RequireNonNegative(c.speed_min_mps(), "current.speed_min_mps");
  m.speed_max_mps = RequireNonNegative(c.speed_max_mps(), "current.speed_max_mps");
  if (m.speed_max_mps != 0.0 && !(m.speed_max_mps > m.speed_min_mps)) {
    ThrowInvalidArgument("current.speed_max_mps must be 0 (unbounded) or > speed_min_mps (",
                         m.speed_min_mps, "), got ", m.speed_max_mps);
  }
  if (m.speed_mps < m.speed_min_mps ||
      (m.speed_max_mps != 0.0 && m.speed_mps > m.speed_max_mps)) {
    ThrowInvalidArgument("current.speed_mps must be within [speed_min_mps, speed_max_mps] = [",
                         m.speed_min_mps, ", ", m.speed_max_mps, "], got ", m.speed_mps);
  }
  m.direction_mu_per_s = RequireNonNegative(c.direction_mu_per_s(), "current.direction_mu_per_s");
  m.direction_sigma_rad_per_sqrt_s = RequireNonNegative(c.direction_sigma_deg_per_sqrt_s(),
                                                        "current.direction_sigma_deg_per_sqrt_s") *
                                     kDegToRad;
  for (int i = 0; i < c.profile_size(); ++i) {
    const std::string path = "current.profile[" + std::to_string(i) + "]";
    const double depth = c.profile(i).depth_m();
    RequireFinite(depth, path + ".depth_m");
    if (i > 0 && !(depth > c.profile(i - 1).depth_m())) {
      ThrowInvalidArgument(path, ".depth_m must be greater than the previous depth (",
                           c.profile(i - 1).depth_m(), "), got ", depth);
    }
    m.profile.push_back(
        {depth, RequireNonNegative(c.profile(i).speed_factor(), path + ".speed_factor")});
  }
  return env;
}

}  // namespace bathyray
