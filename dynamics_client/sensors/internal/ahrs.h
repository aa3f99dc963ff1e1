// Attitude and heading reference system: an inclinometer (roll, pitch) and a compass
// (yaw) sharing one mount, each with its own error model (an AHRS's heading is usually
// worse than its attitude). Valid when both parts are.
#pragma once

#include <cstdint>

#include "bathyray/v1/internal_sensors.pb.h"
#include "dynamics_client/sensors/internal/compass.h"
#include "dynamics_client/sensors/internal/inclinometer.h"

namespace bathyray {

struct AhrsReading {
  double t_s = 0.0;
  bool attitude_valid = false;
  bool heading_valid = false;
  double roll_rad = 0.0;
  double pitch_rad = 0.0;
  double yaw_rad = 0.0;
};

class AhrsSensor {
 public:
  AhrsSensor(const v1::AhrsSpec& spec, uint64_t seed);
  bool Sample(const TrueMotion& motion, AhrsReading* out);
  void ForceDropout(bool on);
  void ForceStuck(bool on);

 private:
  InclinometerSensor inclinometer_;
  CompassSensor compass_;
};

}  // namespace bathyray
