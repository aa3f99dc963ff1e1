#include "dynamics_client/sensors/internal/ahrs.h"

#include "dynamics_client/sensors/internal/spec_check.h"
#include "proto/random.h"

namespace bathyray {

AhrsSensor::AhrsSensor(const v1::AhrsSpec& spec, uint64_t seed)
    : inclinometer_(internal_sensors::MountPose(spec.has_mount_body(), spec.mount_body(),
                                                "ahrs.mount_body"),
                    spec.roll_pitch(), MixSeed(seed, 1), "ahrs.roll_pitch"),
      compass_(internal_sensors::MountPose(spec.has_mount_body(), spec.mount_body(),
                                           "ahrs.mount_body"),
               spec.yaw(), MixSeed(seed, 2), "ahrs.yaw") {}

bool AhrsSensor::Sample(const TrueMotion& motion, AhrsReading* out) {
  InclinometerReading attitude;
  CompassReading heading;
  out->t_s = motion.t_s;
  out->attitude_valid = inclinometer_.Sample(motion, &attitude);
  out->heading_valid = compass_.Sample(motion, &heading);
  out->roll_rad = attitude.roll_rad;
  out->pitch_rad = attitude.pitch_rad;
  out->yaw_rad = heading.yaw_rad;
  return out->attitude_valid && out->heading_valid;
}

void AhrsSensor::ForceDropout(bool on) {
  inclinometer_.ForceDropout(on);
  compass_.ForceDropout(on);
}

void AhrsSensor::ForceStuck(bool on) {
  inclinometer_.ForceStuck(on);
  compass_.ForceStuck(on);
}

}  // namespace bathyray
