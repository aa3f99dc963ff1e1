#include "dynamics_client/sensors/internal/imu.h"

#include <span>

#include "dynamics_client/sensors/internal/spec_check.h"

namespace bathyray {

Eigen::Vector3d TrueSpecificForce_S(const TrueMotion& motion, const RigidTransform& X_BS,
                                    bool lever_arm_acceleration) {
  const Eigen::Vector3d v_B = motion.nu_B.head<3>();
  const Eigen::Vector3d w_B = motion.nu_B.tail<3>();
  Eigen::Vector3d a_B = motion.nu_dot_B.head<3>() + w_B.cross(v_B);
  if (lever_arm_acceleration) {
    const Eigen::Vector3d r_B = X_BS.translation();
    const Eigen::Vector3d w_dot_B = motion.nu_dot_B.tail<3>();
    a_B += w_dot_B.cross(r_B) + w_B.cross(w_B.cross(r_B));
  }
  const Eigen::Vector3d g_B =
      motion.q_WB.conjugate() * Eigen::Vector3d(0.0, 0.0, motion.gravity_mps2);
  return X_BS.linear().transpose() * (a_B - g_B);
}

ImuSensor::ImuSensor(const v1::ImuSpec& spec, uint64_t seed)
    : X_BS_(internal_sensors::MountPose(spec.has_mount_body(), spec.mount_body(),
                                        "imu.mount_body")),
      lever_arm_(spec.lever_arm_acceleration()),
      accelerometer_(spec.accelerometer(), 3, MixSeed(seed, 1), "imu.accelerometer"),
      gyroscope_(spec.gyroscope(), 3, MixSeed(seed, 2), "imu.gyroscope") {}

bool ImuSensor::Sample(const TrueMotion& motion, ImuReading* out) {
  out->t_s = motion.t_s;
  out->f_S_mps2 = TrueSpecificForce_S(motion, X_BS_, lever_arm_);
  out->w_S_radps = X_BS_.linear().transpose() * motion.nu_B.tail<3>();
  out->accelerometer_valid =
      accelerometer_.Apply(motion.t_s, std::span<double>(out->f_S_mps2.data(), 3));
  out->gyroscope_valid = gyroscope_.Apply(motion.t_s, std::span<double>(out->w_S_radps.data(), 3));
  return out->accelerometer_valid && out->gyroscope_valid;
}

void ImuSensor::ForceDropout(bool on) {
  accelerometer_.ForceDropout(on);
  gyroscope_.ForceDropout(on);
}

void ImuSensor::ForceStuck(bool on) {
  accelerometer_.ForceStuck(on);
  gyroscope_.ForceStuck(on);
}

}  // namespace bathyray
