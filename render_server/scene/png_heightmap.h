// Reader for PNG heightmaps: a single-channel 16-bit (or 8-bit) greyscale PNG whose counts
// map linearly to elevation, with a YAML sidecar that gives the scale and the placement.
//
// Sidecar keys (unknown keys are an error, so a typo is not silently ignored):
//   cell_size_m         required, > 0: distance between pixel centres
//   elevation_scale_m   required, != 0: metres of elevation per count
//   elevation_offset_m  default 0: elevation of count 0
//   north_of_row0_m     default 0: northing of the centre of image row 0 (the north edge)
//   east_of_col0_m      default 0: easting of the centre of image column 0 (the west edge)
//   nodata_value        optional: the count that means "no data"
// Elevation (metres, positive up) = elevation_offset_m + elevation_scale_m * count.
// Image row r lies r * cell_size_m south of row 0; column c lies c * cell_size_m east.
// Thread safety: pure functions.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

#include "render_server/scene/elevation_grid.h"

namespace bathyray {

// The sidecar's file name for a heightmap: the PNG's name with ".yaml" appended
// ("bay.png" -> "bay.png.yaml"), as the scene builder looks for it next to the PNG. Used
// in error messages.
std::string SidecarFileName(std::string_view png_file_name);

// Largest sidecar accepted, bytes.
inline constexpr std::size_t kMaxSidecarBytes = 64u << 10;

// rows x cols as the PNG's IHDR declares them, without decoding; nullopt when the bytes
// have no IHDR where a PNG has it (ParsePngHeightmap then says why).
std::optional<GridSize> PeekPngHeightmapSize(std::string_view png_bytes);

// png_bytes: the whole PNG file; sidecar_yaml: the whole sidecar. file_name (the PNG's
// name) and SidecarFileName(file_name) are only used in error messages.
// Throws SceneError for: bytes that are not a PNG or do not decode (also a chunk whose
// declared length runs past the end of the file, refused before decoding); a colour, grey+alpha
// or palette image, or a bit depth below 8; an image over kMaxGridCells pixels; sidecar
// YAML that does not parse (with yaml-cpp's line); a missing, duplicate, unknown or
// invalid sidecar key (naming the key, the sidecar file and the line); a nodata_value
// outside the image's count range; a sidecar over kMaxSidecarBytes. Ancillary chunks
// (text, ICC profiles) are ignored: only IHDR, IDAT and IEND reach the decoder.
ElevationGrid ParsePngHeightmap(std::string_view png_bytes, std::string_view sidecar_yaml,
                                std::string_view file_name);

}  // namespace bathyray
