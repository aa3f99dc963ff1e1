// Seabed material maps (scene.proto Terrain.material_map): an ESRI ASCII grid (.asc) of
// integer class codes in the terrain's grid coordinates (northing, easting, metres), and
// the split of the seabed mesh into one mesh per material by the class of the map cell
// under each triangle's centroid.
//
// Cells: cell (r, c) is the square of side cell_size_m centred at northing
// north_of_row0_m - r * cell_size_m, easting east_of_col0_m + c * cell_size_m (row 0 the
// north edge, as in esri_ascii_grid.h). A point belongs to the cell whose half-open
// interval [west, east) x (south, north] holds it, so a point on a shared edge takes
// the cell to its east and to its south. Points outside every cell, and NODATA cells,
// have no class: they take Terrain.material.
//
// The centroid of a terrain triangle in NED (x, y) lies at grid northing
// x + origin_northing_m, easting y + origin_easting_m (the terrain loader's placement,
// elevation_grid.h). On a georeferenced terrain the grid coordinates are the terrain's
// CRS (easting = x or longitude, northing = y or latitude, in the CRS's units), and
// centroids are taken there through the scene's frame (PROJ, proto/geodesy.h). On a map with the terrain grid's own cells, the grid's NW-SW-NE
// triangle of quad (r, c) takes the class of cell (r, c) and its NE-SW-SE triangle that
// of cell (r + 1, c + 1): the centroids lie a third of a cell inside those cells.
//
// Thread safety: plain data and pure functions.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "bathyray/v1/scene.pb.h"
#include "proto/scene_upload.h"
#include "render_server/scene/elevation_grid.h"
#include "render_server/scene/scene.h"
#include "render_server/scene/triangle_mesh.h"


namespace bathyray {

// Class of a point outside the map or in a NODATA cell.
inline constexpr int kNoMaterialClass = -1;

// kMaxMaterialClasses: proto/scene_upload.h.

struct MaterialMap {
  int rows = 0;
  int cols = 0;
  double cell_size_m = 0.0;
  // Grid coordinates of the centre of cell (row 0, col 0), the north-west cell.
  double north_of_row0_m = 0.0;
  double east_of_col0_m = 0.0;
  // rows * cols class codes, row-major, row 0 north; kNoMaterialClass for NODATA.
  std::vector<int16_t> class_of_cell;
};

// Parses the map file (content: the whole .asc text) with ParseEsriAsciiGrid and checks
// every cell that has data holds an integer code in [0, class_count). field names the
// map in messages ("scene.terrain.material_map.file").
// Throws SceneInputError:
//   "<field>: <file>: line L: ..."  for any error of the .asc reader (esri_ascii_grid.h);
//   "<field> '<file>': the map needs 1 to 256 materials, got N"  (class_count out of range);
//   "<field> '<file>': row R, column C (1-based, row 1 north): class code V is not an
//    integer" / "... is outside [0, N) (materials has N names)".
// Values are read as the reader reads elevations, in single precision: a value that
// rounds to an integer in float (2.00000001) is taken as that integer.
MaterialMap ParseMaterialMap(std::string_view content, std::string_view file_name, int class_count,
                             std::string_view field);

// Class code of the cell holding (northing_m, easting_m), grid coordinates, metres;
// kNoMaterialClass outside the map, in a NODATA cell, or for a non-finite point.
int MaterialClassAt(const MaterialMap& map, double northing_m, double easting_m);

// The seabed mesh cut into one SceneMesh per material present: each triangle goes to
// class_materials[k] for the class k under its centroid, or to default_material outside
// the map and on NODATA. Materials are grouped by lower-case name ("" is "sand"), so
// codes naming the same material share one mesh. Each mesh: object_id 0, name
// "<terrain_name>#<material>", material the lower-case name, only the vertices its
// triangles use (kept in their original order), triangles in their original order.
// Meshes are ordered by the material's first appearance in class_materials, then
// default_material; materials without triangles get no mesh.
// Precondition: every code in map is < class_materials.size() (ParseMaterialMap checks).
// centroids_grid_NE: each triangle's centroid in the map's grid coordinates (northing,
// easting), from CentroidsInGrid or CentroidsInCrs.
std::vector<SceneMesh> SplitSeabedByMaterial(const TriangleMesh& seabed_W, const MaterialMap& map,
                                             std::span<const Eigen::Vector2d> centroids_grid_NE,
                                             const std::vector<std::string>& class_materials,
                                             std::string_view default_material,
                                             std::string_view terrain_name);

// The (northing, easting) of every triangle's centroid of a terrain in local grid
// coordinates (placement), or of a georeferenced one in its CRS (crs_wkt, W at
// geo_origin; throws std::runtime_error when PROJ fails).
std::vector<Eigen::Vector2d> CentroidsInGrid(const TriangleMesh& seabed_W, const GridPlacement& placement);
std::vector<Eigen::Vector2d> CentroidsInCrs(const TriangleMesh& seabed_W, const std::string& crs_wkt,
                                            const v1::GeoPoint& geo_origin);

}  // namespace bathyray
