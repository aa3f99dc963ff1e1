#include "dynamics_client/actuators/fin.h"

#include <algorithm>
#include <cmath>

namespace bathyray {

double FinLiftCoefficient(const FinModel& fin, double alpha_rad) {
  const double alpha = fin.stall_angle_rad > 0.0
                           ? std::clamp(alpha_rad, -fin.stall_angle_rad, fin.stall_angle_rad)
                           : alpha_rad;
  return fin.lift_slope_per_rad * alpha;
}

Vector6d FinWrench(const FinModel& fin, double delta_rad, const Vector6d& nu_r_B,
                   double water_density_kgpm3) {
  const Eigen::Vector3d v_f =
      nu_r_B.head<3>() + nu_r_B.tail<3>().cross(fin.position_body_m);
  const double u_x = std::max(0.0, v_f.x());
  const double u_l = v_f.dot(fin.lift_direction_body);
  const double u_e2 = u_x * u_x + u_l * u_l;
  Vector6d wrench = Vector6d::Zero();
  if (u_e2 == 0.0) return wrench;
  const double alpha = fin.ignore_flow_incidence ? delta_rad : delta_rad - std::atan2(u_l, u_x);
  const double q_a = 0.5 * water_density_kgpm3 * fin.area_m2 * u_e2;
  const double c_l = FinLiftCoefficient(fin, alpha);
  const double alpha_drag = fin.stall_angle_rad > 0.0
                                ? std::clamp(alpha, -fin.stall_angle_rad, fin.stall_angle_rad)
                                : alpha;
  const Eigen::Vector3d force_B_n =
      q_a * (c_l * fin.lift_direction_body -
             fin.lift_slope_per_rad * alpha_drag * alpha_drag * Eigen::Vector3d::UnitX());
  wrench.head<3>() = force_B_n;
  wrench.tail<3>() = fin.position_body_m.cross(force_B_n);
  return wrench;
}

double SaturateFinAngle(const FinModel& fin, double commanded_rad) {
  return std::clamp(commanded_rad, -fin.max_angle_rad, fin.max_angle_rad);
}

double FinAngleRate(const FinModel& fin, double delta_rad, double commanded_rad) {
  const double rate = (commanded_rad - delta_rad) / fin.time_constant_s;
  return fin.max_rate_radps > 0.0 ? std::clamp(rate, -fin.max_rate_radps, fin.max_rate_radps)
                                  : rate;
}

}  // namespace bathyray
