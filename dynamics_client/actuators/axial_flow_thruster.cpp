#include "dynamics_client/actuators/axial_flow_thruster.h"

#include <cmath>

namespace bathyray {
namespace {

BladeForces ForwardBladeForces(const AxialFlowParams& p, double omega_radps, double v_p_mps,
                               double rho) {
  const double v_t = 0.7 * p.blade_radius_m * omega_radps;
  const double theta = std::atan2(v_p_mps, v_t);
  const double alpha = p.pitch_angle_rad - theta;
  const double q_dyn = 0.5 * rho * p.duct_area_m2 * (v_p_mps * v_p_mps + v_t * v_t);
  const double lift = q_dyn * p.lift_coeff_max * std::sin(2.0 * alpha);
  const double drag = q_dyn * p.drag_coeff_max * (1.0 - std::cos(2.0 * alpha));
  const double c = std::cos(theta);
  const double s = std::sin(theta);
  return {lift * c - drag * s, 0.7 * p.blade_radius_m * (lift * s + drag * c)};
}

}  // namespace

BladeForces AxialFlowBladeForces(const AxialFlowParams& params, double omega_radps,
                                 double axial_flow_mps, double water_density_kgpm3) {
  if (omega_radps >= 0.0) {
    return ForwardBladeForces(params, omega_radps, axial_flow_mps, water_density_kgpm3);
  }
  const BladeForces mirrored =
      ForwardBladeForces(params, -omega_radps, -axial_flow_mps, water_density_kgpm3);
  return {-mirrored.thrust_n, -mirrored.torque_nm};
}

double AxialFlowDot(const AxialFlowParams& params, double thrust_n, double axial_flow_mps) {
  return params.gamma_per_kg * thrust_n -
         params.gamma_per_kg * params.delta_kg_per_m * axial_flow_mps * std::abs(axial_flow_mps);
}

double AxialFlowOmegaDot(const AxialFlowParams& params, double omega_radps, double voltage_v,
                         double torque_nm) {
  return params.k1_per_s * omega_radps + params.k2_radps2_per_v * voltage_v -
         params.ka_per_kgm2 * torque_nm;
}

double AxialFlowSteadyThrustAtOmega(const AxialFlowParams& params, double omega_radps,
                                    double water_density_kgpm3, double* axial_flow_mps) {
  // g(v) = T(omega, v) - delta v |v| decreases in v for a forward propeller; bracket
  // the root between 0 and the tip-speed-bounded flow.
  const double sign = omega_radps >= 0.0 ? 1.0 : -1.0;
  const double w = std::abs(omega_radps);
  auto g = [&](double v) {
    return ForwardBladeForces(params, w, v, water_density_kgpm3).thrust_n -
           params.delta_kg_per_m * v * std::abs(v);
  };
  double lo = 0.0;
  double hi = 1.0 + 0.7 * params.blade_radius_m * w * 10.0;
  if (g(lo) <= 0.0) {
    lo = -hi;
  }
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (g(mid) > 0.0 ? lo : hi) = mid;
  }
  const double v = 0.5 * (lo + hi);
  if (axial_flow_mps != nullptr) *axial_flow_mps = sign * v;
  return sign * params.delta_kg_per_m * v * std::abs(v);
}

bool AxialFlowSteadyStateForThrust(const AxialFlowParams& params, double thrust_n,
                                   double water_density_kgpm3, double omega_max_radps,
                                   double* omega_radps, double* axial_flow_mps) {
  const double sign = thrust_n >= 0.0 ? 1.0 : -1.0;
  const double target = std::abs(thrust_n);
  auto thrust_at = [&](double w) {
    return AxialFlowSteadyThrustAtOmega(params, w, water_density_kgpm3, nullptr);
  };
  if (thrust_at(omega_max_radps) < target) return false;
  double lo = 0.0;
  double hi = omega_max_radps;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (thrust_at(mid) < target ? lo : hi) = mid;
  }
  const double w = 0.5 * (lo + hi);
  double v = 0.0;
  AxialFlowSteadyThrustAtOmega(params, w, water_density_kgpm3, &v);
  *omega_radps = sign * w;
  *axial_flow_mps = sign * v;
  return true;
}

}  // namespace bathyray
