#include "dynamics_client/mission/run_clock.h"

#include <cmath>

namespace bathyray {
namespace {

constexpr double kDefaultStepS = 0.01;

}  // namespace

RunClock MakeRunClock(const v1::Scenario& scenario) {
  RunClock clock;
  clock.step_s = scenario.step_s() > 0.0 ? scenario.step_s() : kDefaultStepS;
  clock.steps = static_cast<uint64_t>(std::llround(scenario.duration_s() / clock.step_s));
  clock.duration_s = static_cast<double>(clock.steps) * clock.step_s;
  return clock;
}

double StepTime(const RunClock& clock, uint64_t step) {
  return std::round(static_cast<double>(step) * clock.step_s * 1e9) / 1e9;
}

bool IsDue(double scheduled_t_s, double t_s, double duration_s) {
  return scheduled_t_s <= t_s + kTimeEpsilonS && scheduled_t_s <= duration_s + kTimeEpsilonS;
}

}  // namespace bathyray
