// Inclinometer (SubSim): roll and pitch of the sensor frame S relative to the local
// level, the ZYX Euler angles of R_WS = R_WB R_BS (proto/frames.h). After the error
// model, roll is wrapped to (-pi, pi].
#pragma once

#include <cstdint>

#include "bathyray/v1/internal_sensors.pb.h"
#include "dynamics_client/sensors/internal/error_model.h"
#include "dynamics_client/sensors/internal/true_motion.h"
#include "proto/frames.h"

namespace bathyray {

struct InclinometerReading {
  double t_s = 0.0;
  bool valid = false;
  double roll_rad = 0.0;
  double pitch_rad = 0.0;
};

// Wraps an angle to (-pi, pi].
double WrapAngleRad(double angle_rad);

class InclinometerSensor {
 public:
  InclinometerSensor(const v1::InclinometerSpec& spec, uint64_t seed);
  // The part of an AHRS: mount already validated, error_field names the error spec.
  InclinometerSensor(const RigidTransform& X_BS, const v1::ErrorModelSpec& error, uint64_t seed,
                     std::string_view error_field);
  bool Sample(const TrueMotion& motion, InclinometerReading* out);
  void ForceDropout(bool on) { error_.ForceDropout(on); }
  void ForceStuck(bool on) { error_.ForceStuck(on); }

 private:
  RigidTransform X_BS_;
  ErrorModel error_;
};

}  // namespace bathyray
