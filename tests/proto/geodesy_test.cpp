#include "proto/geodesy.h"

#include <array>
#include <cmath>
#include <numbers>
#include <vector>

#include <Eigen/Geometry>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace bathyray {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

v1::GeoPoint Marseille() {
  v1::GeoPoint origin;
  origin.set_lat_deg(43.3);
  origin.set_lon_deg(5.35);
  return origin;
}

// PROJ's command line on the same pipeline (PROJ 9.1.1):
//   cct -d 6 +proj=pipeline +step +proj=unitconvert +xy_in=deg +xy_out=rad
//       +step +proj=cart +ellps=WGS84 +step +proj=topocentric +ellps=WGS84
//       +lat_0=43.3 +lon_0=5.35 +h_0=0
// with input "lon lat h", output "e n u".
struct CctPoint {
  double lon_deg, lat_deg, h_m;
  double e_m, n_m, u_m;
};
constexpr std::array<CctPoint, 5> kCct = {{
    {5.35, 43.3, 0.0, 0.0, 0.0, 0.0},
    {5.35, 43.75, -120.0, 0.0, 49994.880909, -316.333033},
    {5.97, 43.3, -2500.0, 50288.077484, 186.602490, -2698.017752},
    {4.7, 42.85, -35.5, -53128.940429, -49784.912921, -451.142086},
    {5.9, 43.7, 10.0, 44334.462257, 44586.639003, -299.993820},
}};

TEST(GeodesyTest, LocalTangentFrameMatchesCct) {
  const LocalTangentFrame frame(Marseille());
  for (const CctPoint& point : kCct) {
    std::array<Eigen::Vector3d, 1> p{Eigen::Vector3d(point.lat_deg, point.lon_deg, point.h_m)};
    frame.NedFromGeodetic(p);
    // cct prints 6 decimals.
    EXPECT_NEAR(p[0].x(), point.n_m, 1e-6) << point.lat_deg << " " << point.lon_deg;
    EXPECT_NEAR(p[0].y(), point.e_m, 1e-6);
    EXPECT_NEAR(p[0].z(), -point.u_m, 1e-6);
  }
}

TEST(GeodesyTest, LocalTangentFrameRoundTripsOverAHundredKilometres) {
  const LocalTangentFrame frame(Marseille());
  std::vector<Eigen::Vector3d> points;
  for (int i = -5; i <= 5; ++i) {
    for (int j = -5; j <= 5; ++j) points.emplace_back(43.3 + 0.09 * i, 5.35 + 0.125 * j, -10.0 * (i + j + 10));
  }
  std::vector<Eigen::Vector3d> back = points;
  frame.NedFromGeodetic(back);
  frame.GeodeticFromNed(back);
  for (size_t k = 0; k < points.size(); ++k) {
    EXPECT_NEAR(back[k].x(), points[k].x(), 1e-10);
    EXPECT_NEAR(back[k].y(), points[k].y(), 1e-10);
    EXPECT_NEAR(back[k].z(), points[k].z(), 1e-6);
  }
}

// cs2cs -d 4 EPSG:4326 EPSG:32631 and cs2cs -d 9 EPSG:32631 EPSG:4326 (PROJ 9.1.1).
TEST(GeodesyTest, CrsToWgs84MatchesCs2cs) {
  const CrsToWgs84 utm("EPSG:32631");
  std::array<Eigen::Vector3d, 2> p{Eigen::Vector3d(700000.0, 4800000.0, -5.0),
                                   Eigen::Vector3d(650000.0, 4750000.0, 0.0)};
  utm.Apply(p);
  EXPECT_NEAR(p[0].x(), 43.326246335, 1e-9);
  EXPECT_NEAR(p[0].y(), 5.466782049, 1e-9);
  EXPECT_EQ(p[0].z(), -5.0);
  EXPECT_NEAR(p[1].x(), 42.887871616, 1e-9);
  EXPECT_NEAR(p[1].y(), 4.836941703, 1e-9);

  std::array<Eigen::Vector3d, 3> q{Eigen::Vector3d(43.3, 5.35, 0.0), Eigen::Vector3d(43.75, 5.97, 0.0),
                                   Eigen::Vector3d(42.85, 4.7, 0.0)};
  utm.Invert(q);
  EXPECT_NEAR(q[0].x(), 690613.3629, 1e-4);
  EXPECT_NEAR(q[0].y(), 4796811.8235, 1e-4);
  EXPECT_NEAR(q[1].x(), 739119.4961, 1e-4);
  EXPECT_NEAR(q[1].y(), 4848394.1503, 1e-4);
  EXPECT_NEAR(q[2].x(), 638902.3489, 1e-4);
  EXPECT_NEAR(q[2].y(), 4745559.4000, 1e-4);

  // A geographic CRS in its own axis order (lat, lon) still takes x = longitude.
  const CrsToWgs84 geographic("EPSG:4326");
  std::array<Eigen::Vector3d, 1> g{Eigen::Vector3d(5.35, 43.3, 1.0)};
  geographic.Apply(g);
  EXPECT_NEAR(g[0].x(), 43.3, 1e-12);
  EXPECT_NEAR(g[0].y(), 5.35, 1e-12);
}

// A pose 0.45 deg due north of the origin, level in its own north-east-down: its body z
// (down) leans from W's z by exactly the change of geodetic latitude (the ellipsoid's
// normals at one longitude), towards the origin; at the origin the pose is W's.
TEST(GeodesyTest, PoseFromGeoIsLevelInTheLocalNorthEastDown) {
  const LocalTangentFrame frame(Marseille());
  const v1::Pose at_origin = PoseFromGeo(frame, 43.3, 5.35, 12.0, Eigen::Vector3d::Zero());
  EXPECT_NEAR(at_origin.position_m().z(), 12.0, 1e-9);
  EXPECT_NEAR(at_origin.orientation().w(), 1.0, 1e-12);

  const v1::Pose north = PoseFromGeo(frame, 43.75, 5.35, 120.0, Eigen::Vector3d::Zero());
  // cct: (5.35, 43.75, -120) -> n 49994.880909, u -316.333033.
  EXPECT_NEAR(north.position_m().x(), 49994.880909, 1e-6);
  EXPECT_NEAR(north.position_m().z(), 316.333033, 1e-6);
  const Eigen::Quaterniond q_WB(north.orientation().w(), north.orientation().x(), north.orientation().y(),
                                north.orientation().z());
  const Eigen::Vector3d down_W = q_WB * Eigen::Vector3d::UnitZ();
  EXPECT_NEAR(std::acos(down_W.z()) * 180.0 / std::numbers::pi, 0.45, 1e-7);
  EXPECT_LT(down_W.x(), 0.0);
  EXPECT_NEAR(down_W.y(), 0.0, 1e-9);
  // Yaw 90 deg: body x points local east, which is W's east (same longitude).
  const v1::Pose east = PoseFromGeo(frame, 43.75, 5.35, 0.0, Eigen::Vector3d(0, 0, std::numbers::pi / 2));
  const Eigen::Vector3d forward_W = Eigen::Quaterniond(east.orientation().w(), east.orientation().x(),
                                                       east.orientation().y(), east.orientation().z()) *
                                    Eigen::Vector3d::UnitX();
  EXPECT_NEAR(forward_W.y(), 1.0, 1e-9);
}

TEST(GeodesyTest, RefusesUnknownCrsAndOriginsOffTheGlobe) {
  EXPECT_THAT([] { CrsToWgs84("EPSG:999999"); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("CRS 'EPSG:999999' is not a CRS PROJ knows")));
  v1::GeoPoint origin;
  origin.set_lat_deg(91.0);
  EXPECT_THAT([&] { LocalTangentFrame frame(origin); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("(lat_deg 91, lon_deg 0) is outside")));
}

}  // namespace
}  // namespace bathyray
