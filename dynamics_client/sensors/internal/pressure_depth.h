// Pressure / depth sensor: hydrostatic pressure at the sensor S,
//   p = p_atm + rho g max(z_S, 0)       (z_S depth of S in W, positive down),
// reported as absolute pressure (Pa) or as the depth a gauge derives from it,
//   depth = (p - p_atm) / (rho_assumed g) = (rho / rho_assumed) max(z_S, 0),
// so a gauge calibrated for the wrong water density has a scale error. The error model
// acts in the output unit.
#pragma once

#include <cstdint>

#include "bathyray/v1/internal_sensors.pb.h"
#include "dynamics_client/sensors/internal/error_model.h"
#include "dynamics_client/sensors/internal/true_motion.h"
#include "proto/frames.h"

namespace bathyray {

inline constexpr double kStandardAtmospherePa = 101325.0;

struct PressureDepthReading {
  double t_s = 0.0;
  bool valid = false;
  // Depth of S, m, or absolute pressure, Pa, as the spec's output says.
  double value = 0.0;
};

class PressureDepthSensor {
 public:
  PressureDepthSensor(const v1::PressureDepthSpec& spec, uint64_t seed);
  bool Sample(const TrueMotion& motion, PressureDepthReading* out);
  void ForceDropout(bool on) { error_.ForceDropout(on); }
  void ForceStuck(bool on) { error_.ForceStuck(on); }
  v1::PressureDepthSpec::Output output() const { return output_; }

 private:
  RigidTransform X_BS_;
  v1::PressureDepthSpec::Output output_;
  double assumed_density_kgpm3_;  // 0: the true density
  double atmospheric_pa_;
  ErrorModel error_;
};

}  // namespace bathyray
