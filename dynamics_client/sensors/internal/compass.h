// Magnetic compass: heading of the sensor frame S, the ZYX yaw of R_WS = R_WB R_BS
// measured from north (W's x) towards east, rad, wrapped to (-pi, pi] after the error
// model. NEPTUNE §VI.A cites compass models with a bias and Gaussian white noise; a
// constant deviation is the error model's bias.
#pragma once

#include <cstdint>
#include <string_view>

#include "bathyray/v1/internal_sensors.pb.h"
#include "dynamics_client/sensors/internal/error_model.h"
#include "dynamics_client/sensors/internal/true_motion.h"
#include "proto/frames.h"

namespace bathyray {

struct CompassReading {
  double t_s = 0.0;
  bool valid = false;
  double yaw_rad = 0.0;
};

class CompassSensor {
 public:
  CompassSensor(const v1::CompassSpec& spec, uint64_t seed);
  // The part of an AHRS: mount already validated, error_field names the error spec.
  CompassSensor(const RigidTransform& X_BS, const v1::ErrorModelSpec& error, uint64_t seed,
                std::string_view error_field);
  bool Sample(const TrueMotion& motion, CompassReading* out);
  void ForceDropout(bool on) { error_.ForceDropout(on); }
  void ForceStuck(bool on) { error_.ForceStuck(on); }

 private:
  RigidTransform X_BS_;
  ErrorModel error_;
};

}  // namespace bathyray
