// Builds the terrain mesh of a scene from one terrain file, choosing the reader by the
// file name's extension (case-insensitive):
//   .asc          ESRI ASCII grid                 (esri_ascii_grid.h)
//   .png          16/8-bit heightmap + YAML sidecar (png_heightmap.h)
//   .xyz, .csv    scattered soundings, Delaunay   (xyz_soundings.h)
// The mesh is in the world frame W (NED, metres): grid northing - origin_northing_m -> x,
// easting - origin_easting_m -> y, -elevation -> z; triangle normals point up.
// Any other extension (and an .asc with georeferencing fields) is a raster GDAL reads
// (gdal_raster.h); see LoadTerrain.
// Thread safety: pure functions.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "bathyray/v1/scene.pb.h"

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

struct LoadedTerrain {
  TriangleMesh mesh_W;
  // Georeferenced terrains: the CRS (WKT2) and W's geographic origin; "" and unset else.
  std::string crs_wkt;
  v1::GeoPoint geo_origin;
  std::vector<std::string> warnings;
};

// The terrain of a scene (resolved: the file has its content). Rasters GDAL reads
// (ReadsTerrainWithGdal, proto/scene_upload.h):
//   - with a CRS (the raster's, or Terrain.crs): every cell centre goes through PROJ to
//     the local tangent frame at Terrain.geo_origin (default: the centre of the window
//     read), geodesy.h. origin_northing_m/origin_easting_m must then be 0;
//   - without: the cells are local metres as an .asc's (square, north-up), placed by
//     origin_northing_m/origin_easting_m, with a warning.
// Other files: LoadTerrainMesh. Throws SceneError naming the file, and the field and
// value (scene.terrain.crs, .geo_origin, .origin_northing_m) where one is wrong, and what
// the readers throw.
LoadedTerrain LoadTerrain(const v1::Terrain& terrain);

}  // namespace bathyray
