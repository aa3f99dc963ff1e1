// The lawnmower (boustrophedon) survey pattern: parallel track lines over a rectangle
// or a convex polygon, in the horizontal plane of W ((north, east), metres).
//
// With a the unit vector along the line heading and r the unit vector to its right
// (heading + 90 deg), every vertex has a cross-track coordinate c = (p - p0) . r.
// Over the area's width w = c_max - c_min the pattern lays n = ceil(w / spacing)
// lines spaced exactly `line_spacing_m` apart, centred:
//   c_i = c_min + (w - (n - 1) spacing) / 2 + i spacing,  i = 0 .. n-1,
// so the margin at either side is (w - (n - 1) spacing) / 2 <= spacing / 2 and every
// point of the area lies within spacing / 2 of a line. Line i spans the along-track
// extent of the area clipped to its band [c_i - spacing/2, c_i + spacing/2] (for a
// rectangle: its length), extended by line_extension_m at both ends. Even lines run
// along +a, odd ones along -a; the first starts at the smallest along-track coordinate
// (the rectangle's origin corner).
//
// Built once per mission (allocates); thread safe.
#pragma once

#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "bathyray/v1/mission.pb.h"

namespace bathyray {

struct SurveyLine {
  Eigen::Vector2d start_NE_m = Eigen::Vector2d::Zero();
  Eigen::Vector2d end_NE_m = Eigen::Vector2d::Zero();
  // c_i - c_min, m.
  double cross_offset_m = 0.0;
};

struct SurveyPattern {
  // The area's corners, (north, east) m, in the order given (rectangle: origin, along
  // the length, then across).
  std::vector<Eigen::Vector2d> area_NE_m;
  double line_heading_rad = 0.0;
  double line_spacing_m = 0.0;
  std::vector<SurveyLine> lines;
  // start_0, end_0, start_1, end_1, ...: the track the vehicle flies.
  std::vector<Eigen::Vector2d> Waypoints() const;
};

// At most this many lines (a guard against a spacing typed in the wrong unit).
inline constexpr int kMaxSurveyLines = 100000;

// Builds the pattern of survey.area, line_spacing_m and line_extension_m. Throws
// std::invalid_argument naming the field under `field` (e.g.
// "mission.survey.rectangle.width_m must be finite and > 0, got -5") when: no area is
// given; a coordinate or heading is not finite; length or width is not > 0; a polygon
// has < 3 vertices, a repeated consecutive vertex, zero area or is not convex
// (a reflex corner or a self-intersecting outline); line_spacing_m is not finite and
// > 0 or would give more than kMaxSurveyLines lines; line_extension_m is not finite and
// >= 0.
SurveyPattern MakeLawnmowerPattern(const v1::SurveyMission& survey, std::string_view field);

}  // namespace bathyray
