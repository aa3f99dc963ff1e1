#include "render_server/scene/terrain_loader.h"

#include <string>

#include "render_server/scene/esri_ascii_grid.h"
#include "render_server/scene/png_heightmap.h"
#include "render_server/scene/scene_error.h"
#include "proto/text_scan.h"
#include "render_server/scene/xyz_soundings.h"

namespace bathyray {
namespace {

// Grid coordinates are finite doubles, but vertices are floats: a huge cell size, corner
// or elevation, or a placement far from the grid, would make infinite vertices.
TriangleMesh CheckedGridMesh(const ElevationGrid& grid, const GridPlacement& placement,
                             std::string_view file_name) {
  TriangleMesh mesh = MeshFromElevationGrid(grid, placement);
  for (const Eigen::Vector3f& p_W : mesh.vertices_m) {
    if (!p_W.allFinite()) {
      throw SceneError(file_name, "grid coordinates or elevations beyond the float range of vertices (cell size " +
                                      FormatNumber(grid.cell_size_m) + " m, row 0 at northing " +
                                      FormatNumber(grid.north_of_row0_m) + " m, column 0 at easting " +
                                      FormatNumber(grid.east_of_col0_m) + " m)");
    }
  }
  return mesh;
}

}  // namespace

TriangleMesh LoadTerrainMesh(std::string_view file_name, std::string_view content,
                             std::string_view sidecar_content, const GridPlacement& placement) {
  const std::string extension = LowercaseExtension(file_name);
  const bool is_png = extension == ".png";
  if (!is_png && extension != ".asc" && extension != ".xyz" && extension != ".csv") {
    throw SceneError(file_name, "unsupported terrain extension " + Quoted(extension) +
                                    "; supported: .asc (ESRI ASCII grid), .png (heightmap + YAML sidecar), "
                                    ".xyz and .csv (soundings)");
  }
  if (!is_png && !sidecar_content.empty()) {
    throw SceneError(file_name, "a sidecar was given, but only .png heightmaps take one");
  }
  if (is_png) return CheckedGridMesh(ParsePngHeightmap(content, sidecar_content, file_name), placement, file_name);
  if (extension == ".asc") return CheckedGridMesh(ParseEsriAsciiGrid(content, file_name), placement, file_name);
  return TriangulateXyzSoundings(content, file_name, placement);
}

}  // namespace bathyray
