// Velocimeter (SubSim): speed of the sensor S relative to the water along S's +x axis,
//   u_S = e_x . R_BS^T (v_B + w_B x r - R_WB^T v_c,W),   r = p_BS_B,
// e.g. an electromagnetic or paddle-wheel log. m/s.
#pragma once

#include <cstdint>

#include "bathyray/v1/internal_sensors.pb.h"
#include "dynamics_client/sensors/internal/error_model.h"
#include "dynamics_client/sensors/internal/true_motion.h"
#include "proto/frames.h"

namespace bathyray {

struct VelocimeterReading {
  double t_s = 0.0;
  bool valid = false;
  double speed_mps = 0.0;
};

class VelocimeterSensor {
 public:
  VelocimeterSensor(const v1::VelocimeterSpec& spec, uint64_t seed);
  bool Sample(const TrueMotion& motion, VelocimeterReading* out);
  void ForceDropout(bool on) { error_.ForceDropout(on); }
  void ForceStuck(bool on) { error_.ForceStuck(on); }

 private:
  RigidTransform X_BS_;
  ErrorModel error_;
};

}  // namespace bathyray
