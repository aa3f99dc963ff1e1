#include "dynamics_client/mission/run_clock.h"

#include <gtest/gtest.h>

namespace bathyray {
namespace {

TEST(RunClockTest, DurationIsRoundedToWholeStepsOfTheDefaultStepWhenUnset) {
  v1::Scenario scenario;
  scenario.set_duration_s(1.004);
  const RunClock clock = MakeRunClock(scenario);
  EXPECT_EQ(clock.step_s, 0.01);
  EXPECT_EQ(clock.steps, 100u);
  EXPECT_EQ(clock.duration_s, 100 * 0.01);

  scenario.set_step_s(0.25);
  scenario.set_duration_s(1.2);  // 4.8 steps: 5
  const RunClock coarse = MakeRunClock(scenario);
  EXPECT_EQ(coarse.steps, 5u);
  EXPECT_EQ(coarse.duration_s, 1.25);
}

TEST(RunClockTest, StepTimesAreRoundedToTheNanosecond) {
  v1::Scenario scenario;
  scenario.set_duration_s(30.0);
  const RunClock clock = MakeRunClock(scenario);
  ASSERT_NE(2999 * 0.01, 29.99);  // what the rounding is for
  EXPECT_EQ(StepTime(clock, 2999), 29.99);
  EXPECT_EQ(StepTime(clock, 0), 0.0);
  EXPECT_EQ(StepTime(clock, clock.steps), 30.0);
}

TEST(RunClockTest, SomethingIsDueFromItsTimeLessANanosecondUntilTheEnd) {
  EXPECT_TRUE(IsDue(0.3, 0.3, 1.0));
  EXPECT_TRUE(IsDue(0.3, 0.3 - 0.5e-9, 1.0));
  EXPECT_FALSE(IsDue(0.3, 0.3 - 2e-9, 1.0));
  EXPECT_TRUE(IsDue(0.3, 0.7, 1.0));  // late steps still take it
  EXPECT_TRUE(IsDue(1.0, 1.0, 1.0));
  EXPECT_FALSE(IsDue(1.0 + 2e-9, 2.0, 1.0));  // never after the run's end
}

}  // namespace
}  // namespace bathyray
