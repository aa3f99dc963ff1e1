#include "dynamics_client/guidance/autopilots.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "dynamics_client/dynamics/fossen_dynamics.h"
#include "proto/checks.h"
#include "proto/units.h"

namespace bathyray {
namespace {

constexpr double kZeta = 1.0;

double OrDefault(double value, double fallback) { return value != 0.0 ? value : fallback; }

// d(HydrodynamicForce_row)/d(nu_col) at surge speed U, by central differences.
double HydroDerivative(const VehicleModel& model, double speed_mps, int row, int col,
                       double water_density_kgpm3) {
  const double h = 1e-4;
  Vector6d plus = Vector6d::Zero(), minus = Vector6d::Zero();
  plus(0) = minus(0) = speed_mps;
  plus(col) += h;
  minus(col) -= h;
  return (HydrodynamicForce(model, plus, water_density_kgpm3)(row) -
          HydrodynamicForce(model, minus, water_density_kgpm3)(row)) /
         (2.0 * h);
}

// Pole placement of m x'' + d x' + k x = b u (see the header).
PidGains PolePlacement(double m, double d, double k, double b, double w_n) {
  PidGains gains;
  gains.kp = std::max(m * w_n * w_n - k, 0.25 * m * w_n * w_n) / b;
  gains.kd = std::max(0.0, 2.0 * kZeta * w_n * m - d) / b;
  gains.ki = gains.kp * w_n / 10.0;
  return gains;
}

PidGains WithLimits(PidGains gains, double output_min, double output_max) {
  gains.output_min = output_min;
  gains.output_max = output_max;
  gains.back_calculation_gain_per_s = gains.kp > 0.0 && gains.ki > 0.0 ? gains.ki / gains.kp : 1.0;
  return gains;
}

}  // namespace

AutopilotGains MakeAutopilotGains(const v1::AutopilotSpec& spec, const VehicleModel& model,
                                  const ControlAuthority& authority,
                                  double water_density_kgpm3, std::string_view field) {
  const std::string base(field);
  AutopilotGains out;
  for (const auto& [value, name] :
       {std::pair{spec.max_pitch_deg(), "max_pitch_deg"}, {spec.min_depth_m(), "min_depth_m"},
        {spec.max_depth_m(), "max_depth_m"}, {spec.altitude_filter_s(), "altitude_filter_s"},
        {spec.assumed_max_rpm(), "assumed_max_rpm"},
        {spec.heading_bandwidth_radps(), "heading_bandwidth_radps"},
        {spec.depth_bandwidth_radps(), "depth_bandwidth_radps"},
        {spec.pitch_bandwidth_radps(), "pitch_bandwidth_radps"},
        {spec.speed_bandwidth_radps(), "speed_bandwidth_radps"},
        {spec.max_turn_rate_deg_s(), "max_turn_rate_deg_s"},
        {spec.max_depth_rate_mps(), "max_depth_rate_mps"}}) {
    RequireNonNegative(value, base + "." + name);
  }
  if (spec.max_pitch_deg() >= 89.0) {
    std::ostringstream message;
    message << base << ".max_pitch_deg must be in [0, 89), got " << spec.max_pitch_deg();
    throw std::invalid_argument(message.str());
  }
  out.max_pitch_rad = OrDefault(spec.max_pitch_deg(), 20.0) * kDegToRad;
  out.min_depth_m = OrDefault(spec.min_depth_m(), 0.5);
  out.max_depth_m = spec.max_depth_m() > 0.0 ? spec.max_depth_m()
                                             : std::numeric_limits<double>::infinity();
  if (out.max_depth_m <= out.min_depth_m) {
    std::ostringstream message;
    message << base << ".max_depth_m must be 0 or > min_depth_m = " << out.min_depth_m
            << ", got " << spec.max_depth_m();
    throw std::invalid_argument(message.str());
  }
  out.altitude_filter_s = OrDefault(spec.altitude_filter_s(), 1.0);

  const SteeringKind kind = authority.steering;
  const double U = std::max(authority.nominal_speed_mps, 0.1);
  const double w_heading =
      OrDefault(spec.heading_bandwidth_radps(), kind == SteeringKind::kFins ? 0.3 : 0.6);
  const double w_depth =
      OrDefault(spec.depth_bandwidth_radps(), kind == SteeringKind::kFins ? 0.05 : 0.3);
  const double w_speed = OrDefault(spec.speed_bandwidth_radps(), 0.5);
  const double rho = water_density_kgpm3;

  out.heading_reference_radps = w_heading;
  out.depth_reference_radps = w_depth;
  out.max_turn_rate_radps =
      OrDefault(spec.max_turn_rate_deg_s(), kind == SteeringKind::kFins ? 6.0 : 15.0) * kDegToRad;
  out.max_depth_rate_mps =
      OrDefault(spec.max_depth_rate_mps(), kind == SteeringKind::kFins
                                               ? 0.5 * U * std::sin(out.max_pitch_rad)
                                               : 0.5);
  out.yaw_inertia = model.M(5, 5);
  out.yaw_damping = std::max(0.0, HydroDerivative(model, U, 5, 5, rho));
  out.heave_inertia = model.M(2, 2);
  out.heave_damping = std::max(0.0, HydroDerivative(model, U, 2, 2, rho));

  PidGains heading, depth, pitch, speed;
  switch (kind) {
    case SteeringKind::kThrusters:
      heading = WithLimits(PolePlacement(out.yaw_inertia, out.yaw_damping, 0.0, 1.0, w_heading),
                           -authority.yaw_moment_max_nm, authority.yaw_moment_max_nm);
      depth = WithLimits(PolePlacement(out.heave_inertia, out.heave_damping, 0.0, 1.0, w_depth),
                         authority.heave_force_min_n, authority.heave_force_max_n);
      break;
    case SteeringKind::kFins: {
      const double K = authority.yaw_rate_per_rudder_per_s;
      const double G = authority.pitch_per_stern;
      if (!(K > 0.0) || !(G > 0.0)) {
        std::ostringstream message;
        message << base << ": the fin-steered vehicle \"" << model.name
                << "\" does not respond to its fins at " << U
                << " m/s (yaw rate per rudder " << K << " 1/s, pitch per stern plane " << G
                << ")";
        throw std::invalid_argument(message.str());
      }
      // Feed-forward r_ref / K: no inertia term, "damping" 1 / K, output per unit 1.
      out.yaw_inertia = 0.0;
      out.yaw_damping = 1.0 / K;
      out.yaw_output_per_nm = 1.0;
      heading.kp = w_heading / K;
      heading.kd = heading.kp * authority.yaw_time_constant_s;
      heading.ki = heading.kp * w_heading / 10.0;
      heading = WithLimits(heading, -authority.rudder_max_rad, authority.rudder_max_rad);
      const double w_pitch = OrDefault(spec.pitch_bandwidth_radps(), 0.6);
      pitch.kp = 2.0 / G;
      pitch.ki = pitch.kp * w_pitch / 10.0;
      pitch.kd = 2.0 * kZeta * w_pitch * model.M(4, 4) / authority.stern_pitch_nm_per_rad;
      pitch = WithLimits(pitch, -authority.stern_max_rad, authority.stern_max_rad);
      depth.kp = 2.0 * kZeta * w_depth / U;
      depth.ki = w_depth * w_depth / U;
      depth = WithLimits(depth, -out.max_pitch_rad, out.max_pitch_rad);
      break;
    }
    case SteeringKind::kKinematic:
      out.yaw_inertia = out.yaw_damping = out.heave_inertia = out.heave_damping = 0.0;
      heading.kp = w_heading;
      heading = WithLimits(heading, -0.5, 0.5);
      depth.kp = w_depth;
      depth = WithLimits(depth, -1.0, 1.0);
      break;
  }
  speed.kp = 2.0 * kZeta * w_speed * model.M(0, 0);
  speed.ki = w_speed * w_speed * model.M(0, 0);
  speed = WithLimits(speed, authority.surge_force_min_n, authority.surge_force_max_n);
  PidGains altitude;
  altitude.kp = 1.0;

  out.heading = spec.has_heading() ? PidGainsFromSpec(spec.heading(), heading, base + ".heading")
                                   : heading;
  out.depth = spec.has_depth() ? PidGainsFromSpec(spec.depth(), depth, base + ".depth") : depth;
  out.pitch = spec.has_pitch() ? PidGainsFromSpec(spec.pitch(), pitch, base + ".pitch") : pitch;
  out.altitude = spec.has_altitude()
                     ? PidGainsFromSpec(spec.altitude(), altitude, base + ".altitude")
                     : altitude;
  out.speed = spec.has_speed() ? PidGainsFromSpec(spec.speed(), speed, base + ".speed") : speed;
  ValidatePidGains(out.heading, base + ".heading");
  ValidatePidGains(out.depth, base + ".depth");
  ValidatePidGains(out.pitch, base + ".pitch");
  ValidatePidGains(out.altitude, base + ".altitude");
  ValidatePidGains(out.speed, base + ".speed");
  return out;
}

void ReferenceFilter::Reset(double value) {
  x_ = angle_ ? WrapToPi(value) : value;
  v_ = 0.0;
  a_ = 0.0;
  started_ = true;
}

void ReferenceFilter::Update(double target, double dt_s) {
  if (!started_) Reset(target);
  // Error coordinates e = x - r (r held over the step): e'' = -w^2 e - 2 w e', whose
  // exact solution over h is e(h) = (e0 + (v0 + w e0) h) exp(-w h).
  const double e0 = angle_ ? WrapToPi(x_ - target) : x_ - target;
  const double decay = std::exp(-w_ * dt_s);
  const double c = v_ + w_ * e0;
  const double e1 = (e0 + c * dt_s) * decay;
  double v1 = (c - w_ * (e0 + c * dt_s)) * decay;
  v1 = std::clamp(v1, -max_rate_, max_rate_);
  const double x1 = angle_ ? WrapToPi(target + e1) : target + e1;
  // With the rate clamped, the position moves at most max_rate per second.
  const double step = angle_ ? WrapToPi(x1 - x_) : x1 - x_;
  const double limited_step = std::clamp(step, -max_rate_ * dt_s, max_rate_ * dt_s);
  x_ = angle_ ? WrapToPi(x_ + limited_step) : x_ + limited_step;
  a_ = (v1 - v_) / dt_s;
  v_ = v1;
}

double HeadingAutopilot::Update(double desired_heading_rad, double heading_rad,
                                double yaw_rate_radps, double dt_s, double desired_rate_radps,
                                double feed_forward) {
  pid_.set_output_limits(limits_.output_min - feed_forward, limits_.output_max - feed_forward);
  const double output = pid_.UpdateWithRate(desired_heading_rad, heading_rad,
                                            yaw_rate_radps - desired_rate_radps, dt_s) +
                        feed_forward;
  return std::clamp(output, limits_.output_min, limits_.output_max);
}

double RateLoop::Update(double setpoint, double measurement, double measurement_rate,
                        double dt_s, double feed_forward) {
  pid_.set_output_limits(limits_.output_min - feed_forward, limits_.output_max - feed_forward);
  const double output =
      pid_.UpdateWithRate(setpoint - measurement, measurement_rate, dt_s) + feed_forward;
  return std::clamp(output, limits_.output_min, limits_.output_max);
}

double SpeedAutopilot::Update(double desired_speed_mps, double speed_mps, double feed_forward_n,
                              double dt_s) {
  pid_.set_output_limits(limits_.output_min - feed_forward_n, limits_.output_max - feed_forward_n);
  const double output =
      pid_.UpdateWithRate(desired_speed_mps - speed_mps, 0.0, dt_s) + feed_forward_n;
  return std::clamp(output, limits_.output_min, limits_.output_max);
}

void AltitudeAutopilot::Reset() {
  pid_.Reset();
  has_seabed_ = false;
}

double AltitudeAutopilot::Update(double desired_altitude_m, double altitude_m, double depth_m,
                                 double dt_s) {
  if (std::isfinite(altitude_m)) {
    const double seabed_m = depth_m + altitude_m;
    if (!has_seabed_ || filter_s_ <= 0.0) {
      seabed_depth_m_ = seabed_m;
      has_seabed_ = true;
    } else {
      seabed_depth_m_ += (1.0 - std::exp(-dt_s / filter_s_)) * (seabed_m - seabed_depth_m_);
    }
    const double filtered_altitude_m = seabed_depth_m_ - depth_m;
    // e = h_f - h_d, written as setpoint -h_d and measurement -h_f.
    depth_setpoint_m_ = depth_m + pid_.Update(-desired_altitude_m, -filtered_altitude_m, dt_s);
    has_setpoint_ = true;
  } else if (!has_setpoint_) {
    depth_setpoint_m_ = depth_m;
    has_setpoint_ = true;
  }
  depth_setpoint_m_ = std::clamp(depth_setpoint_m_, min_depth_m_, max_depth_m_);
  return depth_setpoint_m_;
}

}  // namespace bathyray
