// Strapdown IMU: 3-axis accelerometer and 3-axis gyroscope in the sensor frame S.
//
// The accelerometer measures specific force, the inertial acceleration minus gravity:
//   a_B = v'_B + w_B x v_B   (nu_dot_B are body-frame component rates; W is inertial)
//         [+ w'_B x r + w_B x (w_B x r)   with lever_arm_acceleration, r = p_BS_B]
//   f_S = R_BS^T (a_B - R_WB^T (0, 0, g))
// so a level IMU at rest reads f = (0, 0, -g) (FRD: the reaction to gravity points
// up, -z), and in free fall f = 0. The gyroscope measures w_S = R_BS^T w_B.
// Earth rotation is ignored (below low-cost gyro noise).
#pragma once

#include <cstdint>

#include <Eigen/Core>

#include "bathyray/v1/internal_sensors.pb.h"
#include "dynamics_client/sensors/internal/error_model.h"
#include "dynamics_client/sensors/internal/true_motion.h"
#include "proto/frames.h"

namespace bathyray {

struct ImuReading {
  double t_s = 0.0;
  bool accelerometer_valid = false;
  bool gyroscope_valid = false;
  // Specific force in S, m/s^2.
  Eigen::Vector3d f_S_mps2 = Eigen::Vector3d::Zero();
  // Angular velocity of S relative to W, in S, rad/s.
  Eigen::Vector3d w_S_radps = Eigen::Vector3d::Zero();
};

// Noise-free specific force at the mount, in S (the equation above), m/s^2.
Eigen::Vector3d TrueSpecificForce_S(const TrueMotion& motion, const RigidTransform& X_BS,
                                    bool lever_arm_acceleration);

class ImuSensor {
 public:
  // Throws std::invalid_argument naming "imu.FIELD" and the value.
  ImuSensor(const v1::ImuSpec& spec, uint64_t seed);
  // Returns true when both parts are valid (a part that is dropped keeps its flag false).
  bool Sample(const TrueMotion& motion, ImuReading* out);
  void ForceDropout(bool on);
  void ForceStuck(bool on);

 private:
  RigidTransform X_BS_;
  bool lever_arm_;
  ErrorModel accelerometer_;
  ErrorModel gyroscope_;
};

}  // namespace bathyray
