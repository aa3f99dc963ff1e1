// Closed-loop autopilots on URIS (thruster-steered, NEPTUNE's model): the mission
// controller drives the plant; depth, heading and altitude must be reached and held.
#include "dynamics_client/guidance/autopilots.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/dynamics_client/guidance/closed_loop_test_util.h"

namespace bathyray {
namespace {

using testing::Flight;
using testing::kDeg;
using testing::Remus;
using testing::Uris;
using testing::StartState;
using testing::StraightLeg;

TEST(AutopilotsTest, UrisReachesAndHoldsDepthAndHeading) {
  // A leg 1 km long at 120 deg; the vehicle starts on it at 2 m, heading north.
  const double bearing = 120.0 * kDeg;
  const v1::MissionSpec mission =
      StraightLeg(1000.0 * std::cos(bearing), 1000.0 * std::sin(bearing), 10.0, 0.5);
  Flight flight(Uris(), mission, StartState(0.0, 0.0, 2.0, 0.0));
  ASSERT_EQ(flight.controller.steering(), SteeringKind::kThrusters);
  double max_depth_m = 0.0;
  flight.Fly(120.0, 0.01, nullptr,
             [&](const Flight& f) { max_depth_m = std::max(max_depth_m, f.depth_m()); });
  // Hold for another minute: the worst errors over it.
  double worst_depth_error_m = 0.0, worst_heading_error_rad = 0.0, worst_speed_error = 0.0;
  flight.Fly(60.0, 0.01, nullptr, [&](const Flight& f) {
    worst_depth_error_m = std::max(worst_depth_error_m, std::abs(f.depth_m() - 10.0));
    worst_heading_error_rad =
        std::max(worst_heading_error_rad, std::abs(WrapToPi(f.heading_rad() - bearing)));
    worst_speed_error = std::max(worst_speed_error, std::abs(f.plant.state().nu_B(0) - 0.5));
  });
  EXPECT_LT(worst_depth_error_m, 0.1);
  EXPECT_LT(worst_heading_error_rad, 1.0 * kDeg);
  EXPECT_LT(worst_speed_error, 0.02);
  EXPECT_LT(max_depth_m, 10.0 + 0.5);  // no large overshoot on the way down
  EXPECT_NEAR(flight.controller.status().desired_depth_m, 10.0, 1e-12);
}

TEST(AutopilotsTest, UrisTurnsTheShortWayAcrossNorth) {
  // Heading 350 deg, leg at 10 deg: the vehicle turns +20 deg through north; it never
  // heads south of east or west.
  const double bearing = 10.0 * kDeg;
  const v1::MissionSpec mission =
      StraightLeg(1000.0 * std::cos(bearing), 1000.0 * std::sin(bearing), 5.0, 0.3);
  Flight flight(Uris(), mission, StartState(0.0, 0.0, 5.0, -10.0 * kDeg));
  double min_heading = 0.0, max_heading = -1.0;
  double min_yaw_rate = 0.0;
  flight.Fly(10.0, 0.01, nullptr, [&](const Flight& f) {
    min_yaw_rate = std::min(min_yaw_rate, f.plant.state().nu_B(5));
  });
  flight.Fly(80.0, 0.01, nullptr, [&](const Flight& f) {
    min_heading = std::min(min_heading, f.heading_rad());
    max_heading = std::max(max_heading, f.heading_rad());
  });
  EXPECT_GT(min_yaw_rate, -1e-3);  // the first turn is to starboard (r >= 0)
  EXPECT_GT(min_heading, -11.0 * kDeg);
  EXPECT_LT(max_heading, 25.0 * kDeg);
  EXPECT_NEAR(WrapToPi(flight.heading_rad() - bearing), 0.0, 1.0 * kDeg);
}

TEST(AutopilotsTest, UrisHoldsAltitudeOverAFlatSeabed) {
  // Seabed 30 m deep everywhere: altitude = 30 - z. Holding 5 m altitude is z = 25 m.
  v1::MissionSpec mission = StraightLeg(1000.0, 0.0, 0.0, 0.5);
  mission.mutable_waypoints()->mutable_waypoints(0)->set_altitude_m(5.0);
  Flight flight(Uris(), mission, StartState(0.0, 0.0, 3.0, 0.0));
  const auto seabed = [](double, double) { return 30.0; };
  flight.Fly(150.0, 0.01, seabed);
  double worst_altitude_error_m = 0.0;
  flight.Fly(60.0, 0.01, seabed, [&](const Flight& f) {
    worst_altitude_error_m =
        std::max(worst_altitude_error_m, std::abs(f.Altitude([](double, double) { return 30.0; }) - 5.0));
  });
  EXPECT_LT(worst_altitude_error_m, 0.1);
  EXPECT_NEAR(flight.controller.status().desired_altitude_m, 5.0, 1e-12);
  EXPECT_NEAR(flight.controller.status().desired_depth_m, 25.0, 0.01);
}

TEST(AutopilotsTest, AltitudeLoopFollowsASlopingSeabedAndHoldsWithoutAltitude) {
  // Seabed deepening 1 m per 20 m northwards from 20 m: z_d = seabed - 4 m. Then the
  // altitude is lost (NaN): the last depth setpoint is held.
  v1::MissionSpec mission = StraightLeg(2000.0, 0.0, 0.0, 0.5);
  mission.mutable_waypoints()->mutable_waypoints(0)->set_altitude_m(4.0);
  Flight flight(Uris(), mission, StartState(0.0, 0.0, 3.0, 0.0));
  const auto slope = [](double north_m, double) { return 20.0 + north_m / 20.0; };
  flight.Fly(200.0, 0.01, slope);
  const double north_m = flight.plant.state().p_WB_W_m.x();
  // Over a seabed deepening at s = U / 20 = 0.025 m/s the setpoint lags by the seabed
  // filter's time constant (1 s) plus the depth reference model's ramp lag 2 zeta / w
  // (w = 0.3 rad/s); the loop tracks its reference with the rate fed forward:
  // altitude = 4 + s (1 + 2 / 0.3) = 4.19 m.
  EXPECT_NEAR(flight.Altitude(slope), 4.0 + 0.025 * (1.0 + 2.0 / 0.3), 0.02)
      << "north " << north_m;
  const double held_m = flight.controller.status().desired_depth_m;
  flight.Fly(30.0, 0.01, nullptr);
  EXPECT_DOUBLE_EQ(flight.controller.status().desired_depth_m, held_m);
  EXPECT_NEAR(flight.depth_m(), held_m, 0.1);
}

TEST(AutopilotsTest, Remus100ReachesAndHoldsDepthAndHeading) {
  // Fin-steered: heading -> rudder, depth -> pitch -> stern plane, speed -> propeller.
  const double bearing = 45.0 * kDeg;
  const v1::MissionSpec mission =
      StraightLeg(3000.0 * std::cos(bearing), 3000.0 * std::sin(bearing), 15.0, 1.5);
  Flight flight(Remus(), mission, StartState(0.0, 0.0, 2.0, 20.0 * kDeg));
  ASSERT_EQ(flight.controller.steering(), SteeringKind::kFins);
  double max_depth_m = 0.0, max_pitch = 0.0;
  flight.Fly(300.0, 0.01, nullptr, [&](const Flight& f) {
    max_depth_m = std::max(max_depth_m, f.depth_m());
    max_pitch = std::max(max_pitch, std::abs(f.pitch_rad()));
  });
  double worst_depth_error_m = 0.0, worst_heading_error_rad = 0.0, worst_speed_error = 0.0;
  flight.Fly(60.0, 0.01, nullptr, [&](const Flight& f) {
    worst_depth_error_m = std::max(worst_depth_error_m, std::abs(f.depth_m() - 15.0));
    worst_heading_error_rad =
        std::max(worst_heading_error_rad, std::abs(WrapToPi(f.heading_rad() - bearing)));
    worst_speed_error = std::max(worst_speed_error, std::abs(f.plant.state().nu_B(0) - 1.5));
  });
  EXPECT_LT(worst_depth_error_m, 0.1);
  EXPECT_LT(worst_heading_error_rad, 1.0 * kDeg);
  EXPECT_LT(worst_speed_error, 0.02);
  EXPECT_LT(max_depth_m, 15.0 + 0.5);
  EXPECT_LT(max_pitch, 20.0 * kDeg + 2.0 * kDeg);  // the pitch setpoint is clamped to 20 deg
}

TEST(AutopilotsTest, Remus100HoldsAltitudeOverAFlatSeabed) {
  v1::MissionSpec mission = StraightLeg(3000.0, 0.0, 0.0, 1.5);
  mission.mutable_waypoints()->mutable_waypoints(0)->set_altitude_m(8.0);
  Flight flight(Remus(), mission, StartState(0.0, 0.0, 3.0, 0.0));
  const auto seabed = [](double, double) { return 40.0; };
  flight.Fly(300.0, 0.01, seabed);
  double worst_altitude_error_m = 0.0;
  flight.Fly(60.0, 0.01, seabed, [&](const Flight& f) {
    worst_altitude_error_m = std::max(worst_altitude_error_m, std::abs(40.0 - f.depth_m() - 8.0));
  });
  EXPECT_LT(worst_altitude_error_m, 0.1);
}

TEST(AutopilotsTest, DefaultGainsFollowFromUrisModel) {
  ControlAuthority authority;
  authority.steering = SteeringKind::kThrusters;
  authority.nominal_speed_mps = 0.5;
  authority.yaw_moment_max_nm = 19.0;
  authority.heave_force_min_n = -56.0;
  authority.heave_force_max_n = 58.0;
  authority.surge_force_min_n = -66.0;
  authority.surge_force_max_n = 64.0;
  const AutopilotGains gains =
      MakeAutopilotGains(v1::AutopilotSpec(), Uris(), authority, 1026.0, "mission.autopilot");
  // Heading: m = M66 = 1.8123, d = 2.4, w = 0.6: kp = m w^2, kd = max(0, 2 w m - d) = 0.
  EXPECT_NEAR(gains.heading.kp, 1.8123 * 0.36, 1e-9);
  EXPECT_NEAR(gains.heading.kd, 0.0, 1e-9);
  EXPECT_NEAR(gains.heading.ki, 1.8123 * 0.36 * 0.06, 1e-9);
  EXPECT_DOUBLE_EQ(gains.heading.output_max, 19.0);
  // Depth: m = M33 = 59.4462, d = 17.51, w = 0.3.
  EXPECT_NEAR(gains.depth.kp, 59.4462 * 0.09, 1e-6);
  EXPECT_NEAR(gains.depth.kd, 2.0 * 0.3 * 59.4462 - 17.51, 1e-6);
  EXPECT_DOUBLE_EQ(gains.depth.output_min, -56.0);
  // Speed: kp = 2 w m, ki = w^2 m with m = M11, w = 0.5.
  EXPECT_NEAR(gains.speed.kp, 59.4462, 1e-9);
  EXPECT_NEAR(gains.speed.ki, 0.25 * 59.4462, 1e-9);
  EXPECT_DOUBLE_EQ(gains.altitude.kp, 1.0);
  EXPECT_NEAR(gains.max_pitch_rad, 20.0 * kDeg, 1e-12);
}

TEST(AutopilotsTest, SpecOverridesAndBadLimitsAreRejected) {
  ControlAuthority authority;
  authority.yaw_moment_max_nm = 10.0;
  v1::AutopilotSpec spec;
  spec.mutable_heading()->set_kp(3.0);
  const AutopilotGains gains = MakeAutopilotGains(spec, Uris(), authority, 1026.0, "a");
  EXPECT_DOUBLE_EQ(gains.heading.kp, 3.0);
  EXPECT_DOUBLE_EQ(gains.heading.ki, 0.0);  // a PidSpec replaces the whole default
  EXPECT_DOUBLE_EQ(gains.heading.output_max, 10.0);  // except the limits
  spec.set_max_pitch_deg(95.0);
  EXPECT_THAT([&] { MakeAutopilotGains(spec, Uris(), authority, 1026.0, "mission.autopilot"); },
              ::testing::ThrowsMessage<std::invalid_argument>(::testing::HasSubstr(
                  "mission.autopilot.max_pitch_deg must be in [0, 89), got 95")));
  spec.set_max_pitch_deg(0.0);
  spec.set_min_depth_m(5.0);
  spec.set_max_depth_m(2.0);
  EXPECT_THAT([&] { MakeAutopilotGains(spec, Uris(), authority, 1026.0, "mission.autopilot"); },
              ::testing::ThrowsMessage<std::invalid_argument>(::testing::HasSubstr(
                  "mission.autopilot.max_depth_m must be 0 or > min_depth_m = 5, got 2")));
}

}  // namespace
}  // namespace bathyray
