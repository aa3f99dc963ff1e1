#include "dynamics_client/actuators/thruster_model1.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "dynamics_client/actuators/affine_thruster.h"

namespace bathyray {

double Model1OmegaDot(const ThrusterModel& thruster, double omega_radps, double torque_nm) {
  return thruster.model1.beta_per_kgm2 * torque_nm -
         thruster.model1.alpha_per_rad * omega_radps * std::abs(omega_radps);
}

double Model1SteadyOmega(const ThrusterModel& thruster, double torque_nm) {
  const double w2 = thruster.model1.beta_per_kgm2 * torque_nm / thruster.model1.alpha_per_rad;
  return std::copysign(std::sqrt(std::abs(w2)), w2);
}

double Model1TorqueForThrust(const ThrusterModel& thruster, double thrust_n) {
  ThrusterModel unlimited = thruster;
  unlimited.max_rpm = 0.0;
  const double omega = AffineRpmForThrust(unlimited, thrust_n) * std::numbers::pi / 30.0;
  const double q = thruster.model1.alpha_per_rad * omega * std::abs(omega) /
                   thruster.model1.beta_per_kgm2;
  const double q_max = thruster.model1.max_torque_nm;
  return q_max > 0.0 ? std::clamp(q, -q_max, q_max) : q;
}

}  // namespace bathyray
