// Simulated time of a run: fixed steps of step_s (Scenario.step_s; 0.01 s when unset)
// from t = 0 to duration_s, which is Scenario.duration_s rounded to whole steps. Step k
// is at t = k step_s rounded to the nanosecond, so that logs read 29.99, not
// 29.990000000000002. Whatever is scheduled at a time (a frame, a reading) is taken on
// the first step at or after it, within kTimeEpsilonS, and never after duration_s.
//
// Plain values and pure functions; thread safe.
#pragma once

#include <cstdint>

#include "bathyray/v1/scenario.pb.h"

namespace bathyray {

inline constexpr double kTimeEpsilonS = 1e-9;

struct RunClock {
  double step_s = 0.0;
  uint64_t steps = 0;       // the plant steps; step times run from 0 to steps
  double duration_s = 0.0;  // steps * step_s
};

RunClock MakeRunClock(const v1::Scenario& scenario);

// The time of step `step`, s.
double StepTime(const RunClock& clock, uint64_t step);

// Whether something scheduled at scheduled_t_s is due on the step at t_s of a run of
// duration_s.
bool IsDue(double scheduled_t_s, double t_s, double duration_s);

}  // namespace bathyray
