#include "dynamics_client/actuators/bilinear_thruster.h"

#include <algorithm>
#include <cmath>

namespace bathyray {

double BilinearThrust(const ThrusterModel& thruster, double n_rpm, double axial_speed_mps) {
  const bool forward = n_rpm >= 0.0;
  const double c = forward ? thruster.thrust_coeff_forward_n_per_rpm2
                           : thruster.thrust_coeff_backward_n_per_rpm2;
  const double c_v = forward ? thruster.bilinear.speed_coeff_forward_n_per_rpm_mps
                             : thruster.bilinear.speed_coeff_backward_n_per_rpm_mps;
  return c * std::abs(n_rpm) * n_rpm - c_v * std::abs(n_rpm) * axial_speed_mps;
}

double BilinearTorque(const ThrusterModel& thruster, double n_rpm, double axial_speed_mps) {
  const bool forward = n_rpm >= 0.0;
  const double c = forward ? thruster.torque_coeff_forward_nm_per_rpm2
                           : thruster.torque_coeff_backward_nm_per_rpm2;
  const double c_v = forward ? thruster.bilinear.torque_speed_coeff_forward_nm_per_rpm_mps
                             : thruster.bilinear.torque_speed_coeff_backward_nm_per_rpm_mps;
  return c * std::abs(n_rpm) * n_rpm - c_v * std::abs(n_rpm) * axial_speed_mps;
}

double BilinearRpmForThrust(const ThrusterModel& thruster, double thrust_n,
                            double axial_speed_mps) {
  // n = s m with m = |n| >= 0 and s the sign of the thrust:
  //   s c m^2 - c_v m v = T  <=>  c m^2 - s c_v v m - |T| = 0.
  const bool forward = thrust_n >= 0.0;
  const double s = forward ? 1.0 : -1.0;
  const double c = forward ? thruster.thrust_coeff_forward_n_per_rpm2
                           : thruster.thrust_coeff_backward_n_per_rpm2;
  const double c_v = forward ? thruster.bilinear.speed_coeff_forward_n_per_rpm_mps
                             : thruster.bilinear.speed_coeff_backward_n_per_rpm_mps;
  if (c <= 0.0) return 0.0;
  const double b = s * c_v * axial_speed_mps;
  const double discriminant = b * b + 4.0 * c * std::abs(thrust_n);
  const double m = (b + std::sqrt(discriminant)) / (2.0 * c);
  const double n_rpm = s * std::max(0.0, m);
  return thruster.max_rpm > 0.0 ? std::clamp(n_rpm, -thruster.max_rpm, thruster.max_rpm)
                                : n_rpm;
}

}  // namespace bathyray
