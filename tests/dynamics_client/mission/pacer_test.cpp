#include "dynamics_client/mission/pacer.h"

#include <gtest/gtest.h>

namespace bathyray {
namespace {

using std::chrono::milliseconds;

TEST(PacerTest, OfflineIsNeverLateAndNeverWaits) {
  v1::Pacing pacing;
  const Pacer pacer(pacing, Pacer::Clock::now() + std::chrono::hours(1));
  EXPECT_FALSE(pacer.real_time());
  pacer.WaitUntil(1e6);  // returns at once although t is an hour ahead
  EXPECT_FALSE(pacer.IsLate(0.0, 0.1, Pacer::Clock::now() + std::chrono::hours(2)));
}

TEST(PacerTest, RealTimeMapsSimulatedTimeOntoTheWallClockScaledBySpeedup) {
  v1::Pacing pacing;
  pacing.set_mode(v1::Pacing::REAL_TIME);
  pacing.set_speedup(4.0);
  const Pacer::Clock::time_point start{};
  const Pacer pacer(pacing, start);
  EXPECT_TRUE(pacer.real_time());
  EXPECT_EQ(pacer.WallTimeOf(2.0), start + milliseconds(500));
  // A frame of t = 2 s with 0.4 s of deadline is due by wall 0.6 s.
  EXPECT_FALSE(pacer.IsLate(2.0, 0.4, start + milliseconds(599)));
  EXPECT_TRUE(pacer.IsLate(2.0, 0.4, start + milliseconds(601)));
}

TEST(PacerTest, SpeedupZeroMeansOne) {
  v1::Pacing pacing;
  pacing.set_mode(v1::Pacing::REAL_TIME);
  const Pacer pacer(pacing, Pacer::Clock::time_point{});
  EXPECT_EQ(pacer.speedup(), 1.0);
  EXPECT_EQ(pacer.WallTimeOf(1.5), Pacer::Clock::time_point{} + milliseconds(1500));
}

TEST(PacerTest, PostponeMovesTheWholeScheduleByThePause) {
  v1::Pacing pacing;
  pacing.set_mode(v1::Pacing::REAL_TIME);
  pacing.set_speedup(2.0);
  Pacer pacer(pacing, Pacer::Clock::time_point{});
  pacer.Postpone(milliseconds(300));
  pacer.Postpone(milliseconds(200));
  EXPECT_EQ(pacer.WallTimeOf(1.0), Pacer::Clock::time_point{} + milliseconds(1000));
  EXPECT_FALSE(pacer.IsLate(1.0, 0.0, Pacer::Clock::time_point{} + milliseconds(999)));
  EXPECT_TRUE(pacer.IsLate(1.0, 0.0, Pacer::Clock::time_point{} + milliseconds(1001)));
}

}  // namespace
}  // namespace bathyray
