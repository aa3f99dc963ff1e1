// A discrete PID controller for the autopilots (Astrom & Murray, Feedback Systems,
// §10.3-10.4; Fossen 2021 §15.3):
//   u = kp e + I - kd y',  I' = ki e,  u_sat = clamp(u, output_min, output_max),
// with the derivative on the measurement y (a setpoint step gives no derivative kick),
// optionally low-pass filtered, and anti-windup by
//   conditional integration: I is frozen while u is saturated and e pushes it further;
//   back-calculation:        I' = ki e + kb (u_sat - u).
// I is kept in output units, so it never exceeds what it can act on under
// conditional integration.
//
// AnglePid wraps the error to (-pi, pi], so a heading setpoint of 10 deg from 350 deg
// turns +20 deg, and unwraps the measurement before differentiating it.
//
// No heap allocation; not thread safe (one controller per loop).
#pragma once

#include <limits>
#include <string>
#include <string_view>

#include "bathyray/v1/mission.pb.h"

namespace bathyray {

enum class AntiWindupMode { kConditional, kBackCalculation, kNone };

struct PidGains {
  double kp = 0.0;
  double ki = 0.0;
  double kd = 0.0;
  double output_min = -std::numeric_limits<double>::infinity();
  double output_max = std::numeric_limits<double>::infinity();
  AntiWindupMode anti_windup = AntiWindupMode::kConditional;
  // kb, 1/s; used by kBackCalculation.
  double back_calculation_gain_per_s = 1.0;
  // Time constant of the low-pass on y', s; 0 = unfiltered.
  double derivative_filter_s = 0.0;
};

// Throws std::invalid_argument naming `field` when a gain is not finite, kp/ki/kd/kb
// or the filter constant is negative, or output_min > output_max (limits may be
// infinite).
void ValidatePidGains(const PidGains& gains, std::string_view field);

// Gains from a PidSpec: output limits from `default_gains` when the spec gives
// output_min = output_max = 0; kb = ki / kp (1 when kp = 0) when it gives 0.
// Validated as above, naming `field`.
PidGains PidGainsFromSpec(const v1::PidSpec& spec, const PidGains& default_gains,
                          std::string_view field);

// a wrapped to (-pi, pi].
double WrapToPi(double angle_rad);

class Pid {
 public:
  Pid() = default;
  explicit Pid(const PidGains& gains);

  // One step with the derivative of `measurement` taken by finite difference (none on
  // the first step after construction or Reset). dt_s > 0.
  double Update(double setpoint, double measurement, double dt_s);

  // One step with the error given and the measured rate y' supplied (e.g. the yaw rate
  // r for heading): no differencing, no filter.
  double UpdateWithRate(double error, double measurement_rate, double dt_s);

  // Clears the integral and the derivative memory.
  void Reset();
  // Sets the integral term (output units), e.g. to start a loop bumplessly.
  void set_integral(double integral) { integral_ = integral; }
  // Moves the output limits (e.g. to leave room for a feed-forward term).
  void set_output_limits(double output_min, double output_max) {
    gains_.output_min = output_min;
    gains_.output_max = output_max;
  }

  double integral() const { return integral_; }
  // Output before the clamp, last step.
  double unsaturated_output() const { return unsaturated_; }
  bool saturated() const { return saturated_; }
  const PidGains& gains() const { return gains_; }

 protected:
  double Step(double error, double measurement_rate, double dt_s);
  double FilteredRate(double raw_rate, double dt_s);

  PidGains gains_;
  double integral_ = 0.0;
  double last_measurement_ = 0.0;
  double filtered_rate_ = 0.0;
  bool has_last_ = false;
  double unsaturated_ = 0.0;
  bool saturated_ = false;
};

class AnglePid : public Pid {
 public:
  AnglePid() = default;
  explicit AnglePid(const PidGains& gains) : Pid(gains) {}
  // As Pid::Update with e = WrapToPi(setpoint - measurement) and the measurement
  // unwrapped before differencing.
  double Update(double setpoint_rad, double measurement_rad, double dt_s);
  // As Pid::UpdateWithRate with e = WrapToPi(setpoint - measurement).
  double UpdateWithRate(double setpoint_rad, double measurement_rad,
                        double measurement_rate_radps, double dt_s);
};

}  // namespace bathyray
