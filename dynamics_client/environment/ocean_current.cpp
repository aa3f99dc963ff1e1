#include "dynamics_client/environment/ocean_current.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "proto/checks.h"

namespace bathyray {
namespace {

// One exact Ornstein-Uhlenbeck step of x' = -mu x + w, intensity sigma^2.
double GaussMarkovStep(double x, double mu, double sigma, double h, SplitMix64* rng) {
  if (sigma == 0.0) return mu == 0.0 ? x : x * std::exp(-mu * h);
  const double n = rng->NextGaussian();
  if (mu == 0.0) return x + sigma * std::sqrt(h) * n;
  const double phi = std::exp(-mu * h);
  return phi * x + sigma * std::sqrt((1.0 - phi * phi) / (2.0 * mu)) * n;
}

}  // namespace

OceanCurrent::OceanCurrent(const CurrentModel& model, uint64_t seed)
    : model_(&model), rng_(MixSeed(seed, 0x0CEA4C022E47ull)) {}

void OceanCurrent::Step(double dt_s) {
  RequirePositive(dt_s, "OceanCurrent::Step: dt_s");
  const CurrentModel& m = *model_;
  speed_deviation_mps_ = GaussMarkovStep(speed_deviation_mps_, m.speed_mu_per_s,
                                         m.speed_sigma_mps_per_sqrt_s, dt_s, &rng_);
  const double hi = m.speed_max_mps > 0.0 ? m.speed_max_mps : INFINITY;
  speed_deviation_mps_ =
      std::clamp(m.speed_mps + speed_deviation_mps_, m.speed_min_mps, hi) - m.speed_mps;
  direction_deviation_rad_ = GaussMarkovStep(direction_deviation_rad_, m.direction_mu_per_s,
                                             m.direction_sigma_rad_per_sqrt_s, dt_s, &rng_);
}

double OceanCurrent::ProfileFactor(double depth_m) const {
  const auto& p = model_->profile;
  if (p.empty()) return 1.0;
  if (depth_m <= p.front().depth_m) return p.front().speed_factor;
  if (depth_m >= p.back().depth_m) return p.back().speed_factor;
  for (std::size_t i = 1; i < p.size(); ++i) {
    if (depth_m <= p[i].depth_m) {
      const double t = (depth_m - p[i - 1].depth_m) / (p[i].depth_m - p[i - 1].depth_m);
      return p[i - 1].speed_factor + t * (p[i].speed_factor - p[i - 1].speed_factor);
    }
  }
  return p.back().speed_factor;
}

Eigen::Vector3d OceanCurrent::VelocityAt_W_mps(double depth_m) const {
  const double v = speed_mps() * ProfileFactor(depth_m);
  const double beta = direction_rad();
  return {v * std::cos(beta), v * std::sin(beta), 0.0};
}

}  // namespace bathyray
