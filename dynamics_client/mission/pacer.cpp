#include "dynamics_client/mission/pacer.h"

#include <algorithm>
#include <thread>

namespace bathyray {

Pacer::Pacer(const v1::Pacing& pacing, Clock::time_point start)
    : real_time_(pacing.mode() == v1::Pacing::REAL_TIME),
      speedup_(pacing.speedup() > 0.0 ? pacing.speedup() : 1.0),
      start_(start) {}

Pacer::Clock::time_point Pacer::WallTimeOf(double t_s) const {
  return start_ + std::chrono::duration_cast<Clock::duration>(
                      std::chrono::duration<double>(t_s / speedup_));
}

void Pacer::WaitUntil(double t_s) const {
  if (!real_time_) return;
  std::this_thread::sleep_until(WallTimeOf(t_s));
}

bool Pacer::IsLate(double t_s, double deadline_s, Clock::time_point arrival) const {
  return real_time_ && arrival > WallTimeOf(t_s + deadline_s);
}

double Pacer::LagBehind(double t_s) const {
  if (!real_time_) return 0.0;
  const double wall_s = std::chrono::duration<double>(Clock::now() - start_).count();
  return std::max(0.0, wall_s * speedup_ - t_s);
}

}  // namespace bathyray
