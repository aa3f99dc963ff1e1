#include "dynamics_client/sensors/internal/velocimeter.h"

#include <span>

#include "dynamics_client/sensors/internal/mount_kinematics.h"
#include "dynamics_client/sensors/internal/spec_check.h"

namespace bathyray {

VelocimeterSensor::VelocimeterSensor(const v1::VelocimeterSpec& spec, uint64_t seed)
    : X_BS_(internal_sensors::MountPose(spec.has_mount_body(), spec.mount_body(),
                                        "velocimeter.mount_body")),
      error_(spec.error(), 1, seed, "velocimeter.error") {}

bool VelocimeterSensor::Sample(const TrueMotion& motion, VelocimeterReading* out) {
  double speed_mps = ComputeMountedMotion(motion, X_BS_).v_rel_S_mps.x();
  out->t_s = motion.t_s;
  out->valid = error_.Apply(motion.t_s, std::span<double>(&speed_mps, 1));
  out->speed_mps = speed_mps;
  return out->valid;
}

}  // namespace bathyray
