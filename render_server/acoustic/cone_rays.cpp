#include "render_server/acoustic/cone_rays.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "proto/random.h"

namespace bathyray {

void GenerateConeRays(double cone_half_angle_rad, uint32_t ray_count, uint64_t seed,
                      std::vector<Eigen::Vector3f>* directions_S) {
  directions_S->resize(ray_count);
  if (ray_count == 0) return;
  (*directions_S)[0] = Eigen::Vector3f::UnitX();
  if (ray_count == 1) return;

  constexpr double kGoldenAngle = 2.399963229728653;  // pi (3 - sqrt 5)
  // cos and sin of the spiral's steps i * kGoldenAngle depend on i only: kept per thread
  // and grown on demand, so a ping takes one sincos (its phase) rather than one per ray.
  thread_local std::vector<Eigen::Vector2d> steps;  // (cos, sin) of i * kGoldenAngle
  while (steps.size() < ray_count) {
    const double step = kGoldenAngle * static_cast<double>(steps.size());
    steps.emplace_back(std::cos(step), std::sin(step));
  }
  SplitMix64 rng(seed);
  const double phase = 2.0 * std::numbers::pi * rng.NextUniform();
  const double cos_phase = std::cos(phase), sin_phase = std::sin(phase);
  const double one_minus_cos = 1.0 - std::cos(cone_half_angle_rad);
  const double slices = static_cast<double>(ray_count - 1);
  for (uint32_t i = 1; i < ray_count; ++i) {
    // Equal solid angle per ray: cos(theta) uniform over the cap.
    const double u = (static_cast<double>(i - 1) + rng.NextUniform()) / slices;
    const double cos_theta = 1.0 - u * one_minus_cos;
    const double sin_theta = std::sqrt(std::max(0.0, 1.0 - cos_theta * cos_theta));
    // Azimuth phase + i * kGoldenAngle, by angle addition.
    const Eigen::Vector2d& step = steps[i];
    const double cos_azimuth = cos_phase * step.x() - sin_phase * step.y();
    const double sin_azimuth = sin_phase * step.x() + cos_phase * step.y();
    (*directions_S)[i] = Eigen::Vector3f(static_cast<float>(cos_theta),
                                         static_cast<float>(sin_theta * cos_azimuth),
                                         static_cast<float>(sin_theta * sin_azimuth));
  }
}

}  // namespace bathyray
