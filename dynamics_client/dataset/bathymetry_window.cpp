#include "dynamics_client/dataset/bathymetry_window.h"

#include <ogr_spatialref.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>
#include <sstream>
#include <stdexcept>
#include <vector>

#include <Eigen/Core>

#include "dynamics_client/dataset/terrain_synthesis.h"
#include "proto/geodesy.h"
#include "proto/message_file.h"
#include "proto/random.h"
#include "proto/text_scan.h"
#include "render_server/scene/gdal_raster.h"

namespace bathyray {
namespace {

std::string CrsName(const std::string& wkt) {
  OGRSpatialReference srs;
  if (srs.importFromWkt(wkt.c_str()) != OGRERR_NONE) return "";
  const char* authority = srs.GetAuthorityName(nullptr);
  const char* code = srs.GetAuthorityCode(nullptr);
  if (authority != nullptr && code != nullptr) return std::string(authority) + ":" + code;
  return srs.GetName() != nullptr ? srs.GetName() : "";
}

// The raster's cells around a window, and bilinear values between their centres.
class RasterSampler {
 public:
  explicit RasterSampler(GdalRaster raster) : raster_(std::move(raster)) {}

  // NaN outside the cells read or next to a nodata cell.
  double At(double x, double y) const {
    const auto& gt = raster_.window.geotransform;
    const double u = (x - gt[0]) / gt[1] - 0.5, v = (y - gt[3]) / gt[5] - 0.5;
    const double cf = std::floor(u), rf = std::floor(v);
    if (!(cf >= 0.0 && rf >= 0.0 && cf + 1 < static_cast<double>(raster_.window.cols) &&
          rf + 1 < static_cast<double>(raster_.window.rows))) {
      return std::numeric_limits<double>::quiet_NaN();
    }
    const auto c = static_cast<size_t>(cf), r = static_cast<size_t>(rf);
    const size_t cols = static_cast<size_t>(raster_.window.cols);
    const auto& z = raster_.elevation_m;
    const double fu = u - cf, fv = v - rf;
    return (1 - fv) * ((1 - fu) * z[r * cols + c] + fu * z[r * cols + c + 1]) +
           fv * ((1 - fu) * z[(r + 1) * cols + c] + fu * z[(r + 1) * cols + c + 1]);
  }

 private:
  GdalRaster raster_;
};

}  // namespace

bool IsGdalBathymetry(const std::string& path) {
  const std::string extension = LowercaseExtension(path);
  return extension != ".asc" && extension != ".png";
}

SeabedGrid LoadBathymetryWindow(const std::string& path, const std::string& field,
                                const v1::TerrainGenerator& terrain, uint64_t sample_seed,
                                BathymetryWindowDraw* draw) {
  *draw = BathymetryWindowDraw();
  const double size_m = TerrainSizeM(terrain);
  const double cell_m = TerrainCellSizeM(terrain);
  const int nodes = static_cast<int>(std::floor(size_m / cell_m + 1e-9)) + 1;
  const double half_m = 0.5 * (nodes - 1) * cell_m;
  std::string content;
  v1::Terrain whole;
  whole.mutable_file()->set_name(path);
  RasterWindow extent;
  std::string crs_wkt;
  try {
    content = ReadFileBytes(path);
    extent = MeasureGdalRaster(content, whole);
    // The CRS, from one cell.
    v1::Terrain corner = whole;
    const auto& gt = extent.geotransform;
    v1::RasterBounds* bounds = corner.mutable_bounds();
    bounds->set_x_min(gt[0] + 0.25 * gt[1]);
    bounds->set_x_max(gt[0] + 0.75 * gt[1]);
    bounds->set_y_min(std::min(gt[3] + 0.25 * gt[5], gt[3] + 0.75 * gt[5]));
    bounds->set_y_max(std::max(gt[3] + 0.25 * gt[5], gt[3] + 0.75 * gt[5]));
    crs_wkt = ReadGdalRaster(content, corner).crs_wkt;
  } catch (const std::exception& e) {
    throw std::runtime_error(field + ": " + e.what());
  }
  const auto& gt = extent.geotransform;
  const double x_lo = std::min(gt[0], gt[0] + extent.cols * gt[1]), x_hi = std::max(gt[0], gt[0] + extent.cols * gt[1]);
  const double y_lo = std::min(gt[3], gt[3] + extent.rows * gt[5]), y_hi = std::max(gt[3], gt[3] + extent.rows * gt[5]);
  std::optional<CrsToWgs84> crs;
  if (!crs_wkt.empty()) {
    crs.emplace(crs_wkt);
    draw->crs_name = CrsName(crs_wkt);
  }

  SplitMix64 random(StageSeed(sample_seed, WorldStage::kBathymetryWindow));
  std::vector<Eigen::Vector3d> nodes_crs(static_cast<size_t>(nodes) * nodes);
  for (uint32_t attempt = 1; attempt <= kWindowAttempts; ++attempt) {
    const double cx = x_lo + (x_hi - x_lo) * random.NextUniform();
    const double cy = y_lo + (y_hi - y_lo) * random.NextUniform();
    // Every node (row i north, column j east) in the raster's CRS.
    std::optional<v1::GeoPoint> origin;
    for (int i = 0; i < nodes; ++i) {
      for (int j = 0; j < nodes; ++j) {
        nodes_crs[static_cast<size_t>(i) * nodes + j] = Eigen::Vector3d(-half_m + i * cell_m, -half_m + j * cell_m, 0.0);
      }
    }
    if (crs) {
      Eigen::Vector3d centre(cx, cy, 0.0);
      crs->Apply(std::span<Eigen::Vector3d>(&centre, 1));
      v1::GeoPoint geo;
      geo.set_lat_deg(centre.x());
      geo.set_lon_deg(centre.y());
      const LocalTangentFrame frame(geo);
      frame.GeodeticFromNed(nodes_crs);  // (lat, lon, height of the node above the ellipsoid)
      std::vector<double> height_m(nodes_crs.size());
      for (size_t k = 0; k < nodes_crs.size(); ++k) height_m[k] = nodes_crs[k].z();
      crs->Invert(nodes_crs);
      for (size_t k = 0; k < nodes_crs.size(); ++k) nodes_crs[k].z() = height_m[k];
      origin = geo;
    } else {
      for (Eigen::Vector3d& p : nodes_crs) p = Eigen::Vector3d(cx + p.y(), cy + p.x(), 0.0);
    }
    double bx_lo = std::numeric_limits<double>::infinity(), bx_hi = -bx_lo, by_lo = bx_lo, by_hi = -bx_lo;
    for (const Eigen::Vector3d& p : nodes_crs) {
      bx_lo = std::min(bx_lo, p.x());
      bx_hi = std::max(bx_hi, p.x());
      by_lo = std::min(by_lo, p.y());
      by_hi = std::max(by_hi, p.y());
    }
    // The cells around the window (one more each side, for the bilinear neighbours).
    const double mx = std::abs(gt[1]), my = std::abs(gt[5]);
    if (bx_lo - mx < x_lo || bx_hi + mx > x_hi || by_lo - my < y_lo || by_hi + my > y_hi) continue;
    v1::Terrain window = whole;
    window.mutable_bounds()->set_x_min(bx_lo - mx);
    window.mutable_bounds()->set_x_max(bx_hi + mx);
    window.mutable_bounds()->set_y_min(by_lo - my);
    window.mutable_bounds()->set_y_max(by_hi + my);
    GdalRaster raster;
    try {
      raster = ReadGdalRaster(content, window);
    } catch (const std::exception& e) {
      throw std::runtime_error(field + ": " + e.what());
    }
    const RasterSampler sampler(std::move(raster));
    SeabedGrid grid;
    grid.rows = nodes;
    grid.cols = nodes;
    grid.cell_size_m = cell_m;
    grid.x0_m = -half_m;
    grid.y0_m = -half_m;
    grid.depth_m.resize(nodes_crs.size());
    bool holes = false;
    for (size_t k = 0; k < nodes_crs.size() && !holes; ++k) {
      const double elevation_m = sampler.At(nodes_crs[k].x(), nodes_crs[k].y());
      holes = std::isnan(elevation_m);
      // The node of the tangent plane lies height_m above the ellipsoid; the seabed
      // elevation_m (ellipsoidal) below that by height - elevation.
      grid.depth_m[k] = nodes_crs[k].z() - elevation_m;
    }
    if (holes) continue;
    draw->centre_x = cx;
    draw->centre_y = cy;
    draw->geo_origin = origin;
    draw->attempts = attempt;
    grid.Quantise();
    return grid;
  }
  std::ostringstream os;
  os << field << ": " << path << ": no " << size_m << " m window (terrain.size_m) without nodata fits on the raster ("
     << (x_hi - x_lo) << " x " << (y_hi - y_lo) << " CRS units) in " << kWindowAttempts << " draws";
  throw std::runtime_error(os.str());
}

}  // namespace bathyray
