#include "dynamics_client/sensors/internal/compass.h"

#include "dynamics_client/sensors/internal/inclinometer.h"
#include "dynamics_client/sensors/internal/spec_check.h"

namespace bathyray {

CompassSensor::CompassSensor(const v1::CompassSpec& spec, uint64_t seed)
    : CompassSensor(internal_sensors::MountPose(spec.has_mount_body(), spec.mount_body(),
                                                "compass.mount_body"),
                    spec.error(), seed, "compass.error") {}

CompassSensor::CompassSensor(const RigidTransform& X_BS, const v1::ErrorModelSpec& error,
                             uint64_t seed, std::string_view error_field)
    : X_BS_(X_BS), error_(error, 1, seed, error_field) {}

bool CompassSensor::Sample(const TrueMotion& motion, CompassReading* out) {
  const Eigen::Quaterniond q_WS = motion.q_WB * Eigen::Quaterniond(X_BS_.linear());
  double yaw_rad = RollPitchYawFromQuaternion(q_WS).yaw_rad;
  out->t_s = motion.t_s;
  out->valid = error_.Apply(motion.t_s, std::span<double>(&yaw_rad, 1));
  out->yaw_rad = WrapAngleRad(yaw_rad);
  return out->valid;
}

}  // namespace bathyray
