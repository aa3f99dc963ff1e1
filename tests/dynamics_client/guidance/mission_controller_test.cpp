#include "dynamics_client/guidance/mission_controller.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "dynamics_client/guidance/los_guidance.h"
#include "dynamics_client/guidance/survey_pattern.h"
#include "tests/dynamics_client/guidance/closed_loop_test_util.h"

namespace bathyray {
namespace {

using ::testing::HasSubstr;
using testing::Flight;
using testing::kDeg;
using testing::LoadVehicle;
using testing::Uris;
using testing::StartState;
using testing::StraightLeg;

v1::MissionSpec Square(double side_m, double depth_m) {
  v1::MissionSpec mission;
  auto* wm = mission.mutable_waypoints();
  wm->set_speed_mps(0.6);
  for (const auto& [n, e] : std::vector<std::pair<double, double>>{
           {side_m, 0.0}, {side_m, side_m}, {0.0, side_m}, {0.0, 0.0}}) {
    auto* w = wm->add_waypoints();
    w->set_north_m(n);
    w->set_east_m(e);
    w->set_depth_m(depth_m);
  }
  return mission;
}

TEST(MissionControllerTest, WaypointMissionVisitsAllWaypointsInOrder) {
  const v1::MissionSpec mission = Square(30.0, 6.0);
  Flight flight(Uris(), mission, StartState(0.0, 0.0, 6.0, 0.0));
  ASSERT_EQ(flight.controller.waypoints().size(), 4u);
  const double radius_m = flight.controller.waypoints()[0].acceptance_radius_m;
  EXPECT_DOUBLE_EQ(radius_m, 2.0);  // URIS is 0.6 m across: the 2 m floor
  std::vector<size_t> order;
  std::vector<double> miss_m;  // closest approach to each waypoint before switching
  double closest_m = 1e9;
  size_t active = 0;
  double finish_s = -1.0;
  flight.Fly(400.0, 0.01, nullptr, [&](const Flight& f) {
    const MissionStatus& status = f.controller.status();
    if (active < 4) {
      const auto& w = f.controller.waypoints()[active];
      closest_m = std::min(closest_m, std::hypot(f.plant.state().p_WB_W_m.x() - w.north_m,
                                                 f.plant.state().p_WB_W_m.y() - w.east_m));
    }
    if (status.active_waypoint != active) {
      ASSERT_EQ(status.active_waypoint, active + 1) << "skipped a waypoint at t " << f.t_s;
      order.push_back(active);
      miss_m.push_back(closest_m);
      closest_m = 1e9;
      active = status.active_waypoint;
    }
    if (status.finished && finish_s < 0.0) finish_s = f.t_s;
  });
  EXPECT_EQ(order, (std::vector<size_t>{0, 1, 2, 3}));
  for (size_t i = 0; i < miss_m.size(); ++i) EXPECT_LE(miss_m[i], radius_m + 0.05) << i;
  EXPECT_TRUE(flight.controller.finished());
  EXPECT_GT(finish_s, 4 * 30.0 / 0.6 * 0.8);  // ~200 s of track at 0.6 m/s
  // Finished: stopped, holding depth.
  EXPECT_NEAR(flight.plant.state().nu_B(0), 0.0, 0.05);
  EXPECT_NEAR(flight.depth_m(), 6.0, 0.1);
  EXPECT_EQ(flight.controller.status().active_waypoint, 4u);
  EXPECT_DOUBLE_EQ(flight.controller.status().desired_speed_mps, 0.0);
}

TEST(MissionControllerTest, ClosedLoopCrossTrackErrorConvergesOnAStraightLeg) {
  // waypoints[0] at 15 m east is inside its 16 m acceptance circle at once, so the
  // leg is (0, 15) -> (400, 15) and the vehicle starts 15 m to its left.
  v1::MissionSpec mission;
  auto* wm = mission.mutable_waypoints();
  wm->set_speed_mps(0.8);
  wm->set_lookahead_m(6.0);
  auto* w0 = wm->add_waypoints();
  w0->set_north_m(0.0);
  w0->set_east_m(15.0);
  w0->set_depth_m(4.0);
  w0->set_acceptance_radius_m(16.0);
  auto* w1 = wm->add_waypoints();
  w1->set_north_m(400.0);
  w1->set_east_m(15.0);
  Flight flight(Uris(), mission, StartState(0.0, 0.0, 4.0, 0.0));
  flight.Fly(0.01, 0.01);
  ASSERT_EQ(flight.controller.status().active_waypoint, 1u);
  EXPECT_NEAR(flight.controller.status().cross_track_error_m, -15.0, 0.01);
  flight.Fly(150.0, 0.01);
  double worst_m = 0.0, worst_status_m = 0.0;
  flight.Fly(100.0, 0.01, nullptr, [&](const Flight& f) {
    // The truth: the leg is the line east = 15 m, heading north.
    worst_m = std::max(worst_m, std::abs(f.plant.state().p_WB_W_m.y() - 15.0));
    worst_status_m =
        std::max(worst_status_m, std::abs(f.controller.status().cross_track_error_m));
  });
  EXPECT_LT(worst_m, 0.1);
  EXPECT_LT(worst_status_m, 0.1);
}

TEST(MissionControllerTest, SurveyIsFlownLineByLine) {
  v1::MissionSpec mission;
  auto* survey = mission.mutable_survey();
  auto* rect = survey->mutable_rectangle();
  rect->set_origin_north_m(10.0);
  rect->set_origin_east_m(0.0);
  rect->set_heading_deg(0.0);
  rect->set_length_m(40.0);
  rect->set_width_m(24.0);
  survey->set_line_spacing_m(8.0);  // 3 lines at east 4, 12, 20
  survey->set_line_extension_m(6.0);
  survey->set_depth_m(5.0);
  survey->set_speed_mps(0.6);
  Flight flight(Uris(), mission, StartState(0.0, 4.0, 5.0, 0.0));
  ASSERT_EQ(flight.controller.waypoints().size(), 6u);
  const SurveyPattern pattern = MakeLawnmowerPattern(mission.survey(), "survey");
  // Over the middle of each line (inside the area), the track stays on the line.
  std::vector<double> worst_off_line_m(3, 0.0);
  std::vector<int> samples(3, 0);
  flight.Fly(500.0, 0.01, nullptr, [&](const Flight& f) {
    const size_t wp = f.controller.status().active_waypoint;
    if (wp % 2 == 1 && wp < 6) {  // flying line wp / 2
      const size_t line = wp / 2;
      const double north_m = f.plant.state().p_WB_W_m.x();
      if (north_m > 15.0 && north_m < 45.0) {
        worst_off_line_m[line] = std::max(
            worst_off_line_m[line],
            std::abs(f.plant.state().p_WB_W_m.y() - pattern.lines[line].start_NE_m.y()));
        ++samples[line];
      }
    }
  });
  EXPECT_TRUE(flight.controller.finished());
  for (size_t line = 0; line < 3; ++line) {
    EXPECT_GT(samples[line], 1000) << line;
    EXPECT_LT(worst_off_line_m[line], 0.5) << line;
  }
}

TEST(MissionControllerTest, KinematicVehicleFollowsTheLegWithBodyVelocityCommands) {
  const VehicleModel kinematic = LoadVehicle("uris.yaml", true);
  const v1::MissionSpec mission = StraightLeg(0.0, 100.0, 8.0, 1.0);  // due east
  Flight flight(kinematic, mission, StartState(0.0, 0.0, 3.0, 0.0));
  ASSERT_EQ(flight.controller.steering(), SteeringKind::kKinematic);
  flight.Fly(40.0, 0.01);
  EXPECT_NEAR(WrapToPi(flight.heading_rad() - 90.0 * kDeg), 0.0, 0.5 * kDeg);
  EXPECT_NEAR(flight.depth_m(), 8.0, 0.01);
  EXPECT_DOUBLE_EQ(flight.commands.body_velocity_B(0), 1.0);
  flight.Fly(70.0, 0.01);
  EXPECT_TRUE(flight.controller.finished());
}

TEST(MissionControllerTest, StatusColumnsMatchTheStatus) {
  MissionStatus status;
  status.active_waypoint = 3;
  status.finished = true;
  status.desired_heading_rad = 0.5;
  status.cross_track_error_m = -2.0;
  const auto values = MissionStatusColumnValues(status);
  const auto& names = MissionStatusColumnNames();
  ASSERT_EQ(names.size(), values.size());
  EXPECT_EQ(names[0], "mission_waypoint");
  EXPECT_DOUBLE_EQ(values[0], 3.0);
  EXPECT_DOUBLE_EQ(values[1], 1.0);
  EXPECT_EQ(names[2], "desired_heading_rad");
  EXPECT_DOUBLE_EQ(values[2], 0.5);
  EXPECT_EQ(names[7], "cross_track_error_m");
  EXPECT_DOUBLE_EQ(values[7], -2.0);
  EXPECT_TRUE(std::isnan(values[6]));  // desired pitch: not a fin-steered vehicle
}

std::string ErrorOf(const v1::MissionSpec& mission) {
  try {
    MissionController controller(mission, Uris());
  } catch (const std::invalid_argument& error) {
    return error.what();
  }
  return "";
}

TEST(MissionControllerTest, RejectsBadMissionsNamingFieldAndValue) {
  EXPECT_THAT(ErrorOf(v1::MissionSpec()), HasSubstr("mission: no mission given"));
  v1::MissionSpec mission = StraightLeg(10.0, 0.0, -1.0, 0.5);
  EXPECT_THAT(ErrorOf(mission),
              HasSubstr("mission.waypoints.waypoints[0].depth_m must be finite and >= 0, got -1"));
  mission = StraightLeg(10.0, 0.0, 1.0, 0.0);
  EXPECT_THAT(ErrorOf(mission), HasSubstr("mission.waypoints.waypoints[0].speed_mps: no speed"));
  mission = StraightLeg(10.0, 0.0, 1.0, 0.5);
  mission.mutable_waypoints()->mutable_waypoints(0)->set_altitude_m(-3.0);
  EXPECT_THAT(ErrorOf(mission), HasSubstr("waypoints[0].altitude_m must be finite and > 0, got -3"));
  mission = StraightLeg(std::nan(""), 0.0, 1.0, 0.5);
  EXPECT_THAT(ErrorOf(mission), HasSubstr("waypoints[0].north_m must be finite, got nan"));
  v1::MissionSpec survey;
  survey.mutable_survey()->set_speed_mps(1.0);
  survey.mutable_survey()->set_depth_m(3.0);
  survey.mutable_survey()->set_line_spacing_m(5.0);
  EXPECT_THAT(ErrorOf(survey), HasSubstr("mission.survey: no area given"));
  survey.mutable_survey()->clear_depth_m();
  EXPECT_THAT(ErrorOf(survey), HasSubstr("mission.survey: no vertical reference"));
  mission = StraightLeg(10.0, 0.0, 1.0, 0.5);
  mission.mutable_autopilot()->mutable_speed()->set_ki(-2.0);
  EXPECT_THAT(ErrorOf(mission), HasSubstr("mission.autopilot.speed.ki must be finite and >= 0"));
}

TEST(MissionControllerTest, RejectsAVehicleThatCannotSteer) {
  // Only URIS's two surge thrusters: no heave.
  v1::VehicleSpec spec;
  LoadMessageFile(std::string(BATHYRAY_SOURCE_DIR) + "/dynamics_client/vehicles/uris.yaml", &spec);
  spec.mutable_thrusters()->DeleteSubrange(2, 2);
  const VehicleModel model = MakeVehicleModel(spec);
  EXPECT_THAT([&] { MissionController controller(StraightLeg(10.0, 0.0, 1.0, 0.5), model); },
              ::testing::ThrowsMessage<std::invalid_argument>(
                  HasSubstr("cannot produce surge, heave and yaw independently")));
}

}  // namespace
}  // namespace bathyray
