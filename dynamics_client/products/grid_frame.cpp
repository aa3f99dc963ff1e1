#include "dynamics_client/products/grid_frame.h"

#include <ogr_spatialref.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace bathyray {

int UtmZoneEpsg(double lat_deg, double lon_deg) {
  const int zone = std::clamp(static_cast<int>(std::floor((lon_deg + 180.0) / 6.0)) + 1, 1, 60);
  return (lat_deg >= 0.0 ? 32600 : 32700) + zone;
}

GridFrame::GridFrame() = default;
GridFrame::~GridFrame() = default;
GridFrame::GridFrame(GridFrame&&) noexcept = default;
GridFrame& GridFrame::operator=(GridFrame&&) noexcept = default;

GridFrame::GridFrame(const std::string& scene_crs, double origin_lat_deg, double origin_lon_deg) {
  v1::GeoPoint origin;
  origin.set_lat_deg(origin_lat_deg);
  origin.set_lon_deg(origin_lon_deg);
  tangent_.emplace(origin);
  OGRSpatialReference scene;
  if (scene.SetFromUserInput(scene_crs.c_str()) != OGRERR_NONE) {
    throw std::invalid_argument("run.json geo.crs_wkt: GDAL cannot read the CRS '" +
                                scene_crs.substr(0, 80) + "'");
  }
  OGRSpatialReference grid;
  if (scene.IsProjected()) {
    grid = scene;
    // Only the horizontal part: heights stay ellipsoidal.
    if (scene.IsCompound()) grid.StripVertical();
  } else {
    const int epsg = UtmZoneEpsg(origin_lat_deg, origin_lon_deg);
    grid.importFromEPSG(epsg);
  }
  grid.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  char* wkt = nullptr;
  const char* options[] = {"FORMAT=WKT2_2018", nullptr};
  if (grid.exportToWkt(&wkt, options) != OGRERR_NONE) {
    CPLFree(wkt);
    throw std::invalid_argument("run.json geo.crs_wkt: GDAL cannot write the grid CRS of '" +
                                scene_crs.substr(0, 80) + "'");
  }
  crs_wkt_ = wkt;
  CPLFree(wkt);
  const char* authority = grid.GetAuthorityName(nullptr);
  const char* code = grid.GetAuthorityCode(nullptr);
  crs_name_ = authority != nullptr && code != nullptr ? std::string(authority) + ":" + code
                                                      : std::string(grid.GetName());
  to_grid_.emplace(crs_wkt_);
}

void GridFrame::GridFromNed(std::span<Eigen::Vector3d> points) const {
  if (!tangent_) {
    for (Eigen::Vector3d& p : points) p = Eigen::Vector3d(p.y(), p.x(), -p.z());
    return;
  }
  tangent_->GeodeticFromNed(points);
  to_grid_->Invert(points);
}

}  // namespace bathyray
