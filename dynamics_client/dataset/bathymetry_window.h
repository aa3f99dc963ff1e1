// A window of a real survey raster (any raster GDAL reads: GeoTIFF, netCDF/GEBCO, BAG,
// ...) as a dataset world's seabed: one square window of terrain.size_m per sample,
// drawn uniformly where it fits on the raster without a nodata cell, and resampled at
// terrain.cell_size_m onto a regular grid of the local tangent frame at its centre.
//
// Frame: the centre of the window is the world's NED origin and, for a raster with a
// CRS, its geographic origin (proto/geodesy.h): node (n, e) -> WGS 84 (PROJ) -> the
// raster's CRS (PROJ) -> bilinear between the raster's cell centres. The world's terrain
// is then written as the usual local grid (seabed_grid.h), so the server's mesh, the
// material map and the generator's own depth queries stay exactly as for synthetic
// worlds, and the sample's outputs can still be placed on the Earth (world.json's
// terrain.geo_origin; XTF NavUnits 3). A raster without a CRS is read in its own units
// as metres (x east, y north), with no geographic origin.
// Thread safety: reentrant.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "bathyray/v1/dataset.pb.h"
#include "bathyray/v1/scene.pb.h"
#include "dynamics_client/dataset/seabed_grid.h"

namespace bathyray {

struct BathymetryWindowDraw {
  // The window centre in the raster's CRS units, and on the Earth (unset without a CRS).
  double centre_x = 0.0, centre_y = 0.0;
  std::optional<v1::GeoPoint> geo_origin;
  std::string crs_name;  // "EPSG:32631", or the CRS's name; "" without a CRS
  uint32_t attempts = 0;  // centres drawn until one fitted
};

// True for a bathymetry file the dataset reads through GDAL (not .asc or .png).
bool IsGdalBathymetry(const std::string& path);

// The seabed (depths only; materials are the caller's) of one sample's window of the
// raster at path. Throws std::runtime_error naming `field` and the file when GDAL
// cannot read it, or when no window of that size without nodata was found in
// kWindowAttempts draws (the raster is smaller than the window, or full of holes).
SeabedGrid LoadBathymetryWindow(const std::string& path, const std::string& field,
                                const v1::TerrainGenerator& terrain, uint64_t sample_seed,
                                BathymetryWindowDraw* draw);

inline constexpr uint32_t kWindowAttempts = 64;

}  // namespace bathyray
