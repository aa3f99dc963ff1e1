#include "dynamics_client/guidance/pid.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>

#include "proto/checks.h"

namespace bathyray {

void ValidatePidGains(const PidGains& gains, std::string_view field) {
  const std::string prefix(field);
  RequireNonNegative(gains.kp, prefix + ".kp");
  RequireNonNegative(gains.ki, prefix + ".ki");
  RequireNonNegative(gains.kd, prefix + ".kd");
  RequireNonNegative(gains.back_calculation_gain_per_s, prefix + ".back_calculation_gain_per_s");
  RequireNonNegative(gains.derivative_filter_s, prefix + ".derivative_filter_s");
  if (std::isnan(gains.output_min) || std::isnan(gains.output_max) ||
      gains.output_min > gains.output_max) {
    std::ostringstream message;
    message << field << ": output_min must be <= output_max, got " << gains.output_min
            << " > " << gains.output_max;
    throw std::invalid_argument(message.str());
  }
}

PidGains PidGainsFromSpec(const v1::PidSpec& spec, const PidGains& default_gains,
                          std::string_view field) {
  PidGains gains;
  gains.kp = spec.kp();
  gains.ki = spec.ki();
  gains.kd = spec.kd();
  if (spec.output_min() == 0.0 && spec.output_max() == 0.0) {
    gains.output_min = default_gains.output_min;
    gains.output_max = default_gains.output_max;
  } else {
    if (!std::isfinite(spec.output_min()) || !std::isfinite(spec.output_max())) {
      std::ostringstream message;
      message << field << ": output limits must be finite, got [" << spec.output_min() << ", "
              << spec.output_max() << "]";
      throw std::invalid_argument(message.str());
    }
    gains.output_min = spec.output_min();
    gains.output_max = spec.output_max();
  }
  switch (spec.anti_windup()) {
    case v1::ANTI_WINDUP_DEFAULT:
    case v1::ANTI_WINDUP_CONDITIONAL:
      gains.anti_windup = AntiWindupMode::kConditional;
      break;
    case v1::ANTI_WINDUP_BACK_CALCULATION:
      gains.anti_windup = AntiWindupMode::kBackCalculation;
      break;
    case v1::ANTI_WINDUP_NONE:
      gains.anti_windup = AntiWindupMode::kNone;
      break;
    default: {
      std::ostringstream message;
      message << field << ".anti_windup: unknown value " << static_cast<int>(spec.anti_windup());
      throw std::invalid_argument(message.str());
    }
  }
  if (spec.back_calculation_gain_per_s() != 0.0) {
    gains.back_calculation_gain_per_s = spec.back_calculation_gain_per_s();
  } else {
    gains.back_calculation_gain_per_s =
        gains.kp > 0.0 && std::isfinite(gains.ki / gains.kp) ? gains.ki / gains.kp : 1.0;
    if (gains.back_calculation_gain_per_s == 0.0) gains.back_calculation_gain_per_s = 1.0;
  }
  gains.derivative_filter_s = spec.derivative_filter_s();
  ValidatePidGains(gains, field);
  return gains;
}

double WrapToPi(double angle_rad) {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  double wrapped = std::remainder(angle_rad, kTwoPi);  // in [-pi, pi]
  if (wrapped <= -std::numbers::pi) wrapped += kTwoPi;
  return wrapped;
}

Pid::Pid(const PidGains& gains) : gains_(gains) { ValidatePidGains(gains, "pid"); }

void Pid::Reset() {
  integral_ = 0.0;
  last_measurement_ = 0.0;
  filtered_rate_ = 0.0;
  has_last_ = false;
  unsaturated_ = 0.0;
  saturated_ = false;
}

double Pid::FilteredRate(double raw_rate, double dt_s) {
  if (gains_.derivative_filter_s <= 0.0) {
    filtered_rate_ = raw_rate;
  } else {
    // Exact discretisation of tau y_f' + y_f = y' over one step.
    const double alpha = 1.0 - std::exp(-dt_s / gains_.derivative_filter_s);
    filtered_rate_ += alpha * (raw_rate - filtered_rate_);
  }
  return filtered_rate_;
}

double Pid::Step(double error, double measurement_rate, double dt_s) {
  if (!(dt_s > 0.0) || !std::isfinite(dt_s)) {
    throw std::invalid_argument("Pid: dt_s must be finite and > 0, got " + std::to_string(dt_s));
  }
  unsaturated_ = gains_.kp * error + integral_ - gains_.kd * measurement_rate;
  const double output = std::clamp(unsaturated_, gains_.output_min, gains_.output_max);
  saturated_ = output != unsaturated_;
  const double integrand = gains_.ki * error;
  switch (gains_.anti_windup) {
    case AntiWindupMode::kConditional: {
      const bool deeper = (unsaturated_ > gains_.output_max && integrand > 0.0) ||
                          (unsaturated_ < gains_.output_min && integrand < 0.0);
      if (!deeper) integral_ += integrand * dt_s;
      break;
    }
    case AntiWindupMode::kBackCalculation:
      integral_ += (integrand + gains_.back_calculation_gain_per_s * (output - unsaturated_)) * dt_s;
      break;
    case AntiWindupMode::kNone:
      integral_ += integrand * dt_s;
      break;
  }
  return output;
}

double Pid::Update(double setpoint, double measurement, double dt_s) {
  double rate = 0.0;
  if (has_last_ && dt_s > 0.0) rate = FilteredRate((measurement - last_measurement_) / dt_s, dt_s);
  last_measurement_ = measurement;
  has_last_ = true;
  return Step(setpoint - measurement, rate, dt_s);
}

double Pid::UpdateWithRate(double error, double measurement_rate, double dt_s) {
  return Step(error, measurement_rate, dt_s);
}

double AnglePid::Update(double setpoint_rad, double measurement_rad, double dt_s) {
  double rate = 0.0;
  if (has_last_ && dt_s > 0.0) {
    rate = FilteredRate(WrapToPi(measurement_rad - last_measurement_) / dt_s, dt_s);
  }
  last_measurement_ = measurement_rad;
  has_last_ = true;
  return Step(WrapToPi(setpoint_rad - measurement_rad), rate, dt_s);
}

double AnglePid::UpdateWithRate(double setpoint_rad, double measurement_rad,
                                double measurement_rate_radps, double dt_s) {
  return Step(WrapToPi(setpoint_rad - measurement_rad), measurement_rate_radps, dt_s);
}

}  // namespace bathyray
