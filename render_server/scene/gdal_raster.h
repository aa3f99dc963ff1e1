// Terrain rasters read with GDAL (GeoTIFF, netCDF, ESRI ASCII, ... any raster driver
// that reads from memory): band 1 as elevation, metres positive up; nodata cells become
// NaN (holes); the CRS is kept. Only a window (Terrain.bounds) at one resolution
// (Terrain.overview_level) is read, so a raster larger than memory can be used in part.
//
// The file's bytes are opened in place (GDAL's /vsimem/, no copy). Drivers that could
// reach other files or the network (VRT and the like) are not offered: a scene's bytes
// come from clients. GDAL's block cache is capped at kGdalCacheBytes for the process.
// Thread safety: reentrant (each call opens its own dataset).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "bathyray/v1/scene.pb.h"
#include "render_server/scene/elevation_grid.h"

namespace bathyray {

// GDAL's raster block cache, for the whole process (GDALSetCacheMax64).
inline constexpr uint64_t kGdalCacheBytes = 64ull << 20;

// The window of a raster that a Terrain selects.
struct RasterWindow {
  int64_t rows = 0;
  int64_t cols = 0;
  // Of the window at its level: the CRS coordinates of pixel corner (column i, row j)
  // are x = geotransform[0] + i * [1] + j * [2], y = geotransform[3] + i * [4] + j * [5].
  std::array<double, 6> geotransform{};
  // What a message says of it: "scene.terrain.bounds [...] at overview_level 1: ...".
  std::string description;
};

struct GdalRaster {
  RasterWindow window;
  // window.rows * window.cols values, row-major, row 0 the first raster row read; NaN =
  // nodata.
  std::vector<float> elevation_m;
  // The raster's CRS as WKT2 (Terrain.crs when given); "" when it has none or only a
  // local (engineering) one.
  std::string crs_wkt;
  // The GDAL driver that read it ("GTiff", "netCDF", "AAIGrid", ...).
  std::string driver;
};

// The window the terrain selects, from the raster's header alone. Throws SceneError
// naming the file when GDAL cannot open it, it has no bands, or its geotransform is
// rotated; naming scene.terrain.overview_level when the raster has fewer overviews, and
// scene.terrain.bounds when they hold no cell centre.
RasterWindow MeasureGdalRaster(std::string_view content, const v1::Terrain& terrain);

// Reads the window. Throws what MeasureGdalRaster throws, SceneError naming
// scene.terrain.bounds when the window has more than kMaxGridCells cells, and naming the
// file when GDAL fails to read it or a value is beyond the float range.
GdalRaster ReadGdalRaster(std::string_view content, const v1::Terrain& terrain);

// The cell centres of the window as a regular grid in the CRS's units, and the
// elevations moved into it: the form the .asc reader gives, for square north-up cells.
// Throws SceneError naming the file when the cells are not square or not north-up.
ElevationGrid ToElevationGrid(GdalRaster raster, std::string_view file_name);

}  // namespace bathyray
