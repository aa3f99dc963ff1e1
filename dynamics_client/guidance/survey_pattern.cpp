#include "dynamics_client/guidance/survey_pattern.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>

#include "proto/checks.h"
#include "proto/units.h"

namespace bathyray {
namespace {

double Cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

// Checks that the outline is a simple convex polygon with non-zero area.
void ValidateConvex(const std::vector<Eigen::Vector2d>& vertices, const std::string& field) {
  const size_t n = vertices.size();
  double scale = 0.0;
  for (const auto& v : vertices) scale = std::max(scale, v.cwiseAbs().maxCoeff());
  const double length_tolerance_m = 1e-9 * std::max(1.0, scale);
  int sign = 0;
  double turning_rad = 0.0;
  double twice_area = 0.0;
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d edge = vertices[(i + 1) % n] - vertices[i];
    const Eigen::Vector2d next = vertices[(i + 2) % n] - vertices[(i + 1) % n];
    if (edge.norm() <= length_tolerance_m) {
      std::ostringstream message;
      message << ".vertices[" << (i + 1) % n << "] repeats vertices[" << i << "] ("
              << vertices[i].x() << ", " << vertices[i].y() << ")";
      ThrowInvalidArgument(field, message.str());
    }
    twice_area += Cross2(vertices[i], vertices[(i + 1) % n]);
    const double cross = Cross2(edge, next);
    const double turn = std::atan2(cross, edge.dot(next));
    turning_rad += turn;
    if (std::abs(cross) <= 1e-12 * edge.norm() * next.norm()) continue;  // collinear
    const int s = cross > 0.0 ? 1 : -1;
    if (sign != 0 && s != sign) {
      std::ostringstream message;
      message << ".vertices: the polygon is not convex (reflex corner at vertices["
              << (i + 1) % n << "] = (" << vertices[(i + 1) % n].x() << ", "
              << vertices[(i + 1) % n].y() << "))";
      ThrowInvalidArgument(field, message.str());
    }
    sign = s;
  }
  if (sign == 0 || std::abs(twice_area) <= length_tolerance_m * length_tolerance_m) {
    ThrowInvalidArgument(field, ".vertices: the polygon has zero area");
  }
  if (std::abs(std::abs(turning_rad) - 2.0 * std::numbers::pi) > 1e-6) {
    std::ostringstream message;
    message << ".vertices: the outline crosses itself (total turning "
            << turning_rad / (2.0 * std::numbers::pi) << " turns)";
    ThrowInvalidArgument(field, message.str());
  }
}

// Sutherland-Hodgman clip of a convex polygon (in (along, cross) coordinates) to
// cross >= lo (keep_above) or cross <= lo.
void ClipCross(const std::vector<Eigen::Vector2d>& in, double bound, bool keep_above,
               std::vector<Eigen::Vector2d>* out) {
  out->clear();
  const size_t n = in.size();
  auto inside = [&](const Eigen::Vector2d& p) {
    return keep_above ? p.y() >= bound : p.y() <= bound;
  };
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d& current = in[i];
    const Eigen::Vector2d& next = in[(i + 1) % n];
    const bool current_in = inside(current);
    const bool next_in = inside(next);
    if (current_in) out->push_back(current);
    if (current_in != next_in) {
      const double t = (bound - current.y()) / (next.y() - current.y());
      out->push_back(current + t * (next - current));
    }
  }
}

}  // namespace

std::vector<Eigen::Vector2d> SurveyPattern::Waypoints() const {
  std::vector<Eigen::Vector2d> points;
  points.reserve(2 * lines.size());
  for (const SurveyLine& line : lines) {
    points.push_back(line.start_NE_m);
    points.push_back(line.end_NE_m);
  }
  return points;
}

SurveyPattern MakeLawnmowerPattern(const v1::SurveyMission& survey, std::string_view field) {
  const std::string base(field);
  SurveyPattern pattern;
  switch (survey.area_case()) {
    case v1::SurveyMission::kRectangle: {
      const v1::RectangleArea& rect = survey.rectangle();
      const std::string f = base + ".rectangle";
      RequireFinite(rect.origin_north_m(), f + ".origin_north_m");
      RequireFinite(rect.origin_east_m(), f + ".origin_east_m");
      RequireFinite(rect.heading_deg(), f + ".heading_deg");
      RequirePositive(rect.length_m(), f + ".length_m");
      RequirePositive(rect.width_m(), f + ".width_m");
      pattern.line_heading_rad = rect.heading_deg() * kDegToRad;
      const Eigen::Vector2d along(std::cos(pattern.line_heading_rad),
                                  std::sin(pattern.line_heading_rad));
      const Eigen::Vector2d right(-along.y(), along.x());
      const Eigen::Vector2d origin(rect.origin_north_m(), rect.origin_east_m());
      pattern.area_NE_m = {origin, origin + rect.length_m() * along,
                           origin + rect.length_m() * along + rect.width_m() * right,
                           origin + rect.width_m() * right};
      break;
    }
    case v1::SurveyMission::kPolygon: {
      const v1::PolygonArea& polygon = survey.polygon();
      const std::string f = base + ".polygon";
      RequireFinite(polygon.line_heading_deg(), f + ".line_heading_deg");
      if (polygon.vertices_size() < 3) {
        ThrowInvalidArgument(f, ".vertices needs at least 3 vertices, got ",
                             polygon.vertices_size());
      }
      for (int i = 0; i < polygon.vertices_size(); ++i) {
        const std::string fv = f + ".vertices[" + std::to_string(i) + "]";
        RequireFinite(polygon.vertices(i).north_m(), fv + ".north_m");
        RequireFinite(polygon.vertices(i).east_m(), fv + ".east_m");
        pattern.area_NE_m.emplace_back(polygon.vertices(i).north_m(),
                                       polygon.vertices(i).east_m());
      }
      ValidateConvex(pattern.area_NE_m, f);
      pattern.line_heading_rad = polygon.line_heading_deg() * kDegToRad;
      break;
    }
    default:
      ThrowInvalidArgument(base, ": no area given (set rectangle or polygon)");
  }
  RequirePositive(survey.line_spacing_m(), base + ".line_spacing_m");
  RequireNonNegative(survey.line_extension_m(), base + ".line_extension_m");
  const double spacing_m = survey.line_spacing_m();
  pattern.line_spacing_m = spacing_m;

  // (along, cross) coordinates relative to the first corner.
  const Eigen::Vector2d along(std::cos(pattern.line_heading_rad),
                              std::sin(pattern.line_heading_rad));
  const Eigen::Vector2d right(-along.y(), along.x());
  const Eigen::Vector2d p0 = pattern.area_NE_m.front();
  std::vector<Eigen::Vector2d> local;
  double c_min = std::numeric_limits<double>::infinity();
  double c_max = -c_min;
  for (const auto& p : pattern.area_NE_m) {
    local.emplace_back((p - p0).dot(along), (p - p0).dot(right));
    c_min = std::min(c_min, local.back().y());
    c_max = std::max(c_max, local.back().y());
  }
  const double width_m = c_max - c_min;
  const double line_estimate = std::ceil(width_m / spacing_m - 1e-9);
  if (!(line_estimate <= kMaxSurveyLines)) {
    std::ostringstream message;
    message << ".line_spacing_m " << spacing_m << " gives " << line_estimate
            << " lines over a width of " << width_m << " m (at most " << kMaxSurveyLines << ")";
    ThrowInvalidArgument(base, message.str());
  }
  const int line_count = std::max(1, static_cast<int>(line_estimate));
  const double first_c = c_min + 0.5 * (width_m - (line_count - 1) * spacing_m);

  std::vector<Eigen::Vector2d> above;
  std::vector<Eigen::Vector2d> band;
  for (int i = 0; i < line_count; ++i) {
    const double c = first_c + i * spacing_m;
    ClipCross(local, c - 0.5 * spacing_m, true, &above);
    ClipCross(above, c + 0.5 * spacing_m, false, &band);
    double a_min = std::numeric_limits<double>::infinity();
    double a_max = -a_min;
    for (const auto& q : band) {
      a_min = std::min(a_min, q.x());
      a_max = std::max(a_max, q.x());
    }
    if (band.empty()) {  // cannot happen for |c - c_i| <= spacing/2 inside [c_min, c_max]
      throw std::logic_error("survey band " + std::to_string(i) + " is empty");
    }
    a_min -= survey.line_extension_m();
    a_max += survey.line_extension_m();
    const bool forward = i % 2 == 0;
    SurveyLine line;
    line.cross_offset_m = c - c_min;
    const Eigen::Vector2d start = p0 + (forward ? a_min : a_max) * along + c * right;
    const Eigen::Vector2d end = p0 + (forward ? a_max : a_min) * along + c * right;
    line.start_NE_m = start;
    line.end_NE_m = end;
    pattern.lines.push_back(line);
  }
  return pattern;
}

}  // namespace bathyray
