#include "dynamics_client/actuators/thruster.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "dynamics_client/actuators/affine_thruster.h"
#include "dynamics_client/actuators/axial_flow_thruster.h"
#include "dynamics_client/actuators/bilinear_thruster.h"
#include "dynamics_client/actuators/dc_motor.h"
#include "dynamics_client/actuators/thrust_lookup_table.h"
#include "dynamics_client/actuators/thruster_model1.h"

namespace bathyray {
namespace {

constexpr double kRadpsPerRpm = std::numbers::pi / 30.0;

bool IsModel3(const ThrusterModel& t) {
  return t.kind == ThrusterKind::kAxialFlow && t.axial_flow.speed_commanded;
}
bool IsModel2(const ThrusterModel& t) {
  return t.kind == ThrusterKind::kAxialFlow && !t.axial_flow.speed_commanded;
}

double Clamp(double value, double limit) {
  return limit > 0.0 ? std::clamp(value, -limit, limit) : value;
}

// Thrust and torque of the propeller-speed models at speed n (rpm).
BladeForces SpeedModelForces(const ThrusterModel& t, double n_rpm, double v_a) {
  switch (t.kind) {
    case ThrusterKind::kBilinear:
      return {BilinearThrust(t, n_rpm, v_a), BilinearTorque(t, n_rpm, v_a)};
    case ThrusterKind::kLookupTable: {
      const auto& table = t.lookup_table;
      const double q = table.torque_nm.empty()
                           ? 0.0
                           : InterpolateClamped(table.command, table.torque_nm, n_rpm);
      return {InterpolateClamped(table.command, table.thrust_n, n_rpm), q};
    }
    default:
      return {AffineThrust(t, n_rpm), AffineTorque(t, n_rpm)};
  }
}

// The motor's load at omega: the blade torque at the settled axial flow for model 3,
// the propeller's c |n| n otherwise.
double MotorLoadAtSteadyState(const ThrusterModel& t, double omega_radps, double rho) {
  if (IsModel3(t)) {
    double v_p = 0.0;
    AxialFlowSteadyThrustAtOmega(t.axial_flow, omega_radps, rho, &v_p);
    return AxialFlowBladeForces(t.axial_flow, omega_radps, v_p, rho).torque_nm;
  }
  const double n = omega_radps / kRadpsPerRpm;
  return t.dc_motor.load_torque_coeff_nm_per_rpm2 * std::abs(n) * n;
}

// Increasing h on [0, inf): smallest bracket [0, hi] with h(hi) >= target, then bisect.
template <typename F>
double SolveIncreasing(F h, double target) {
  double hi = 1.0;
  for (int i = 0; i < 80 && h(hi) < target; ++i) hi *= 2.0;
  double lo = 0.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (h(mid) < target ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// Steady motor speed (rad/s) at voltage V.
double MotorSteadyOmega(const ThrusterModel& t, double voltage_v, double rho) {
  const double sign = voltage_v >= 0.0 ? 1.0 : -1.0;
  DcMotorParams unlimited = t.dc_motor;
  unlimited.max_voltage_v = 0.0;
  const double w = SolveIncreasing(
      [&](double omega) {
        return std::abs(DcMotorVoltageForSpeed(unlimited, omega,
                                               MotorLoadAtSteadyState(t, omega, rho)));
      },
      std::abs(voltage_v));
  return sign * w;
}

}  // namespace

int ThrusterStateSize(const ThrusterModel& t) {
  if (t.has_dc_motor) return IsModel3(t) ? 3 : 2;
  if (t.kind == ThrusterKind::kDynamicModel1) return 1;
  if (IsModel2(t)) return 2;
  const int lag = t.speed_time_constant_s > 0.0 ? 1 : 0;
  return IsModel3(t) ? lag + 1 : lag;
}

std::string_view ThrusterCommandUnit(const ThrusterModel& t) {
  if (t.has_dc_motor || IsModel2(t)) return "V";
  if (t.kind == ThrusterKind::kDynamicModel1) return "N m";
  return "rpm";
}

double SaturateThrusterCommand(const ThrusterModel& t, double command) {
  if (t.has_dc_motor) return Clamp(command, t.dc_motor.max_voltage_v);
  if (IsModel2(t)) return Clamp(command, t.axial_flow.max_voltage_v);
  if (t.kind == ThrusterKind::kDynamicModel1) return Clamp(command, t.model1.max_torque_nm);
  return Clamp(command, t.max_rpm);
}

ThrusterOutput EvaluateThruster(const ThrusterModel& t, const double* x, double command,
                                double axial_speed_mps, double water_density_kgpm3,
                                double* x_dot) {
  ThrusterOutput out;
  int k = 0;  // index of the next state
  double omega = 0.0;
  if (t.has_dc_motor) {
    out.motor_current_a = x[0];
    omega = x[1];
    k = 2;
  } else if (t.kind == ThrusterKind::kDynamicModel1 || IsModel2(t)) {
    omega = x[0];
    k = 1;
  } else if (t.speed_time_constant_s > 0.0) {
    omega = x[0] * kRadpsPerRpm;
    if (x_dot != nullptr) x_dot[0] = (command - x[0]) / t.speed_time_constant_s;
    k = 1;
  } else {
    omega = command * kRadpsPerRpm;
  }
  out.rpm = omega / kRadpsPerRpm;

  BladeForces forces;
  if (t.kind == ThrusterKind::kAxialFlow) {
    out.axial_flow_mps = x[k];
    forces = AxialFlowBladeForces(t.axial_flow, omega, x[k], water_density_kgpm3);
    if (x_dot != nullptr) x_dot[k] = AxialFlowDot(t.axial_flow, forces.thrust_n, x[k]);
    if (IsModel2(t) && x_dot != nullptr) {
      x_dot[0] = AxialFlowOmegaDot(t.axial_flow, omega, command, forces.torque_nm);
    }
  } else {
    forces = SpeedModelForces(t, out.rpm, axial_speed_mps);
    if (t.kind == ThrusterKind::kDynamicModel1 && x_dot != nullptr) {
      x_dot[0] = Model1OmegaDot(t, omega, command);
    }
  }
  if (t.has_dc_motor && x_dot != nullptr) {
    const double load = t.kind == ThrusterKind::kAxialFlow
                            ? forces.torque_nm
                            : t.dc_motor.load_torque_coeff_nm_per_rpm2 * std::abs(out.rpm) *
                                  out.rpm;
    const DcMotorRates rates = DcMotorDerivative(t.dc_motor, x[0], omega, command, load);
    x_dot[0] = rates.current_a_per_s;
    x_dot[1] = rates.omega_radps2;
  }
  out.thrust_n = forces.thrust_n;
  out.torque_nm = forces.torque_nm;
  return out;
}

double SteadyStateThrust(const ThrusterModel& t, double command, double axial_speed_mps,
                         double water_density_kgpm3) {
  const double rho = water_density_kgpm3;
  const double u = SaturateThrusterCommand(t, command);
  if (t.kind == ThrusterKind::kDynamicModel1) {
    return AffineThrust(t, Model1SteadyOmega(t, u) / kRadpsPerRpm);
  }
  if (IsModel2(t)) {
    // k1 w + k2 V - k_a Q(w) = 0: k_a Q(w) - k1 w increases with w.
    const AxialFlowParams& p = t.axial_flow;
    const double sign = u >= 0.0 ? 1.0 : -1.0;
    auto load = [&](double w) {
      double v_p = 0.0;
      AxialFlowSteadyThrustAtOmega(p, w, rho, &v_p);
      return p.ka_per_kgm2 * AxialFlowBladeForces(p, w, v_p, rho).torque_nm - p.k1_per_s * w;
    };
    const double w = SolveIncreasing(load, p.k2_radps2_per_v * std::abs(u));
    return sign * AxialFlowSteadyThrustAtOmega(p, w, rho, nullptr);
  }
  const double omega = t.has_dc_motor ? MotorSteadyOmega(t, u, rho) : u * kRadpsPerRpm;
  if (IsModel3(t)) return AxialFlowSteadyThrustAtOmega(t.axial_flow, omega, rho, nullptr);
  return SpeedModelForces(t, omega / kRadpsPerRpm, axial_speed_mps).thrust_n;
}

double ThrusterCommandForThrust(const ThrusterModel& t, double thrust_n, double axial_speed_mps,
                                double water_density_kgpm3) {
  const double rho = water_density_kgpm3;
  if (t.kind == ThrusterKind::kDynamicModel1) return Model1TorqueForThrust(t, thrust_n);
  // The propeller speed (rad/s) that gives the thrust.
  double omega = 0.0;
  if (t.kind == ThrusterKind::kAxialFlow) {
    const double omega_max = t.max_rpm > 0.0 ? t.max_rpm * kRadpsPerRpm : 1e4;
    double v_p = 0.0;
    if (!AxialFlowSteadyStateForThrust(t.axial_flow, thrust_n, rho, omega_max, &omega, &v_p)) {
      omega = std::copysign(omega_max, thrust_n);
      AxialFlowSteadyThrustAtOmega(t.axial_flow, omega, rho, &v_p);
    }
    if (IsModel2(t)) {
      const AxialFlowParams& p = t.axial_flow;
      const double q = AxialFlowBladeForces(p, omega, v_p, rho).torque_nm;
      return SaturateThrusterCommand(
          t, (p.ka_per_kgm2 * q - p.k1_per_s * omega) / p.k2_radps2_per_v);
    }
  } else {
    ThrusterModel unlimited = t;
    unlimited.max_rpm = 0.0;
    double n_rpm = 0.0;
    if (t.kind == ThrusterKind::kBilinear) {
      n_rpm = BilinearRpmForThrust(unlimited, thrust_n, axial_speed_mps);
    } else if (t.kind == ThrusterKind::kLookupTable) {
      n_rpm = InverseInterpolateClamped(t.lookup_table.command, t.lookup_table.thrust_n,
                                        thrust_n);
    } else {
      n_rpm = AffineRpmForThrust(unlimited, thrust_n);
    }
    omega = n_rpm * kRadpsPerRpm;
  }
  if (t.has_dc_motor) {
    return DcMotorVoltageForSpeed(t.dc_motor, omega, MotorLoadAtSteadyState(t, omega, rho));
  }
  return SaturateThrusterCommand(t, omega / kRadpsPerRpm);
}

}  // namespace bathyray
