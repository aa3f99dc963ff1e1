#include "dynamics_client/sensors/internal/inclinometer.h"

#include <array>
#include <cmath>
#include <numbers>
#include <string>

#include "dynamics_client/sensors/internal/spec_check.h"

namespace bathyray {

double WrapAngleRad(double angle_rad) {
  double wrapped = std::remainder(angle_rad, 2.0 * std::numbers::pi);
  if (wrapped <= -std::numbers::pi) wrapped += 2.0 * std::numbers::pi;
  return wrapped;
}

InclinometerSensor::InclinometerSensor(const v1::InclinometerSpec& spec, uint64_t seed)
    : InclinometerSensor(internal_sensors::MountPose(spec.has_mount_body(), spec.mount_body(),
                                                     "inclinometer.mount_body"),
                         spec.error(), seed, "inclinometer.error") {}

InclinometerSensor::InclinometerSensor(const RigidTransform& X_BS, const v1::ErrorModelSpec& error,
                                       uint64_t seed, std::string_view error_field)
    : X_BS_(X_BS), error_(error, 2, seed, error_field) {}

bool InclinometerSensor::Sample(const TrueMotion& motion, InclinometerReading* out) {
  const Eigen::Quaterniond q_WS = motion.q_WB * Eigen::Quaterniond(X_BS_.linear());
  const RollPitchYaw rpy = RollPitchYawFromQuaternion(q_WS);
  std::array<double, 2> values = {rpy.roll_rad, rpy.pitch_rad};
  out->t_s = motion.t_s;
  out->valid = error_.Apply(motion.t_s, values);
  out->roll_rad = WrapAngleRad(values[0]);
  out->pitch_rad = values[1];
  return out->valid;
}

}  // namespace bathyray
