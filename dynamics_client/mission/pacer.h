// Pacing of a run: how simulated time maps onto the wall clock.
//   OFFLINE:   as fast as possible; nothing waits for the clock.
//   REAL_TIME: simulated time t is reached at wall time start + t / speedup; the
//              dynamics sleep until then and never wait for a frame. A frame is late
//              when its result arrives after start + (t_frame + deadline) / speedup.
#pragma once

#include <chrono>

#include "bathyray/v1/scenario.pb.h"

namespace bathyray {

class Pacer {
 public:
  using Clock = std::chrono::steady_clock;

  explicit Pacer(const v1::Pacing& pacing, Clock::time_point start = Clock::now());

  bool real_time() const { return real_time_; }
  double speedup() const { return speedup_; }
  // Sleeps until simulated time t_s is due (REAL_TIME); returns at once when OFFLINE.
  void WaitUntil(double t_s) const;
  // The wall time at which simulated time t_s is due.
  Clock::time_point WallTimeOf(double t_s) const;
  // Whether a frame of simulated time t_s that arrived at `arrival` is late, with
  // deadline_s of simulated time allowed. Never late when OFFLINE.
  bool IsLate(double t_s, double deadline_s, Clock::time_point arrival) const;
  // Moves the whole schedule later by `pause` (the run was paused that long).
  void Postpone(Clock::duration pause) { start_ += pause; }
  // Simulated seconds by which the run is behind the wall clock at t_s (>= 0).
  double LagBehind(double t_s) const;

 private:
  bool real_time_;
  double speedup_;
  Clock::time_point start_;
};

}  // namespace bathyray
