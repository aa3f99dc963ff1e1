#include "dynamics_client/guidance/los_guidance.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

namespace bathyray {
namespace {

TEST(LosGuidanceTest, CrossTrackAlongTrackAndCourseOnAKnownGeometry) {
  // A leg heading north-east (45 deg); the vehicle 10 m along it and 3 m to its right.
  const Eigen::Vector2d from(10.0, 20.0);
  const Eigen::Vector2d to = from + 100.0 * Eigen::Vector2d(1.0, 1.0).normalized();
  const Eigen::Vector2d along = Eigen::Vector2d(1.0, 1.0).normalized();
  const Eigen::Vector2d right(-along.y(), along.x());
  const Eigen::Vector2d vehicle = from + 10.0 * along + 3.0 * right;
  const LosSteering los = LookaheadLos(from, to, vehicle, 12.0);
  EXPECT_NEAR(los.path_angle_rad, std::numbers::pi / 4.0, 1e-12);
  EXPECT_NEAR(los.along_track_m, 10.0, 1e-12);
  EXPECT_NEAR(los.cross_track_m, 3.0, 1e-12);
  EXPECT_NEAR(los.leg_length_m, 100.0, 1e-12);
  EXPECT_NEAR(los.desired_course_rad, std::numbers::pi / 4.0 - std::atan(3.0 / 12.0), 1e-12);
  EXPECT_NEAR(los.distance_to_end_m, std::hypot(90.0, 3.0), 1e-9);
  // Left of the leg: steer right.
  const LosSteering left = LookaheadLos(from, to, from + 10.0 * along - 3.0 * right, 12.0);
  EXPECT_NEAR(left.cross_track_m, -3.0, 1e-12);
  EXPECT_GT(left.desired_course_rad, std::numbers::pi / 4.0);
}

// F(e) = sqrt(D^2 + e^2) - D ln((D + sqrt(D^2 + e^2)) / e) is an antiderivative of
// sqrt(D^2 + e^2) / e, so e' = -U e / sqrt(D^2 + e^2) gives F(e(t)) = F(e0) - U t.
double F(double e, double lookahead) {
  const double root = std::sqrt(lookahead * lookahead + e * e);
  return root - lookahead * std::log((lookahead + root) / e);
}
double AnalyticCrossTrack(double e0, double lookahead, double speed, double t) {
  const double target = F(e0, lookahead) - speed * t;
  double lo = 1e-300, hi = e0;  // F is increasing in e
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (F(mid, lookahead) < target ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

TEST(LosGuidanceTest, CrossTrackErrorConvergesToZeroAsTheoryPredicts) {
  // A vehicle that flies the desired course exactly at speed U (a unicycle).
  const double speed = 1.5, lookahead = 8.0, e0 = 20.0, dt_s = 1e-3;
  const Eigen::Vector2d from(0.0, 0.0), to(1000.0, 0.0);  // due north
  Eigen::Vector2d p(0.0, e0);                             // 20 m east of the leg
  double previous_e = e0;
  for (int k = 1; k <= 70000; ++k) {
    // Midpoint (RK2) step of p' = U (cos chi_d, sin chi_d).
    const double chi1 = LookaheadLos(from, to, p, lookahead).desired_course_rad;
    const Eigen::Vector2d mid = p + 0.5 * dt_s * speed * Eigen::Vector2d(std::cos(chi1), std::sin(chi1));
    const double chi2 = LookaheadLos(from, to, mid, lookahead).desired_course_rad;
    p += dt_s * speed * Eigen::Vector2d(std::cos(chi2), std::sin(chi2));
    const double e = LookaheadLos(from, to, p, lookahead).cross_track_m;
    ASSERT_LE(e, previous_e + 1e-12) << "e must decrease monotonically, step " << k;
    previous_e = e;
    if (k % 10000 == 0) {
      const double t = k * dt_s;
      EXPECT_NEAR(e, AnalyticCrossTrack(e0, lookahead, speed, t), 1e-6) << "t = " << t;
    }
  }
  EXPECT_LT(previous_e, 1e-3);  // theory: 1.2e-4 m after 70 s
  EXPECT_GT(previous_e, 0.0);   // approached from the right without crossing
}

TEST(LosGuidanceTest, LegCompletesInTheAcceptanceCircleOrWhenPassed) {
  const Eigen::Vector2d from(0.0, 0.0), to(50.0, 0.0);
  EXPECT_FALSE(LegCompleted(LookaheadLos(from, to, {44.0, 3.0}, 10.0), 5.0));
  EXPECT_TRUE(LegCompleted(LookaheadLos(from, to, {46.0, 2.0}, 10.0), 5.0));
  // Missed the circle by 20 m but passed the waypoint's perpendicular.
  EXPECT_TRUE(LegCompleted(LookaheadLos(from, to, {50.5, 20.0}, 10.0), 5.0));
  EXPECT_FALSE(LegCompleted(LookaheadLos(from, to, {49.5, 20.0}, 10.0), 5.0));
}

TEST(LosGuidanceTest, DegenerateLegIsPurePursuit) {
  const Eigen::Vector2d point(5.0, 5.0);
  const LosSteering los = LookaheadLos(point, point, {0.0, 0.0}, 10.0);
  EXPECT_NEAR(los.desired_course_rad, std::numbers::pi / 4.0, 1e-12);
  EXPECT_EQ(los.cross_track_m, 0.0);
}

}  // namespace
}  // namespace bathyray
