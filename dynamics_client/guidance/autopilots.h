// The autopilots of the mission controller: heading, depth, pitch (fin-steered inner
// loop), altitude (outer loop giving a depth setpoint) and speed, each a PID of pid.h,
// and their default gains computed from the vehicle model.
//
// Default gains, by pole placement on each axis linearised about straight and level
// motion at the nominal speed U (Fossen 2021 §15.3.3, PID pole placement with
// zeta = 1 and natural frequency w_n; ki = kp w_n / 10):
//   m x'' + d x' + k x = b u   ->   kp = (m w_n^2 - k) / b,  kd = (2 zeta w_n m - d) / b
// (each floored at 0; kp at 0.25 m w_n^2 / b), where
//   thruster-steered: heading m = M66, d = dN/dr, b = 1 (output N m);
//                     depth   m = M33, d = dZ/dw, b = 1 (output N);
//   fin-steered:      a slender hull is dominated by its nonlinear (cross-flow) damping,
//                     so the axes are identified by step responses of the plant instead:
//                     heading, first-order Nomoto T r' + r = K delta: kp = w_n / K,
//                     kd = kp T (the lead cancels the lag), ki = kp w_n / 10, the
//                     reference rate fed forward as r_ref / K (output: rudder, rad);
//                     pitch, static gain G = theta_ss / delta: kp = 2 / G,
//                     ki = kp w_n / 10, kd = 2 zeta w_n M55 / b with b = sum |dM/d delta|
//                     of the stern planes at U (output: stern-plane angle, rad);
//                     depth (outer) z' = -U theta: kp = 2 w_n / U, ki = w_n^2 / U,
//                     kd = 0 (output: pitch setpoint, rad);
//   both:             speed   m u' = X (drag fed forward): kp = 2 w_n m, ki = w_n^2 m,
//                     kd = 0 (output N of surge force on top of the feed-forward);
//                     altitude kp = 1, ki = kd = 0 (z_d = seabed depth - h_d).
// d and b come from HydrodynamicForce and FinWrench by central differences, so hull,
// cross-flow and fin models enter as the plant models them. Kinematic vehicles get
// proportional rate loops: yaw rate = w_heading e_psi (|r| <= 0.5 rad/s), heave
// rate = w_depth e_z (|w| <= 1 m/s).
//
// Not thread safe (each autopilot holds its PID state); no heap allocation.
#pragma once

#include <limits>
#include <string_view>

#include "bathyray/v1/mission.pb.h"
#include "dynamics_client/dynamics/vehicle_model.h"
#include "dynamics_client/guidance/pid.h"

namespace bathyray {

enum class SteeringKind { kThrusters, kFins, kKinematic };

// What the vehicle's actuators can do, found by the mission controller.
struct ControlAuthority {
  SteeringKind steering = SteeringKind::kThrusters;
  double nominal_speed_mps = 1.0;
  // Thruster-steered: ranges of yaw moment (N m), heave and surge force (N) alone.
  double yaw_moment_max_nm = 0.0;
  double heave_force_min_n = 0.0, heave_force_max_n = 0.0;
  // Both (propellers for fin-steered vehicles).
  double surge_force_min_n = 0.0, surge_force_max_n = 0.0;
  // Fin-steered: summed effectiveness at the nominal speed and the angle limits.
  double rudder_yaw_nm_per_rad = 0.0;
  double stern_pitch_nm_per_rad = 0.0;
  double rudder_max_rad = 0.0;
  double stern_max_rad = 0.0;
  // Fin-steered, identified by step responses of the plant at the nominal speed
  // (IdentifyFinResponse): the Nomoto gain K = r_ss / delta_rudder (1/s) and the static
  // pitch gain G = theta_ss / delta_stern; T the time the yaw rate takes to reach
  // 1 - 1/e of its steady value (the Nomoto time constant plus the rudder's lag).
  double yaw_rate_per_rudder_per_s = 0.0;
  double yaw_time_constant_s = 0.0;
  double pitch_per_stern = 0.0;
};

struct AutopilotGains {
  PidGains heading, depth, pitch, altitude, speed;
  // Reference models: natural frequency (rad/s) and rate limit of the heading
  // (rad/s) and depth (m/s) references.
  double heading_reference_radps = 0.6, max_turn_rate_radps = 0.26;
  double depth_reference_radps = 0.3, max_depth_rate_mps = 0.5;
  // Feed-forward of the references: heading output = (m r_ref' + d r_ref) / b and
  // (thruster-steered) heave force = m w_ref' + d w_ref, with the m, d, b of the pole
  // placement above.
  double yaw_inertia = 0.0, yaw_damping = 0.0, yaw_output_per_nm = 1.0;
  double heave_inertia = 0.0, heave_damping = 0.0;
  double max_pitch_rad = 0.0;
  double min_depth_m = 0.5;
  double max_depth_m = std::numeric_limits<double>::infinity();
  double altitude_filter_s = 1.0;
};

// The gains: spec's PidSpecs where present (PidGainsFromSpec), computed defaults
// elsewhere. Throws std::invalid_argument naming the field under `field` (e.g.
// "mission.autopilot.max_pitch_deg must be in [0, 89], got 95") for bad limits,
// bandwidths or gains.
AutopilotGains MakeAutopilotGains(const v1::AutopilotSpec& spec, const VehicleModel& model,
                                  const ControlAuthority& authority,
                                  double water_density_kgpm3, std::string_view field);

// A reference model (Fossen 2021 §12.1.1): the critically damped second-order filter
//   x'' = w^2 (r - x) - 2 w x',  |x'| <= max_rate,
// integrated with the exact step of its linear part (stable for any dt), then the rate
// clamped. For angles the error r - x is wrapped to (-pi, pi] and x kept wrapped.
// Starts at rest at the first value it is Reset to.
class ReferenceFilter {
 public:
  ReferenceFilter() = default;
  ReferenceFilter(double natural_frequency_radps, double max_rate, bool angle)
      : w_(natural_frequency_radps), max_rate_(max_rate), angle_(angle) {}
  void Reset(double value);
  void Update(double target, double dt_s);
  bool started() const { return started_; }
  double value() const { return x_; }
  double rate() const { return v_; }
  double acceleration() const { return a_; }

 private:
  double w_ = 1.0, max_rate_ = 1.0;
  bool angle_ = false;
  bool started_ = false;
  double x_ = 0.0, v_ = 0.0, a_ = 0.0;
};

// Heading: output = PID(wrap(psi_d - psi)) with the yaw rate r as derivative.
class HeadingAutopilot {
 public:
  HeadingAutopilot() = default;
  explicit HeadingAutopilot(const PidGains& gains) : pid_(gains), limits_(gains) {}
  // desired_rate: the reference's rate (the derivative acts on r - desired_rate);
  // feed_forward is added to the PID's output, which its limits then bound.
  double Update(double desired_heading_rad, double heading_rad, double yaw_rate_radps,
                double dt_s, double desired_rate_radps = 0.0, double feed_forward = 0.0);
  const AnglePid& pid() const { return pid_; }

 private:
  AnglePid pid_;
  PidGains limits_;
};

// Depth (thruster: heave force; fin: pitch setpoint with the sign flipped by the
// caller) and pitch: output = feed_forward + PID(setpoint - y) with the measured rate,
// the PID's limits moved so the sum stays within [output_min, output_max].
class RateLoop {
 public:
  RateLoop() = default;
  explicit RateLoop(const PidGains& gains) : pid_(gains), limits_(gains) {}
  double Update(double setpoint, double measurement, double measurement_rate, double dt_s,
                double feed_forward = 0.0);
  const Pid& pid() const { return pid_; }

 private:
  Pid pid_;
  PidGains limits_;
};

using DepthAutopilot = RateLoop;
using PitchAutopilot = RateLoop;

// Speed: surge force = drag feed-forward + PID(u_d - u), limited to the surge range.
class SpeedAutopilot {
 public:
  SpeedAutopilot() = default;
  explicit SpeedAutopilot(const PidGains& gains) : pid_(gains), limits_(gains) {}
  double Update(double desired_speed_mps, double speed_mps, double feed_forward_n, double dt_s);
  const Pid& pid() const { return pid_; }

 private:
  Pid pid_;
  PidGains limits_;
};

// Altitude: the seabed depth z + h is low-pass filtered (time constant filter_s) and
// z_d = z + PID(h_f - h_d) (with kp = 1: z_d = seabed depth - h_d), clamped to
// [min_depth_m, max_depth_m]. An unknown altitude (NaN) holds the last z_d (the
// current depth before the first valid altitude).
class AltitudeAutopilot {
 public:
  AltitudeAutopilot() = default;
  AltitudeAutopilot(const PidGains& gains, double filter_s, double min_depth_m,
                    double max_depth_m)
      : pid_(gains), filter_s_(filter_s), min_depth_m_(min_depth_m), max_depth_m_(max_depth_m) {}
  double Update(double desired_altitude_m, double altitude_m, double depth_m, double dt_s);
  // Forget the filter and hold (a new altitude leg keeps the filter; a depth leg in
  // between resets it).
  void Reset();
  double seabed_depth_m() const { return seabed_depth_m_; }

 private:
  Pid pid_;
  double filter_s_ = 1.0;
  double min_depth_m_ = 0.5;
  double max_depth_m_ = std::numeric_limits<double>::infinity();
  bool has_seabed_ = false;
  double seabed_depth_m_ = 0.0;
  bool has_setpoint_ = false;
  double depth_setpoint_m_ = 0.0;
};

}  // namespace bathyray
