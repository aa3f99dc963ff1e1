#include "dynamics_client/dynamics/hull.h"

#include <array>
#include <cmath>
#include <numbers>

#include "dynamics_client/actuators/thrust_lookup_table.h"

namespace bathyray {

SpheroidMassProperties ComputeSpheroidMassProperties(double length_m, double diameter_m,
                                                     double density_kgpm3,
                                                     double roll_added_inertia_ratio) {
  const double a = 0.5 * length_m;
  const double b = 0.5 * diameter_m;
  SpheroidMassProperties out;
  const double m = 4.0 / 3.0 * std::numbers::pi * density_kgpm3 * a * b * b;
  out.mass_kg = m;
  const double i_x = 0.4 * m * b * b;
  const double i_y = 0.2 * m * (a * a + b * b);
  out.inertia_cg_kgm2 = {i_x, i_y, i_y};
  const double e = std::sqrt(1.0 - (b / a) * (b / a));
  const double log_term = std::log((1.0 + e) / (1.0 - e));
  const double alpha_0 = 2.0 * (1.0 - e * e) / (e * e * e) * (0.5 * log_term - e);
  const double beta_0 = 1.0 / (e * e) - (1.0 - e * e) / (2.0 * e * e * e) * log_term;
  const double k1 = alpha_0 / (2.0 - alpha_0);
  const double k2 = beta_0 / (2.0 - beta_0);
  const double k_prime = std::pow(e, 4) * (beta_0 - alpha_0) /
                         ((2.0 - e * e) * (2.0 * e * e - (2.0 - e * e) * (beta_0 - alpha_0)));
  out.added_mass_diagonal << m * k1, m * k2, m * k2, roll_added_inertia_ratio * i_x,
      k_prime * i_y, k_prime * i_y;
  return out;
}

double HoernerCrossFlowCoefficient(double beam_m, double draft_m) {
  static constexpr std::array<double, 20> kRatio = {
      0.0109, 0.1766, 0.3530, 0.4519, 0.4728, 0.4929, 0.4933, 0.5585, 0.6464, 0.8336,
      0.9880, 1.3081, 1.6392, 1.8600, 2.3129, 2.6000, 3.0088, 3.4508, 3.7379, 4.0031};
  static constexpr std::array<double, 20> kCd = {
      1.9661, 1.9657, 1.8976, 1.7872, 1.5837, 1.2786, 1.2108, 1.0836, 0.9986, 0.8796,
      0.8284, 0.7599, 0.6914, 0.6571, 0.6307, 0.5962, 0.5868, 0.5859, 0.5599, 0.5593};
  return InterpolateClamped(kRatio, kCd, beam_m / (2.0 * draft_m));
}

namespace {

// sum_k |a + b x_k| (a + b x_k) and sum_k x_k |a + b x_k| (a + b x_k) over the stations
// x_k = -L/2 + k dx, k = 0..n. Where a + b x keeps one sign over the hull the sums are
// closed-form (sum x_k = sum x_k^3 = 0 by symmetry); otherwise summed station by station.
void StripSums(double a, double b, double half_length_m, double dx, int n, double sum_x2,
               double* force_sum, double* moment_sum) {
  const double end_lo = a - b * half_length_m;
  const double end_hi = a + b * half_length_m;
  if ((end_lo >= 0.0 && end_hi >= 0.0) || (end_lo <= 0.0 && end_hi <= 0.0)) {
    const double sign = (end_lo + end_hi) >= 0.0 ? 1.0 : -1.0;
    *force_sum = sign * ((n + 1) * a * a + b * b * sum_x2);
    *moment_sum = sign * 2.0 * a * b * sum_x2;
    return;
  }
  double f0 = 0.0, f1 = 0.0, m0 = 0.0, m1 = 0.0;
  int k = 0;
  for (; k + 1 <= n; k += 2) {
    const double x0 = -half_length_m + k * dx;
    const double x1 = x0 + dx;
    const double u0 = a + b * x0;
    const double u1 = a + b * x1;
    f0 += std::abs(u0) * u0;
    f1 += std::abs(u1) * u1;
    m0 += x0 * std::abs(u0) * u0;
    m1 += x1 * std::abs(u1) * u1;
  }
  for (; k <= n; ++k) {
    const double x = -half_length_m + k * dx;
    const double u = a + b * x;
    f0 += std::abs(u) * u;
    m0 += x * std::abs(u) * u;
  }
  *force_sum = f0 + f1;
  *moment_sum = m0 + m1;
}

}  // namespace

Vector6d HullCrossFlowDrag(const HullModel& hull, const Vector6d& nu_r_B,
                           double water_density_kgpm3) {
  Vector6d tau = Vector6d::Zero();
  if (!hull.cross_flow_drag) return tau;
  constexpr int kStrips = 20;
  const double d = hull.diameter_m;
  const double half = 0.5 * hull.length_m;
  const double dx = hull.length_m / kStrips;
  // sum_k x_k^2 = dx^2 sum_{j=-n/2}^{n/2} j^2 = dx^2 (n/2)(n/2 + 1)(n + 1) / 3.
  constexpr double kHalf = kStrips / 2;
  const double sum_x2 = dx * dx * kHalf * (kHalf + 1.0) * (kStrips + 1.0) / 3.0;
  const double c = 0.5 * water_density_kgpm3 * d * hull.cross_flow_coefficient * dx;
  double f = 0.0, m = 0.0;
  // Sway and yaw: v + x r.
  StripSums(nu_r_B(1), nu_r_B(5), half, dx, kStrips, sum_x2, &f, &m);
  tau(1) = -c * f;
  tau(5) = -c * m;
  // Heave and pitch: w - x q; the pitch moment of a heave force at x is -x Z.
  StripSums(nu_r_B(2), -nu_r_B(4), half, dx, kStrips, sum_x2, &f, &m);
  tau(2) = -c * f;
  tau(4) = c * m;
  return tau;
}

Vector6d HullLiftDrag(const HullModel& hull, const Vector6d& nu_r_B, double water_density_kgpm3) {
  Vector6d tau = Vector6d::Zero();
  if (hull.axial_drag_coefficient <= 0.0) return tau;
  const double u_r2 = nu_r_B.head<3>().squaredNorm();
  if (u_r2 == 0.0) return tau;
  const double b = 0.5 * hull.diameter_m;
  const double s = hull.lift_area_ratio * hull.length_m * hull.diameter_m;
  const double cd_0 = hull.axial_drag_coefficient * std::numbers::pi * b * b / s;
  const double aspect = hull.diameter_m * hull.diameter_m / s;
  const double alpha = std::atan2(nu_r_B(2), nu_r_B(0));
  const double u_xz = std::sqrt(nu_r_B(0) * nu_r_B(0) + nu_r_B(2) * nu_r_B(2));
  const double cos_alpha = u_xz > 0.0 ? nu_r_B(0) / u_xz : 1.0;
  const double sin_alpha = u_xz > 0.0 ? nu_r_B(2) / u_xz : 0.0;
  const double cl_alpha =
      std::numbers::pi * aspect / (1.0 + std::sqrt(1.0 + 0.25 * aspect * aspect));
  const double c_l = cl_alpha * alpha;
  const double c_d = cd_0 + c_l * c_l / (std::numbers::pi * hull.oswald_efficiency * aspect);
  const double q_s = 0.5 * water_density_kgpm3 * u_r2 * s;
  const double f_drag = q_s * c_d;
  const double f_lift = q_s * c_l;
  tau(0) = -cos_alpha * f_drag + sin_alpha * f_lift;
  tau(2) = -sin_alpha * f_drag - cos_alpha * f_lift;
  return tau;
}

}  // namespace bathyray
