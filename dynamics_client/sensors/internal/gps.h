// GPS receiver: a fix only at the surface (radio does not penetrate sea water), when
// the antenna S is no deeper than max_fix_depth_m; then the north and east position
// of S in W, m, with the error model applied to each. Without a fix the sample is
// invalid (fix = false) and the error model does not advance, its bias random walk
// resuming over the whole gap at the next fix.
#pragma once

#include <cstdint>

#include "bathyray/v1/internal_sensors.pb.h"
#include "dynamics_client/sensors/internal/error_model.h"
#include "dynamics_client/sensors/internal/true_motion.h"
#include "proto/frames.h"

namespace bathyray {

struct GpsReading {
  double t_s = 0.0;
  bool valid = false;
  // The antenna was shallow enough for a fix (valid additionally needs no dropout).
  bool fix = false;
  double x_m = 0.0;  // north of W's origin
  double y_m = 0.0;  // east of W's origin
};

class GpsSensor {
 public:
  GpsSensor(const v1::GpsSpec& spec, uint64_t seed);
  bool Sample(const TrueMotion& motion, GpsReading* out);
  void ForceDropout(bool on) { error_.ForceDropout(on); }
  void ForceStuck(bool on) { error_.ForceStuck(on); }

 private:
  RigidTransform X_BS_;
  double max_fix_depth_m_;
  ErrorModel error_;
};

}  // namespace bathyray
