#include "dynamics_client/mission/operating_area.h"

#include <cmath>
#include <set>
#include <stdexcept>

namespace bathyray {
namespace {

double Cross(double ax, double ay, double bx, double by) { return ax * by - ay * bx; }

// Proper crossing of segments p0p1 and q0q1 (touching at an end does not count).
bool SegmentsCross(const v1::PolygonVertex& p0, const v1::PolygonVertex& p1,
                   const v1::PolygonVertex& q0, const v1::PolygonVertex& q1) {
  const auto side = [](const v1::PolygonVertex& a, const v1::PolygonVertex& b,
                       const v1::PolygonVertex& c) {
    return Cross(b.north_m() - a.north_m(), b.east_m() - a.east_m(), c.north_m() - a.north_m(),
                 c.east_m() - a.east_m());
  };
  const double d1 = side(p0, p1, q0), d2 = side(p0, p1, q1);
  const double d3 = side(q0, q1, p0), d4 = side(q0, q1, p1);
  return ((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0));
}

std::string Number(double value) {
  char text[32];
  std::snprintf(text, sizeof(text), "%g", value);
  return text;
}

}  // namespace

void ValidateOperatingAreas(const google::protobuf::RepeatedPtrField<v1::OperatingArea>& areas,
                            const std::string& field) {
  std::set<std::string> names;
  for (int a = 0; a < areas.size(); ++a) {
    const v1::OperatingArea& area = areas[a];
    const std::string path = field + "[" + std::to_string(a) + "]";
    if (!area.name().empty() && !names.insert(area.name()).second) {
      throw std::invalid_argument(path + ".name: '" + area.name() + "' is used twice");
    }
    const int n = area.vertices_size();
    if (n < 3) {
      throw std::invalid_argument(path + ".vertices: a polygon needs at least 3, got " +
                                  std::to_string(n));
    }
    double twice_area = 0.0;
    for (int i = 0; i < n; ++i) {
      const v1::PolygonVertex& v = area.vertices(i);
      const v1::PolygonVertex& w = area.vertices((i + 1) % n);
      const std::string vertex = path + ".vertices[" + std::to_string(i) + "]";
      if (!std::isfinite(v.north_m())) {
        throw std::invalid_argument(vertex + ".north_m = " + Number(v.north_m()));
      }
      if (!std::isfinite(v.east_m())) {
        throw std::invalid_argument(vertex + ".east_m = " + Number(v.east_m()));
      }
      twice_area += Cross(v.north_m(), v.east_m(), w.north_m(), w.east_m());
    }
    for (int i = 0; i < n; ++i) {
      for (int j = i + 2; j < n; ++j) {
        if (i == 0 && j == n - 1) continue;  // neighbours through the closing edge
        if (SegmentsCross(area.vertices(i), area.vertices((i + 1) % n), area.vertices(j),
                          area.vertices((j + 1) % n))) {
          throw std::invalid_argument(path + ".vertices: edges " + std::to_string(i) + " and " +
                                      std::to_string(j) + " cross");
        }
      }
    }
    if (std::abs(twice_area) < 1e-9) {
      throw std::invalid_argument(path + ".vertices: the polygon has zero area");
    }
  }
}

bool AreaContains(const v1::OperatingArea& area, double north_m, double east_m) {
  bool inside = false;
  const int n = area.vertices_size();
  for (int i = 0, j = n - 1; i < n; j = i++) {
    const v1::PolygonVertex& a = area.vertices(i);
    const v1::PolygonVertex& b = area.vertices(j);
    if ((a.east_m() > east_m) != (b.east_m() > east_m)) {
      const double north_at = a.north_m() + (east_m - a.east_m()) * (b.north_m() - a.north_m()) /
                                                (b.east_m() - a.east_m());
      if (north_m < north_at) inside = !inside;
    }
  }
  return inside;
}

bool BreaksOperatingAreas(const google::protobuf::RepeatedPtrField<v1::OperatingArea>& areas,
                          double north_m, double east_m, std::string* which) {
  which->clear();
  bool any_allowed = false, inside_allowed = false;
  for (const v1::OperatingArea& area : areas) {
    const bool inside = AreaContains(area, north_m, east_m);
    if (area.forbidden()) {
      if (inside) {
        *which = area.name();
        return true;
      }
    } else {
      any_allowed = true;
      inside_allowed = inside_allowed || inside;
    }
  }
  if (any_allowed && !inside_allowed) {
    for (const v1::OperatingArea& area : areas) {
      if (area.forbidden()) continue;
      if (!which->empty()) which->append(", ");
      which->append(area.name());
    }
    return true;
  }
  return false;
}

}  // namespace bathyray
