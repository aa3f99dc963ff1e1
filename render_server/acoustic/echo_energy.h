// The sonar equation for one ray, in linear units so that a ping takes no logarithm
// or power per ray:
//   I = SL * r^-4 * 10^(-2 alpha r / 10) * mu sin^2(g) * (r^2 dOmega / sin g) * gain
//     = SL mu dOmega gain sin(g) exp(-k r) / r^2,   k = 2 alpha ln(10) / 10,
// which equals DbToIntensity(EchoLevelDb(SL, TwoWayTransmissionLossDb(r), BS(g), A,
// gain_db)) with the same clamps (r >= kMinSonarRangeM, g >= kMinGrazingAngleRad); a
// test holds the two together.
#pragma once

#include <algorithm>
#include <cmath>
#include <span>
#include <vector>

#include "proto/seabed_material.h"
#include "render_server/acoustic/sonar_equation.h"
#include "render_server/acoustic/sonar_signal.h"

namespace bathyray {

class EchoEnergy {
 public:
  // mu_linear: reused storage for the per-geometry Lambert coefficients.
  EchoEnergy(const SonarSignal& signal, std::span<const SeabedMaterial> materials,
             std::vector<double>* mu_linear)
      : source_intensity_(DbToIntensity(signal.source_level_db)),
        absorption_per_m_(2.0 * signal.absorption_db_per_m * std::log(10.0) / 10.0),
        min_sin_grazing_(std::sin(kMinGrazingAngleRad)),
        mu_(mu_linear) {
    mu_linear->clear();
    for (SeabedMaterial m : materials) {
      mu_linear->push_back(DbToIntensity(LambertCoefficientDb(m)));
    }
  }

  // Echo intensity (re 1 uPa^2) of a ray that travelled path_m and met the surface of
  // geometry `geometry` at sin(grazing) = sin_grazing, carrying solid angle
  // solid_angle_sr and linear two-way beam gain gain.
  double Intensity(double path_m, double sin_grazing, double solid_angle_sr, double gain,
                   uint32_t geometry) const {
    const double r = std::max(path_m, kMinSonarRangeM);
    const double s = std::clamp(sin_grazing, min_sin_grazing_, 1.0);
    return source_intensity_ * (*mu_)[geometry] * solid_angle_sr * gain * s *
           std::exp(-absorption_per_m_ * r) / (r * r);
  }

 private:
  double source_intensity_;
  double absorption_per_m_;
  double min_sin_grazing_;
  const std::vector<double>* mu_;
};

}  // namespace bathyray
