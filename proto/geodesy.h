// Geodesy of a georeferenced scene, through PROJ: a terrain CRS's coordinates to WGS 84,
// and WGS 84 to the scene's NED frame W.
//
// W of a georeferenced scene is the local tangent frame at its geographic origin
// (Terrain.geo_origin): origin on the WGS 84 ellipsoid (height 0) at that lat/lon, x
// north, y east, z down along the ellipsoid's normal there; a Cartesian frame, so sonar
// rays stay straight lines in it. PROJ's pipeline: geodetic -> geocentric (+proj=cart)
// -> topocentric (+proj=topocentric, ENU), then (n, e, -u). Away from the origin the
// ellipsoid falls below the plane z = 0 by about s^2 / (2 R) at a distance s
// (196 m at 50 km): depths are taken back through GeodeticFromNed, not read off z.
// Heights are ellipsoidal; terrain elevations (mean sea level) are used as ellipsoidal
// heights, which is exact relative to the origin up to the geoid's slope over the scene.
// docs/geodesy.md gives the measured figures.
//
// In the common layer because the client needs the frame too (--pose-geo; PROJ is not a
// renderer, tests/layering/thin_client_ldd.sh).
// Thread safety: an object is not safe to use from two threads at once (PROJ's objects
// are not); each holds its own PROJ context.
#pragma once

#include <memory>
#include <span>
#include <string>

#include <Eigen/Core>

#include "bathyray/v1/scene.pb.h"

namespace bathyray {

// A PROJ context and one transformation; internal to geodesy.cpp.
struct ProjTransform;

// W of a georeferenced scene (see above).
class LocalTangentFrame {
 public:
  // Throws std::invalid_argument unless origin lies in [-90, 90] x [-180, 180], and
  // std::runtime_error when PROJ cannot make the pipeline.
  explicit LocalTangentFrame(const v1::GeoPoint& origin);
  ~LocalTangentFrame();
  LocalTangentFrame(LocalTangentFrame&&) noexcept;
  LocalTangentFrame& operator=(LocalTangentFrame&&) noexcept;

  const v1::GeoPoint& origin() const { return origin_; }

  // In place: (lat_deg, lon_deg, height_m above the ellipsoid) -> p_W (north, east,
  // down), metres. Throws std::runtime_error naming the first point PROJ fails on.
  void NedFromGeodetic(std::span<Eigen::Vector3d> points) const;
  // In place: p_W -> (lat_deg, lon_deg, height_m). Throws as NedFromGeodetic.
  void GeodeticFromNed(std::span<Eigen::Vector3d> points) const;

 private:
  v1::GeoPoint origin_;
  std::unique_ptr<ProjTransform> transform_;
};

// p_W of a georeferenced scene on the Earth: lat, lon and depth = -height. Throws as
// GeodeticFromNed.
void SetGeoPosition(const LocalTangentFrame& frame, const Eigen::Vector3d& p_W, v1::GeoPosition* out);

// X_WB of a body at (lat_deg, lon_deg, depth_m) whose roll, pitch and yaw (rad) are
// measured from the local north-east-down frame at that point (which W's axes differ
// from away from the origin: by 0.45 deg at 50 km). Throws as NedFromGeodetic.
v1::Pose PoseFromGeo(const LocalTangentFrame& frame, double lat_deg, double lon_deg, double depth_m,
                     const Eigen::Vector3d& roll_pitch_yaw_rad);

// A CRS's coordinates to WGS 84 (EPSG:4326), with PROJ's best transformation between
// their datums.
class CrsToWgs84 {
 public:
  // crs: anything PROJ reads (WKT, "EPSG:32631", a PROJ string). Throws
  // std::invalid_argument quoting it when PROJ does not know it or is not a CRS, or
  // when PROJ finds no transformation to WGS 84.
  explicit CrsToWgs84(const std::string& crs);
  ~CrsToWgs84();
  CrsToWgs84(CrsToWgs84&&) noexcept;
  CrsToWgs84& operator=(CrsToWgs84&&) noexcept;

  // In place: (x, y, height_m) in the CRS, x easting or longitude as GIS order has it
  // -> (lat_deg, lon_deg, height_m). Throws std::runtime_error naming the first point
  // PROJ fails on.
  void Apply(std::span<Eigen::Vector3d> points) const;
  // The inverse: (lat_deg, lon_deg, height_m) -> (x, y, height_m) in the CRS.
  void Invert(std::span<Eigen::Vector3d> points) const;

 private:
  std::unique_ptr<ProjTransform> transform_;
};

}  // namespace bathyray
