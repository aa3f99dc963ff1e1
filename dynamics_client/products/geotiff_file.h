// A one-band Float32 GeoTIFF through GDAL: a MeanGrid with its geotransform, the grid
// CRS (none in local metres), nodata, and the band's description and unit.
#pragma once

#include <string>

#include "dynamics_client/products/mean_grid.h"

namespace bathyray {

struct GeoTiffBand {
  std::string description;  // e.g. "elevation (positive up, ellipsoidal)"
  std::string unit;         // e.g. "metre", "dB"
};

// Throws std::runtime_error naming the path when GDAL cannot write it.
void WriteGeoTiff(const std::string& path, const MeanGrid& grid, const std::string& crs_wkt,
                  const GeoTiffBand& band);

}  // namespace bathyray
