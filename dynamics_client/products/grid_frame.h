// The horizontal frame a run's products are gridded in, and the map from the scene's
// NED frame W onto it.
//
// A georeferenced scene (run.json "geo": the terrain's CRS and the origin of W) is
// gridded in its own CRS when that is projected (a UTM raster's products line up with
// it), and in the UTM zone of the origin (WGS 84) when it is geographic: a surveyor's
// mosaic is in metres. Points go W -> WGS 84 (LocalTangentFrame, PROJ) -> the grid CRS
// (PROJ). A scene in local metres is gridded in W itself (x = east, y = north) and its
// GeoTIFFs carry no CRS.
#pragma once

#include <optional>
#include <span>
#include <string>

#include <Eigen/Core>

#include "proto/geodesy.h"

namespace bathyray {

class GridFrame {
 public:
  // Local metres: x = east, y = north of W.
  GridFrame();
  // A georeferenced scene: scene_crs is anything PROJ reads (run.json's WKT2). Throws
  // std::invalid_argument naming the CRS when PROJ cannot use it.
  GridFrame(const std::string& scene_crs, double origin_lat_deg, double origin_lon_deg);
  ~GridFrame();
  GridFrame(GridFrame&&) noexcept;
  GridFrame& operator=(GridFrame&&) noexcept;

  // In place: p_W (north, east, down) -> (x, y, height_m) in the grid CRS, x easting;
  // height is above the ellipsoid (georeferenced) or -down (local), so positive up.
  void GridFromNed(std::span<Eigen::Vector3d> points) const;

  bool georeferenced() const { return !crs_wkt_.empty(); }
  // The grid CRS as WKT for the GeoTIFF ("" in local metres), and a short name
  // ("EPSG:32631", or the scene CRS's name).
  const std::string& crs_wkt() const { return crs_wkt_; }
  const std::string& crs_name() const { return crs_name_; }

 private:
  std::optional<LocalTangentFrame> tangent_;
  std::optional<CrsToWgs84> to_grid_;
  std::string crs_wkt_;
  std::string crs_name_;
};

// EPSG code of the WGS 84 UTM zone holding (lat, lon): 326zz north, 327zz south.
int UtmZoneEpsg(double lat_deg, double lon_deg);

}  // namespace bathyray
