#include "dynamics_client/guidance/pid.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace bathyray {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

struct WindupRun {
  double max_abs_integral_saturated = 0.0;  // over the unreachable phase
  double integral_at_20_s = 0.0;
  double x_at_30_s = 0.0;                   // 10 s after the setpoint became reachable
  double min_x_after_20_s = 1e9;            // undershoot below the new setpoint 0.5
  double settled_after_s = 0.0;             // last time |x - 0.5| > 0.02, minus 20 s
};

// First-order plant x' = -x + u with |u| <= 1 (so x <= 1 at best). The setpoint is 2
// (unreachable) for 20 s, then 0.5. PI kp = 2, ki = 1: the linear closed loop
// s^2 + 3 s + 1 is overdamped.
WindupRun RunWindup(AntiWindupMode mode) {
  PidGains gains;
  gains.kp = 2.0;
  gains.ki = 1.0;
  gains.output_min = -1.0;
  gains.output_max = 1.0;
  gains.anti_windup = mode;
  gains.back_calculation_gain_per_s = 0.5;
  Pid pid(gains);
  WindupRun run;
  double x = 0.0;
  const double dt_s = 1e-3;
  for (int k = 0; k < 80000; ++k) {
    const double t_s = k * dt_s;
    const double setpoint = t_s < 20.0 ? 2.0 : 0.5;
    const double u = pid.Update(setpoint, x, dt_s);
    // Exact step of x' = -x + u under a zero-order hold.
    x = u + (x - u) * std::exp(-dt_s);
    if (t_s < 20.0) {
      run.max_abs_integral_saturated = std::max(run.max_abs_integral_saturated,
                                                std::abs(pid.integral()));
      run.integral_at_20_s = pid.integral();
    } else {
      run.min_x_after_20_s = std::min(run.min_x_after_20_s, x);
      if (std::abs(x - 0.5) > 0.02) run.settled_after_s = t_s - 20.0;
    }
    if (k == 30000) run.x_at_30_s = x;
  }
  return run;
}

// The linear closed loop from x = 1 with the integral at I0, towards x = I = 0.5:
// with xe = x - 0.5, Ie = I - 0.5: xe' = -3 xe + Ie, Ie' = -xe. Returns min x.
double LinearRecoveryMinimum(double integral_0) {
  const double s1 = (-3.0 + std::sqrt(5.0)) / 2.0, s2 = (-3.0 - std::sqrt(5.0)) / 2.0;
  const double xe0 = 0.5, dxe0 = -3.0 * xe0 + (integral_0 - 0.5);
  const double a = (dxe0 - s2 * xe0) / (s1 - s2), b = xe0 - a;
  double minimum = xe0;
  for (double t = 0.0; t < 60.0; t += 1e-4) {
    minimum = std::min(minimum, a * std::exp(s1 * t) + b * std::exp(s2 * t));
  }
  return 0.5 + minimum;
}

TEST(PidTest, ConditionalIntegrationBoundsTheIntegralAndRecoversLinearly) {
  const WindupRun run = RunWindup(AntiWindupMode::kConditional);
  // The integral only grows while the output is inside its limits: here it never was.
  EXPECT_LE(run.max_abs_integral_saturated, 1.0);
  // Once the setpoint is reachable the loop is linear again, from the integral that
  // anti-windup left: its undershoot is exactly the linear response's (0.339).
  EXPECT_NEAR(run.min_x_after_20_s, LinearRecoveryMinimum(run.integral_at_20_s), 0.003);
  EXPECT_NEAR(run.x_at_30_s, 0.5, 0.01);
  EXPECT_LT(run.settled_after_s, 10.0);
}

TEST(PidTest, BackCalculationBoundsTheIntegralAndRecoversWithoutUndershoot) {
  const WindupRun run = RunWindup(AntiWindupMode::kBackCalculation);
  // Saturated steady state: ki e + kb (1 - kp e - I) = 0 with e = 2 - 1: I = 1.
  EXPECT_LE(run.max_abs_integral_saturated, 1.0 + 1e-6);
  EXPECT_NEAR(run.integral_at_20_s, 1.0, 1e-3);
  EXPECT_NEAR(run.min_x_after_20_s, LinearRecoveryMinimum(run.integral_at_20_s), 0.003);
  EXPECT_GT(run.min_x_after_20_s, 0.5 - 0.005);
  EXPECT_LT(run.settled_after_s, 10.0);
}

TEST(PidTest, WithoutAntiWindupTheIntegralWindsUpAndRecoveryIsLate) {
  // The contrast that shows the two tests above can fail: I ~ integral of e ~ 20, and
  // it must unwind at 0.5 per second before the output leaves its limit.
  const WindupRun run = RunWindup(AntiWindupMode::kNone);
  EXPECT_GT(run.max_abs_integral_saturated, 15.0);
  EXPECT_GT(run.x_at_30_s, 0.99);
  EXPECT_GT(run.settled_after_s, 40.0);
}

TEST(PidTest, DerivativeOnMeasurementGivesNoSetpointKick) {
  PidGains gains;
  gains.kd = 5.0;
  Pid pid(gains);
  EXPECT_DOUBLE_EQ(pid.Update(0.0, 1.0, 0.01), 0.0);
  EXPECT_DOUBLE_EQ(pid.Update(100.0, 1.0, 0.01), 0.0);   // setpoint step: no kick
  EXPECT_NEAR(pid.Update(100.0, 1.1, 0.01), -5.0 * 10.0, 1e-9);  // y' = 10
}

TEST(PidTest, FilteredDerivativeOfARampConvergesToTheSlope) {
  PidGains gains;
  gains.kd = 1.0;
  gains.derivative_filter_s = 0.1;
  Pid pid(gains);
  double u = 0.0;
  for (int k = 0; k <= 1000; ++k) u = pid.Update(0.0, 2.0 * k * 1e-3, 1e-3);
  // The filter's lag has decayed by e^-10 after 1 s.
  EXPECT_NEAR(u, -2.0, 2.0 * std::exp(-9.0));
}

TEST(PidTest, PdOnADoubleIntegratorFollowsTheCriticallyDampedResponse) {
  // x'' = u, u = kp (r - x) - kd x' with kp = w^2, kd = 2 w:
  // x(t) = r (1 - (1 + w t) e^(-w t)).
  const double w = 1.5;
  PidGains gains;
  gains.kp = w * w;
  gains.kd = 2.0 * w;
  Pid pid(gains);
  double x = 0.0, v = 0.0;
  const double dt_s = 1e-4;
  double max_error = 0.0;
  for (int k = 0; k < 60000; ++k) {
    const double t_s = k * dt_s;
    const double u = pid.UpdateWithRate(1.0 - x, v, dt_s);
    x += v * dt_s + 0.5 * u * dt_s * dt_s;
    v += u * dt_s;
    const double expected = 1.0 - (1.0 + w * (t_s + dt_s)) * std::exp(-w * (t_s + dt_s));
    max_error = std::max(max_error, std::abs(x - expected));
  }
  EXPECT_LT(max_error, 1e-3);
}

TEST(PidTest, HeadingErrorWrapsTheShortWayRound) {
  PidGains gains;
  gains.kp = 1.0;
  AnglePid pid(gains);
  // 350 deg -> 10 deg is a +20 deg turn, 10 -> 350 a -20 deg turn.
  EXPECT_NEAR(pid.Update(10.0 * kDeg, 350.0 * kDeg, 0.01), 20.0 * kDeg, 1e-12);
  pid.Reset();
  EXPECT_NEAR(pid.Update(350.0 * kDeg, 10.0 * kDeg, 0.01), -20.0 * kDeg, 1e-12);
  pid.Reset();
  EXPECT_NEAR(pid.Update(-170.0 * kDeg, 170.0 * kDeg, 0.01), 20.0 * kDeg, 1e-12);
  EXPECT_NEAR(pid.UpdateWithRate(10.0 * kDeg, 350.0 * kDeg, 0.0, 0.01), 20.0 * kDeg, 1e-12);
}

TEST(PidTest, HeadingDerivativeIsContinuousAcrossTheWrap) {
  PidGains gains;
  gains.kd = 1.0;
  AnglePid pid(gains);
  pid.Update(0.0, 359.0 * kDeg, 0.1);
  // 359 deg -> 1 deg (= 361 deg) in 0.1 s is +20 deg/s, not -3580 deg/s.
  EXPECT_NEAR(pid.Update(0.0, 1.0 * kDeg, 0.1), -20.0 * kDeg, 1e-9);
}

TEST(PidTest, WrapToPi) {
  EXPECT_NEAR(WrapToPi(3.0 * std::numbers::pi), std::numbers::pi, 1e-12);
  EXPECT_NEAR(WrapToPi(-std::numbers::pi), std::numbers::pi, 1e-12);
  EXPECT_NEAR(WrapToPi(-3.5 * std::numbers::pi), 0.5 * std::numbers::pi, 1e-12);
  EXPECT_NEAR(WrapToPi(0.25), 0.25, 1e-15);
}

TEST(PidTest, SpecGainsKeepDefaultLimitsAndRejectBadValues) {
  PidGains defaults;
  defaults.output_min = -3.0;
  defaults.output_max = 4.0;
  v1::PidSpec spec;
  spec.set_kp(2.0);
  spec.set_ki(0.5);
  PidGains gains = PidGainsFromSpec(spec, defaults, "mission.autopilot.depth");
  EXPECT_DOUBLE_EQ(gains.output_min, -3.0);
  EXPECT_DOUBLE_EQ(gains.output_max, 4.0);
  EXPECT_DOUBLE_EQ(gains.back_calculation_gain_per_s, 0.25);
  EXPECT_EQ(gains.anti_windup, AntiWindupMode::kConditional);
  spec.set_kd(-1.0);
  EXPECT_THAT([&] { PidGainsFromSpec(spec, defaults, "mission.autopilot.depth"); },
              ::testing::ThrowsMessage<std::invalid_argument>(
                  ::testing::HasSubstr("mission.autopilot.depth.kd must be finite and >= 0, "
                                       "got -1")));
  spec.set_kd(0.0);
  spec.set_output_min(2.0);
  spec.set_output_max(1.0);
  EXPECT_THAT([&] { PidGainsFromSpec(spec, defaults, "mission.autopilot.depth"); },
              ::testing::ThrowsMessage<std::invalid_argument>(
                  ::testing::HasSubstr("output_min must be <= output_max, got 2 > 1")));
}

}  // namespace
}  // namespace bathyray
