#include "render_server/scene/gdal_raster.h"

#include <cpl_conv.h>
#include <cpl_error.h>
#include <cpl_vsi.h>
#include <gdal_priv.h>
#include <ogr_spatialref.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <mutex>

#include "proto/number_text.h"
#include "proto/text_scan.h"
#include "render_server/scene/scene_error.h"

namespace bathyray {
namespace {

// Raster drivers that read a single file from memory and reach no other file, no
// network and no subprocess (VRT, WMS and the like are left out on purpose).
constexpr const char* kDrivers[] = {"GTiff", "netCDF", "BAG", "HDF5", "AAIGrid", "GRASSASCIIGrid", "HFA",
                                    "GSAG", "GSBG", "GS7BG", "BT", "USGSDEM", "NWT_GRD", nullptr};

void InitGdal() {
  static std::once_flag once;
  std::call_once(once, [] {
    // No .aux.xml beside the in-memory file, no directory listing of /vsimem/.
    CPLSetConfigOption("GDAL_PAM_ENABLED", "NO");
    CPLSetConfigOption("GDAL_DISABLE_READDIR_ON_OPEN", "EMPTY_DIR");
    // ESRI ASCII grids as doubles: an integer-looking first row must not make GDAL
    // truncate the decimals further down (its default guesses the type).
    CPLSetConfigOption("AAIGRID_DATATYPE", "Float64");
    GDALAllRegister();
    GDALSetCacheMax64(static_cast<GIntBig>(kGdalCacheBytes));
  });
}

// GDAL's messages go to this thread's last-error slot, not to stderr.
class QuietGdalErrors {
 public:
  QuietGdalErrors() {
    CPLPushErrorHandler(CPLQuietErrorHandler);
    CPLErrorReset();
  }
  ~QuietGdalErrors() { CPLPopErrorHandler(); }
  QuietGdalErrors(const QuietGdalErrors&) = delete;
  QuietGdalErrors& operator=(const QuietGdalErrors&) = delete;

  static std::string LastMessage() {
    const char* message = CPLGetLastErrorMsg();
    std::string text;
    if (message != nullptr && *message != '\0') {
      text = " (GDAL: ";
      text += message;
      text += ')';
    }
    return text;
  }
};

// The file's bytes as a /vsimem/ file, in place; its folder is removed at the end.
class InMemoryFile {
 public:
  InMemoryFile(std::string_view content, std::string_view file_name) {
    static std::atomic<uint64_t> next{0};
    folder_ = "/vsimem/bathyray_terrain_" + std::to_string(next++);
    // Some drivers go by the extension; keep it, and only its plain characters.
    std::string extension;
    for (char c : LowercaseExtension(file_name)) {
      if ((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '.') extension += c;
    }
    path_ = folder_ + "/terrain" + extension;
    VSILFILE* file = VSIFileFromMemBuffer(path_.c_str(),
                                          reinterpret_cast<GByte*>(const_cast<char*>(content.data())),
                                          static_cast<vsi_l_offset>(content.size()), /*bTakeOwnership=*/FALSE);
    if (file == nullptr) throw SceneError(file_name, "GDAL could not map the file into memory");
    VSIFCloseL(file);
  }
  ~InMemoryFile() { VSIRmdirRecursive(folder_.c_str()); }
  InMemoryFile(const InMemoryFile&) = delete;
  InMemoryFile& operator=(const InMemoryFile&) = delete;

  const std::string& path() const { return path_; }

 private:
  std::string folder_;
  std::string path_;
};

struct OpenRaster {
  GDALDatasetUniquePtr dataset;
  GDALRasterBand* band = nullptr;  // band 1 at the level read
  int64_t col0 = 0, row0 = 0;      // the window's first cell at that level
  RasterWindow window;
};

std::string BoundsText(const v1::RasterBounds& b) {
  return MessageNumbers({b.x_min(), b.y_min(), b.x_max(), b.y_max()});
}

// The cells [first, last] (inclusive) whose centres origin + (i + 0.5) * step lie within
// [lo, hi], clamped to [0, count - 1]; first > last when none.
void CellsWithin(double lo, double hi, double origin, double step, int64_t count, int64_t* first, int64_t* last) {
  double a = (lo - origin) / step - 0.5, b = (hi - origin) / step - 0.5;
  if (a > b) std::swap(a, b);
  const double limit = static_cast<double>(count);
  *first = static_cast<int64_t>(std::clamp(std::ceil(a), 0.0, limit));
  *last = static_cast<int64_t>(std::clamp(std::floor(b), -1.0, limit - 1.0));
}

OpenRaster Open(const InMemoryFile& file, const v1::Terrain& terrain) {
  const std::string& name = terrain.file().name();
  OpenRaster raster;
  raster.dataset.reset(GDALDataset::Open(file.path().c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY, kDrivers));
  if (!raster.dataset) {
    throw SceneError(name, "GDAL cannot read this file as a raster" + QuietGdalErrors::LastMessage());
  }
  GDALDataset& dataset = *raster.dataset;
  if (dataset.GetRasterCount() < 1) throw SceneError(name, "the raster has no bands");
  std::array<double, 6> gt{};
  if (dataset.GetGeoTransform(gt.data()) != CE_None) {
    throw SceneError(name, "the raster has no geotransform (its cells have no coordinates)");
  }
  if (gt[2] != 0.0 || gt[4] != 0.0 || gt[1] == 0.0 || gt[5] == 0.0) {
    std::string what = "the raster's geotransform ";
    what += MessageNumbers({gt[0], gt[1], gt[2], gt[3], gt[4], gt[5]});
    what += " is rotated or degenerate";
    throw SceneError(name, what);
  }
  GDALRasterBand* band = dataset.GetRasterBand(1);
  const int full_cols = band->GetXSize(), full_rows = band->GetYSize();
  std::string level_text;
  if (const uint32_t level = terrain.overview_level(); level != 0) {
    const int overviews = band->GetOverviewCount();
    if (level > static_cast<uint32_t>(overviews)) {
      std::string what = "scene.terrain.overview_level " + std::to_string(level);
      what += " is beyond the raster's " + std::to_string(overviews);
      what += overviews == 1 ? " overview" : " overviews";
      throw SceneError(name, what);
    }
    band = band->GetOverview(static_cast<int>(level) - 1);
    if (band == nullptr) throw SceneError(name, "GDAL cannot read overview " + std::to_string(level));
    gt[1] *= static_cast<double>(full_cols) / band->GetXSize();
    gt[5] *= static_cast<double>(full_rows) / band->GetYSize();
    level_text = " at overview_level " + std::to_string(level);
  }
  raster.band = band;
  int64_t col1 = band->GetXSize() - 1, row1 = band->GetYSize() - 1;
  std::string where = "the whole raster";
  if (terrain.has_bounds()) {
    const v1::RasterBounds& b = terrain.bounds();
    where = "scene.terrain.bounds " + BoundsText(b);
    CellsWithin(b.x_min(), b.x_max(), gt[0], gt[1], band->GetXSize(), &raster.col0, &col1);
    CellsWithin(b.y_min(), b.y_max(), gt[3], gt[5], band->GetYSize(), &raster.row0, &row1);
    if (raster.col0 > col1 || raster.row0 > row1) {
      throw SceneError(name, where + " hold no cell centre of the raster, which spans x " +
                                 MessageNumber(gt[0]) + " to " + MessageNumber(gt[0] + gt[1] * band->GetXSize()) +
                                 ", y " + MessageNumber(gt[3]) + " to " +
                                 MessageNumber(gt[3] + gt[5] * band->GetYSize()));
    }
  }
  RasterWindow& window = raster.window;
  window.cols = col1 - raster.col0 + 1;
  window.rows = row1 - raster.row0 + 1;
  window.geotransform = {gt[0] + raster.col0 * gt[1], gt[1], 0.0, gt[3] + raster.row0 * gt[5], 0.0, gt[5]};
  window.description = where + level_text + ": " + std::to_string(window.rows) + " x " +
                       std::to_string(window.cols) + " cells";
  return raster;
}

std::string CrsWkt(const OGRSpatialReference& srs) {
  char* wkt = nullptr;
  const char* const options[] = {"FORMAT=WKT2_2019", nullptr};
  const OGRErr error = srs.exportToWkt(&wkt, options);
  std::string text = error == OGRERR_NONE && wkt != nullptr ? wkt : "";
  CPLFree(wkt);
  return text;
}

}  // namespace

RasterWindow MeasureGdalRaster(std::string_view content, const v1::Terrain& terrain) {
  InitGdal();
  QuietGdalErrors quiet;
  const InMemoryFile file(content, terrain.file().name());
  return Open(file, terrain).window;
}

GdalRaster ReadGdalRaster(std::string_view content, const v1::Terrain& terrain) {
  InitGdal();
  QuietGdalErrors quiet;
  const std::string& name = terrain.file().name();
  const InMemoryFile file(content, name);
  OpenRaster raster = Open(file, terrain);
  GdalRaster out;
  out.window = raster.window;
  out.driver = raster.dataset->GetDriverName();
  const int64_t cells = out.window.rows * out.window.cols;
  if (cells > kMaxGridCells) {
    throw SceneError(name, out.window.description + " are more than the limit of " + std::to_string(kMaxGridCells) +
                               " cells (choose smaller scene.terrain.bounds or an overview_level)");
  }

  if (!terrain.crs().empty()) {
    OGRSpatialReference srs;
    if (srs.SetFromUserInput(terrain.crs().c_str()) != OGRERR_NONE) {
      throw SceneError(name, "scene.terrain.crs " + Quoted(terrain.crs()) + " is not a CRS PROJ knows" +
                                 QuietGdalErrors::LastMessage());
    }
    out.crs_wkt = CrsWkt(srs);
  } else if (const OGRSpatialReference* srs = raster.dataset->GetSpatialRef();
             srs != nullptr && !srs->IsEmpty() && !srs->IsLocal()) {
    // A local (engineering) CRS, as GDAL writes for a raster without one, places nothing
    // on the Earth: local metres, as without a CRS.
    out.crs_wkt = CrsWkt(*srs);
  }

  out.elevation_m.resize(static_cast<std::size_t>(cells));
  const int cols = static_cast<int>(out.window.cols), rows = static_cast<int>(out.window.rows);
  if (raster.band->RasterIO(GF_Read, static_cast<int>(raster.col0), static_cast<int>(raster.row0), cols, rows,
                            out.elevation_m.data(), cols, rows, GDT_Float32, 0, 0, nullptr) != CE_None) {
    throw SceneError(name, "GDAL failed to read " + out.window.description + QuietGdalErrors::LastMessage());
  }
  int has_nodata = 0;
  const double nodata = raster.band->GetNoDataValue(&has_nodata);
  const float nodata_f = static_cast<float>(nodata);
  int has_scale = 0, has_offset = 0;
  const double scale = raster.band->GetScale(&has_scale), offset = raster.band->GetOffset(&has_offset);
  const bool rescale = (has_scale && scale != 1.0) || (has_offset && offset != 0.0);
  constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
  for (std::size_t i = 0; i < out.elevation_m.size(); ++i) {
    float& value = out.elevation_m[i];
    if (std::isnan(value) || (has_nodata && value == nodata_f)) {
      value = kNaN;
      continue;
    }
    if (rescale) value = static_cast<float>(value * scale + offset);
    if (!std::isfinite(value)) {
      throw SceneError(name, "cell (row " + std::to_string(raster.row0 + static_cast<int64_t>(i) / cols) +
                                 ", column " + std::to_string(raster.col0 + static_cast<int64_t>(i) % cols) +
                                 ") holds an elevation beyond the float range; cells without data must hold "
                                 "the band's nodata value");
    }
  }
  return out;
}

ElevationGrid ToElevationGrid(GdalRaster raster, std::string_view file_name) {
  const std::array<double, 6>& gt = raster.window.geotransform;
  // An overview's cells may be square only to rounding (its size is rounded per axis).
  if (!(gt[1] > 0.0 && std::abs(gt[5] + gt[1]) <= 1e-9 * gt[1])) {
    throw SceneError(file_name, "cells of " + MessageNumber(gt[1]) + " x " + MessageNumber(gt[5]) +
                                    " are not square and north-up, which a raster without a CRS needs");
  }
  ElevationGrid grid;
  grid.rows = static_cast<int>(raster.window.rows);
  grid.cols = static_cast<int>(raster.window.cols);
  grid.cell_size_m = gt[1];
  grid.east_of_col0_m = gt[0] + 0.5 * gt[1];
  grid.north_of_row0_m = gt[3] + 0.5 * gt[5];
  grid.elevation_m = std::move(raster.elevation_m);
  return grid;
}

}  // namespace bathyray
