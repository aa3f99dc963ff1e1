#include "dynamics_client/actuators/dc_motor.h"

#include <algorithm>

namespace bathyray {

DcMotorRates DcMotorDerivative(const DcMotorParams& motor, double current_a,
                               double omega_radps, double voltage_v, double load_torque_nm) {
  const double k = motor.emf_constant_vs_per_rad;
  return {(voltage_v - motor.resistance_ohm * current_a - k * omega_radps) / motor.inductance_h,
          (k * current_a - motor.damping_nms_per_rad * omega_radps - load_torque_nm) /
              motor.inertia_kgm2};
}

double DcMotorVoltageForSpeed(const DcMotorParams& motor, double omega_radps,
                              double load_torque_nm) {
  const double k = motor.emf_constant_vs_per_rad;
  const double current_a = (motor.damping_nms_per_rad * omega_radps + load_torque_nm) / k;
  const double v = motor.resistance_ohm * current_a + k * omega_radps;
  return motor.max_voltage_v > 0.0 ? std::clamp(v, -motor.max_voltage_v, motor.max_voltage_v)
                                   : v;
}

double DcMotorNoLoadSpeed(const DcMotorParams& motor, double voltage_v) {
  const double k = motor.emf_constant_vs_per_rad;
  return k * voltage_v / (motor.damping_nms_per_rad * motor.resistance_ohm + k * k);
}

}  // namespace bathyray
