#include "render_server/scene/terrain_loader.h"

#include <cmath>
#include <string>
#include <vector>

#include "proto/number_text.h"
#include "proto/scene_upload.h"
#include "render_server/scene/esri_ascii_grid.h"
#include "render_server/scene/gdal_raster.h"
#include "proto/geodesy.h"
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

// Every cell centre with data through PROJ into W, triangulated as a grid.
TriangleMesh GeoreferencedMesh(const GdalRaster& raster, const v1::Terrain& terrain, v1::GeoPoint* geo_origin) {
  const std::string& name = terrain.file().name();
  if (terrain.origin_northing_m() != 0.0 || terrain.origin_easting_m() != 0.0) {
    throw SceneError(name, "scene.terrain.origin_northing_m/origin_easting_m (" +
                               MessageNumber(terrain.origin_northing_m()) + ", " +
                               MessageNumber(terrain.origin_easting_m()) +
                               ") must be 0 for a georeferenced terrain: scene.terrain.geo_origin places it");
  }
  const auto crs = [&] {
    try {
      return CrsToWgs84(raster.crs_wkt);
    } catch (const std::invalid_argument& e) {
      throw SceneError(name, std::string(terrain.crs().empty() ? "the raster's CRS: " : "scene.terrain.crs: ") +
                                 e.what());
    }
  }();
  const std::array<double, 6>& gt = raster.window.geotransform;
  const int rows = static_cast<int>(raster.window.rows), cols = static_cast<int>(raster.window.cols);
  if (terrain.has_geo_origin()) {
    *geo_origin = terrain.geo_origin();
  } else {
    Eigen::Vector3d centre(gt[0] + 0.5 * cols * gt[1], gt[3] + 0.5 * rows * gt[5], 0.0);
    crs.Apply(std::span(&centre, 1));
    geo_origin->set_lat_deg(centre.x());
    geo_origin->set_lon_deg(centre.y());
  }
  const LocalTangentFrame frame(*geo_origin);

  std::vector<uint32_t> vertex_of_cell(raster.elevation_m.size(), kNoGridVertex);
  std::vector<Eigen::Vector3d> points;
  points.reserve(raster.elevation_m.size());
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      const std::size_t cell = static_cast<std::size_t>(r) * cols + c;
      const float elevation_m = raster.elevation_m[cell];
      if (std::isnan(elevation_m)) continue;
      vertex_of_cell[cell] = static_cast<uint32_t>(points.size());
      points.emplace_back(gt[0] + (c + 0.5) * gt[1], gt[3] + (r + 0.5) * gt[5], elevation_m);
    }
  }
  try {
    crs.Apply(points);
    frame.NedFromGeodetic(points);
  } catch (const std::runtime_error& e) {
    throw SceneError(name, std::string("cells to the local tangent frame: ") + e.what());
  }
  TriangleMesh mesh;
  mesh.vertices_m.reserve(points.size());
  for (const Eigen::Vector3d& p_W : points) mesh.vertices_m.push_back(p_W.cast<float>());
  points = {};
  // Columns east and rows south keep MeshFromElevationGrid's winding; one of them flipped mirrors it.
  TriangulateGridCells(rows, cols, vertex_of_cell, /*mirrored=*/gt[1] * gt[5] > 0.0, &mesh.triangles);
  return mesh;
}

}  // namespace

LoadedTerrain LoadTerrain(const v1::Terrain& terrain) {
  LoadedTerrain loaded;
  const v1::SceneFile& file = terrain.file();
  GridPlacement placement;
  placement.origin_northing_m = terrain.origin_northing_m();
  placement.origin_easting_m = terrain.origin_easting_m();
  if (!ReadsTerrainWithGdal(terrain)) {
    loaded.mesh_W = LoadTerrainMesh(file.name(), file.content(), file.sidecar_content(), placement);
    return loaded;
  }
  if (!file.sidecar_content().empty()) {
    throw SceneError(file.name(), "a sidecar was given, but only .png heightmaps take one");
  }
  GdalRaster raster = ReadGdalRaster(file.content(), terrain);
  if (raster.crs_wkt.empty()) {
    if (terrain.has_geo_origin()) {
      throw SceneError(file.name(), "scene.terrain.geo_origin is set, but the raster has no CRS (give scene.terrain.crs)");
    }
    loaded.warnings.push_back(file.name() + ": the raster (" + raster.driver +
                              ") has no geographic or projected CRS; its coordinates are read as local metres");
    loaded.mesh_W = CheckedGridMesh(ToElevationGrid(std::move(raster), file.name()), placement, file.name());
    return loaded;
  }
  loaded.crs_wkt = raster.crs_wkt;
  loaded.mesh_W = GeoreferencedMesh(raster, terrain, &loaded.geo_origin);
  return loaded;
}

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
