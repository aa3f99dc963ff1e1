#include "dynamics_client/guidance/survey_pattern.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace bathyray {
namespace {

using ::testing::HasSubstr;

double DistanceToSegment(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                         const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (p - (a + t * ab)).norm();
}

double DistanceToTrack(const SurveyPattern& pattern, const Eigen::Vector2d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const SurveyLine& line : pattern.lines) {
    best = std::min(best, DistanceToSegment(p, line.start_NE_m, line.end_NE_m));
  }
  return best;
}

bool InsideConvex(const std::vector<Eigen::Vector2d>& polygon, const Eigen::Vector2d& p) {
  int sign = 0;
  for (size_t i = 0; i < polygon.size(); ++i) {
    const Eigen::Vector2d e = polygon[(i + 1) % polygon.size()] - polygon[i];
    const Eigen::Vector2d q = p - polygon[i];
    const double cross = e.x() * q.y() - e.y() * q.x();
    const int s = cross > 0.0 ? 1 : (cross < 0.0 ? -1 : 0);
    if (s == 0) continue;
    if (sign != 0 && s != sign) return false;
    sign = s;
  }
  return true;
}

// The largest distance from a dense grid of points of the area to the track lines.
double WorstCoverage(const SurveyPattern& pattern, int samples_per_axis) {
  Eigen::Vector2d lo = pattern.area_NE_m[0], hi = pattern.area_NE_m[0];
  for (const auto& v : pattern.area_NE_m) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  double worst = 0.0;
  for (int i = 0; i <= samples_per_axis; ++i) {
    for (int j = 0; j <= samples_per_axis; ++j) {
      const Eigen::Vector2d p(lo.x() + (hi.x() - lo.x()) * i / samples_per_axis,
                              lo.y() + (hi.y() - lo.y()) * j / samples_per_axis);
      if (!InsideConvex(pattern.area_NE_m, p)) continue;
      worst = std::max(worst, DistanceToTrack(pattern, p));
    }
  }
  // The corners too (exactly on the boundary).
  for (const auto& v : pattern.area_NE_m) worst = std::max(worst, DistanceToTrack(pattern, v));
  return worst;
}

v1::SurveyMission Rectangle(double heading_deg, double length_m, double width_m,
                            double spacing_m) {
  v1::SurveyMission survey;
  auto* rect = survey.mutable_rectangle();
  rect->set_origin_north_m(100.0);
  rect->set_origin_east_m(-40.0);
  rect->set_heading_deg(heading_deg);
  rect->set_length_m(length_m);
  rect->set_width_m(width_m);
  survey.set_line_spacing_m(spacing_m);
  survey.set_altitude_m(5.0);
  survey.set_speed_mps(1.5);
  return survey;
}

TEST(SurveyPatternTest, RectangleLinesAreSpacedExactlyAndCoverTheArea) {
  const double spacing_m = 7.0;
  const double width_m = 52.0;  // 52 / 7 = 7.43 -> 8 lines, margins (52 - 49) / 2 = 1.5
  const SurveyPattern pattern =
      MakeLawnmowerPattern(Rectangle(30.0, 120.0, width_m, spacing_m), "survey");
  ASSERT_EQ(pattern.lines.size(), 8u);
  const double heading = 30.0 * std::numbers::pi / 180.0;
  const Eigen::Vector2d along(std::cos(heading), std::sin(heading));
  const Eigen::Vector2d right(-along.y(), along.x());
  const Eigen::Vector2d origin(100.0, -40.0);
  for (size_t i = 0; i < pattern.lines.size(); ++i) {
    const SurveyLine& line = pattern.lines[i];
    const Eigen::Vector2d direction = line.end_NE_m - line.start_NE_m;
    EXPECT_NEAR(direction.norm(), 120.0, 1e-9);
    // Alternating direction along the heading.
    EXPECT_NEAR(direction.normalized().dot(along), i % 2 == 0 ? 1.0 : -1.0, 1e-12);
    // Cross-track offset of the whole line: margin + i * spacing, exactly.
    EXPECT_NEAR((line.start_NE_m - origin).dot(right), 1.5 + spacing_m * static_cast<double>(i),
                1e-9);
    EXPECT_NEAR((line.end_NE_m - origin).dot(right), 1.5 + spacing_m * static_cast<double>(i),
                1e-9);
    EXPECT_NEAR(line.cross_offset_m, 1.5 + spacing_m * static_cast<double>(i), 1e-9);
  }
  // The first line starts at the origin corner's end of the length.
  EXPECT_NEAR((pattern.lines[0].start_NE_m - origin).dot(along), 0.0, 1e-9);
  const double worst = WorstCoverage(pattern, 200);
  EXPECT_LE(worst, spacing_m / 2.0 + 1e-9);
  EXPECT_GT(worst, 0.49 * spacing_m);  // midway between lines: the bound is tight
}

TEST(SurveyPatternTest, ExactMultipleOfTheSpacingPutsMarginsAtHalfASpacing) {
  const SurveyPattern pattern = MakeLawnmowerPattern(Rectangle(0.0, 50.0, 30.0, 10.0), "s");
  ASSERT_EQ(pattern.lines.size(), 3u);
  EXPECT_NEAR(pattern.lines[0].cross_offset_m, 5.0, 1e-9);
  EXPECT_NEAR(pattern.lines[2].cross_offset_m, 25.0, 1e-9);
  // Narrower than a spacing: one line down the middle.
  const SurveyPattern narrow = MakeLawnmowerPattern(Rectangle(0.0, 50.0, 4.0, 10.0), "s");
  ASSERT_EQ(narrow.lines.size(), 1u);
  EXPECT_NEAR(narrow.lines[0].cross_offset_m, 2.0, 1e-9);
}

TEST(SurveyPatternTest, TurnsAlternateAndTheTrackIsContinuous) {
  v1::SurveyMission survey = Rectangle(-60.0, 80.0, 45.0, 6.0);
  survey.set_line_extension_m(3.0);
  const SurveyPattern pattern = MakeLawnmowerPattern(survey, "s");
  ASSERT_GE(pattern.lines.size(), 4u);
  const std::vector<Eigen::Vector2d> points = pattern.Waypoints();
  ASSERT_EQ(points.size(), 2 * pattern.lines.size());
  int previous_turn = 0;
  for (size_t i = 0; i + 1 < pattern.lines.size(); ++i) {
    const Eigen::Vector2d line = pattern.lines[i].end_NE_m - pattern.lines[i].start_NE_m;
    EXPECT_NEAR(line.norm(), 86.0, 1e-9);  // 80 m plus 3 m at each end
    const Eigen::Vector2d transfer = pattern.lines[i + 1].start_NE_m - pattern.lines[i].end_NE_m;
    EXPECT_NEAR(transfer.norm(), 6.0, 1e-9);  // straight across to the next line's start
    const double cross = line.x() * transfer.y() - line.y() * transfer.x();
    const int turn = cross > 0.0 ? 1 : -1;  // +1: turning right (clockwise in N-E)
    if (i > 0) {
      EXPECT_EQ(turn, -previous_turn) << "turn " << i;
    }
    previous_turn = turn;
  }
}

TEST(SurveyPatternTest, ConvexPolygonIsCoveredIncludingSlantedEdges) {
  // An obtuse triangle and a pentagon, lines at 20 deg: slanted edges everywhere.
  for (const std::vector<Eigen::Vector2d>& vertices :
       {std::vector<Eigen::Vector2d>{{0, 0}, {10, 90}, {40, 20}},
        std::vector<Eigen::Vector2d>{{0, 0}, {60, -10}, {90, 30}, {50, 70}, {-5, 40}}}) {
    v1::SurveyMission survey;
    for (const auto& v : vertices) {
      auto* vertex = survey.mutable_polygon()->add_vertices();
      vertex->set_north_m(v.x());
      vertex->set_east_m(v.y());
    }
    survey.mutable_polygon()->set_line_heading_deg(20.0);
    survey.set_line_spacing_m(4.0);
    const SurveyPattern pattern = MakeLawnmowerPattern(survey, "s");
    for (size_t i = 1; i < pattern.lines.size(); ++i) {
      EXPECT_NEAR(pattern.lines[i].cross_offset_m - pattern.lines[i - 1].cross_offset_m, 4.0,
                  1e-9);
    }
    EXPECT_LE(WorstCoverage(pattern, 300), 2.0 + 1e-9);
  }
}

std::string ErrorOf(const v1::SurveyMission& survey) {
  try {
    MakeLawnmowerPattern(survey, "mission.survey");
  } catch (const std::invalid_argument& error) {
    return error.what();
  }
  return "";
}

TEST(SurveyPatternTest, RejectsBadAreasNamingFieldAndValue) {
  EXPECT_THAT(ErrorOf(Rectangle(0.0, 50.0, -5.0, 10.0)),
              HasSubstr("mission.survey.rectangle.width_m must be finite and > 0, got -5"));
  EXPECT_THAT(ErrorOf(Rectangle(0.0, 50.0, 5.0, 0.0)),
              HasSubstr("mission.survey.line_spacing_m must be finite and > 0, got 0"));
  EXPECT_THAT(ErrorOf(Rectangle(0.0, 50.0, 5000.0, 0.01)),
              HasSubstr("mission.survey.line_spacing_m 0.01 gives 500000 lines"));
  EXPECT_THAT(ErrorOf(v1::SurveyMission()), HasSubstr("mission.survey: no area given"));

  auto polygon = [](const std::vector<Eigen::Vector2d>& vertices) {
    v1::SurveyMission survey;
    for (const auto& v : vertices) {
      auto* vertex = survey.mutable_polygon()->add_vertices();
      vertex->set_north_m(v.x());
      vertex->set_east_m(v.y());
    }
    survey.set_line_spacing_m(5.0);
    return survey;
  };
  EXPECT_THAT(ErrorOf(polygon({{0, 0}, {10, 0}})),
              HasSubstr("mission.survey.polygon.vertices needs at least 3 vertices, got 2"));
  EXPECT_THAT(ErrorOf(polygon({{0, 0}, {50, 0}, {10, 10}, {50, 50}, {0, 50}})),
              HasSubstr("mission.survey.polygon.vertices: the polygon is not convex"));
  // A pentagram turns twice with every corner the same way.
  std::vector<Eigen::Vector2d> star;
  for (int k = 0; k < 5; ++k) {
    const double angle = 2.0 * std::numbers::pi * 2.0 * k / 5.0;
    star.emplace_back(50.0 * std::cos(angle), 50.0 * std::sin(angle));
  }
  EXPECT_THAT(ErrorOf(polygon(star)), HasSubstr("the outline crosses itself"));
  EXPECT_THAT(ErrorOf(polygon({{0, 0}, {10, 0}, {10, 0}, {0, 10}})),
              HasSubstr("mission.survey.polygon.vertices[2] repeats vertices[1]"));
  EXPECT_THAT(ErrorOf(polygon({{0, 0}, {10, 0}, {20, 0}})), HasSubstr("zero area"));
}

}  // namespace
}  // namespace bathyray
