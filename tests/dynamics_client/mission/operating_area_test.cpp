// Operating areas (dynamics_client/mission/operating_area.h): even-odd containment on
// convex and concave polygons, the allowed/forbidden rule, and validation errors that
// name the field.
#include "dynamics_client/mission/operating_area.h"

#include <gtest/gtest.h>

#include <cmath>

namespace bathyray {
namespace {

v1::OperatingArea Area(const std::string& name, bool forbidden,
                       std::initializer_list<std::pair<double, double>> vertices) {
  v1::OperatingArea area;
  area.set_name(name);
  area.set_forbidden(forbidden);
  for (auto [n, e] : vertices) {
    v1::PolygonVertex* v = area.add_vertices();
    v->set_north_m(n);
    v->set_east_m(e);
  }
  return area;
}

std::string ErrorOf(const google::protobuf::RepeatedPtrField<v1::OperatingArea>& areas) {
  try {
    ValidateOperatingAreas(areas, "areas");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return {};
}

TEST(OperatingAreaTest, ConvexAndConcaveContainment) {
  const v1::OperatingArea square = Area("sq", false, {{0, 0}, {10, 0}, {10, 10}, {0, 10}});
  EXPECT_TRUE(AreaContains(square, 5, 5));
  EXPECT_FALSE(AreaContains(square, 11, 5));
  EXPECT_FALSE(AreaContains(square, 5, -0.1));
  // An L: the notch (7, 7) is outside, the arms are inside.
  const v1::OperatingArea ell =
      Area("L", false, {{0, 0}, {10, 0}, {10, 4}, {4, 4}, {4, 10}, {0, 10}});
  EXPECT_TRUE(AreaContains(ell, 8, 2));
  EXPECT_TRUE(AreaContains(ell, 2, 8));
  EXPECT_FALSE(AreaContains(ell, 7, 7));
}

TEST(OperatingAreaTest, AllowedAndForbiddenRule) {
  google::protobuf::RepeatedPtrField<v1::OperatingArea> areas;
  std::string which;
  EXPECT_FALSE(BreaksOperatingAreas(areas, 1e6, 1e6, &which));  // no areas: anywhere goes
  *areas.Add() = Area("box", false, {{0, 0}, {100, 0}, {100, 100}, {0, 100}});
  *areas.Add() = Area("wreck", true, {{40, 40}, {60, 40}, {60, 60}, {40, 60}});
  EXPECT_FALSE(BreaksOperatingAreas(areas, 10, 10, &which));
  EXPECT_TRUE(which.empty());
  EXPECT_TRUE(BreaksOperatingAreas(areas, 50, 50, &which));
  EXPECT_EQ(which, "wreck");
  EXPECT_TRUE(BreaksOperatingAreas(areas, 150, 10, &which));
  EXPECT_EQ(which, "box");
}

TEST(OperatingAreaTest, ValidationNamesTheField) {
  google::protobuf::RepeatedPtrField<v1::OperatingArea> areas;
  *areas.Add() = Area("a", false, {{0, 0}, {1, 0}, {1, 1}});
  EXPECT_EQ(ErrorOf(areas), "");
  *areas.Add() = Area("b", false, {{0, 0}, {1, 0}});
  EXPECT_EQ(ErrorOf(areas), "areas[1].vertices: a polygon needs at least 3, got 2");
  areas.RemoveLast();
  *areas.Add() = Area("b", true, {{0, 0}, {1, NAN}, {1, 1}});
  EXPECT_EQ(ErrorOf(areas), "areas[1].vertices[1].east_m = nan");
  areas.RemoveLast();
  *areas.Add() = Area("b", true, {{0, 0}, {10, 10}, {10, 0}, {0, 10}});  // bow tie
  EXPECT_EQ(ErrorOf(areas), "areas[1].vertices: edges 0 and 2 cross");
  areas.RemoveLast();
  *areas.Add() = Area("b", true, {{0, 0}, {1, 1}, {2, 2}});
  EXPECT_EQ(ErrorOf(areas), "areas[1].vertices: the polygon has zero area");
  areas.RemoveLast();
  *areas.Add() = Area("a", true, {{0, 0}, {1, 0}, {1, 1}});
  EXPECT_EQ(ErrorOf(areas), "areas[1].name: 'a' is used twice");
}

}  // namespace
}  // namespace bathyray
