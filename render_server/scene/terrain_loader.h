// Builds the terrain mesh of a scene from one terrain file, choosing the reader by the
// file name's extension (case-insensitive):
//   .asc          ESRI ASCII grid                 (esri_ascii_grid.h)
//   .png          16/8-bit heightmap + YAML sidecar (png_heightmap.h)
//   .xyz, .csv    scattered soundings, Delaunay   (xyz_soundings.h)
// The mesh is in the world frame W (NED, metres): grid northing - origin_northing_m -> x,
// easting - origin_easting_m -> y, -elevation -> z; triangle normals point up.
// Thread safety: pure function.
#pragma once

#include <string_view>

#include "render_server/scene/elevation_grid.h"
#include "render_server/scene/triangle_mesh.h"

namespace bathyray {

// content: the whole terrain file; sidecar_content: the heightmap's YAML sidecar, required
// for .png and refused (it would be silently ignored) for the other formats.
// Throws SceneError for an unsupported extension (the message lists the supported ones), a
// sidecar where none belongs, a grid whose vertices would lie beyond the float range
// (about 3.4e38 m: a huge cell size, corner, elevation or placement), and whatever the
// chosen reader throws.
TriangleMesh LoadTerrainMesh(std::string_view file_name, std::string_view content,
                             std::string_view sidecar_content, const GridPlacement& placement);

}  // namespace bathyray
