#include "dynamics_client/actuators/affine_thruster.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace bathyray {

double AffineThrust(const ThrusterModel& thruster, double n_rpm) {
  const double c_t = n_rpm >= 0.0 ? thruster.thrust_coeff_forward_n_per_rpm2
                                  : thruster.thrust_coeff_backward_n_per_rpm2;
  return c_t * std::abs(n_rpm) * n_rpm;
}

double AffineTorque(const ThrusterModel& thruster, double n_rpm) {
  const double c_q = n_rpm >= 0.0 ? thruster.torque_coeff_forward_nm_per_rpm2
                                  : thruster.torque_coeff_backward_nm_per_rpm2;
  return c_q * std::abs(n_rpm) * n_rpm;
}

double AffineRpmForThrust(const ThrusterModel& thruster, double thrust_n) {
  const double c_t = thrust_n >= 0.0 ? thruster.thrust_coeff_forward_n_per_rpm2
                                     : thruster.thrust_coeff_backward_n_per_rpm2;
  if (c_t <= 0.0) return 0.0;
  const double n_rpm = std::copysign(std::sqrt(std::abs(thrust_n) / c_t), thrust_n);
  return thruster.max_rpm > 0.0 ? std::clamp(n_rpm, -thruster.max_rpm, thruster.max_rpm)
                                : n_rpm;
}

Vector6d ThrusterWrenchFromThrust(const ThrusterModel& thruster, double thrust_n,
                                  double torque_nm) {
  const Eigen::Vector3d force_B_n = thrust_n * thruster.direction_body;
  Vector6d wrench;
  wrench.head<3>() = force_B_n;
  wrench.tail<3>() =
      thruster.position_body_m.cross(force_B_n) + torque_nm * thruster.torque_axis_body;
  return wrench;
}

Vector6d ThrusterWrench(const ThrusterModel& thruster, double rpm) {
  if (!std::isfinite(rpm)) {
    std::ostringstream os;
    os << "thruster " << thruster.name << ": rpm must be finite, got " << rpm;
    throw std::invalid_argument(os.str());
  }
  const double n_rpm =
      thruster.max_rpm > 0.0 ? std::clamp(rpm, -thruster.max_rpm, thruster.max_rpm) : rpm;
  return ThrusterWrenchFromThrust(thruster, AffineThrust(thruster, n_rpm),
                                  AffineTorque(thruster, n_rpm));
}

}  // namespace bathyray
