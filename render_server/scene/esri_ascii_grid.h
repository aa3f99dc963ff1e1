// Reader for ESRI ASCII grids (.asc, "AAIGrid" in GDAL), the plain-text raster format of
// GEBCO and EMODnet bathymetry downloads.
//
// Header (keys case-insensitive, one "key value" per line, any order):
//   ncols, nrows            positive integers
//   xllcorner | xllcenter   easting of the lower-left cell's corner | centre, metres
//   yllcorner | yllcenter   northing of the same, metres
//   cellsize                metres, > 0
//   NODATA_value            optional; cells holding exactly this value have no data
// then nrows lines of ncols elevations (metres, positive up), the first line northernmost.
// With xllcorner, cell centres lie at xllcorner + (c + 0.5) * cellsize (likewise y).
// Thread safety: pure function.
#pragma once

#include <optional>
#include <string_view>

#include "render_server/scene/elevation_grid.h"

namespace bathyray {

// Parses content (the whole file). file_name is only used in error messages.
// Throws SceneError naming the file and the 1-based line for: an empty file; a missing,
// duplicate or unknown header key; ncols/nrows that are not positive integers; cellsize
// <= 0; a grid over kMaxGridCells cells; a row with too few or too many values; missing
// rows (truncated file) or extra rows; a non-numeric value; a NaN or inf value (cells
// without data must hold the NODATA_value). NODATA cells become NaN in the grid.
ElevationGrid ParseEsriAsciiGrid(std::string_view content, std::string_view file_name);

// ncols and nrows as the header declares them, reading the header lines only; nullopt
// when they are missing or not positive integers (ParseEsriAsciiGrid then says why).
std::optional<GridSize> PeekEsriAsciiGridSize(std::string_view content);

}  // namespace bathyray
