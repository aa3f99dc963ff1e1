#include "render_server/scene/material_map.h"

#include <cmath>
#include <limits>

#include "render_server/scene/esri_ascii_grid.h"
#include "render_server/scene/scene_builder.h"
#include "render_server/scene/scene_error.h"
#include "proto/geodesy.h"
#include "proto/number_text.h"
#include "proto/text_scan.h"

namespace bathyray {
namespace {

std::string Prefix(std::string_view field, std::string_view file_name) {
  return std::string(field) + " " + Quoted(file_name);
}

std::string CanonicalMaterial(std::string_view name) {
  return name.empty() ? std::string("sand") : ToLowerAscii(name);
}

int GroupOf(const std::string& name, std::vector<std::string>* groups) {
  for (size_t g = 0; g < groups->size(); ++g) {
    if ((*groups)[g] == name) return static_cast<int>(g);
  }
  groups->push_back(name);
  return static_cast<int>(groups->size() - 1);
}

}  // namespace

MaterialMap ParseMaterialMap(std::string_view content, std::string_view file_name, int class_count,
                             std::string_view field) {
  if (class_count < 1 || class_count > kMaxMaterialClasses) {
    throw SceneInputError(Prefix(field, file_name) + ": the map needs 1 to " +
                          std::to_string(kMaxMaterialClasses) + " materials, got " +
                          std::to_string(class_count));
  }
  ElevationGrid grid;
  try {
    grid = ParseEsriAsciiGrid(content, file_name);
  } catch (const SceneError& e) {
    throw SceneInputError(std::string(field) + ": " + e.what());
  }
  MaterialMap map;
  map.rows = grid.rows;
  map.cols = grid.cols;
  map.cell_size_m = grid.cell_size_m;
  map.north_of_row0_m = grid.north_of_row0_m;
  map.east_of_col0_m = grid.east_of_col0_m;
  map.class_of_cell.resize(grid.elevation_m.size());
  for (size_t cell = 0; cell < grid.elevation_m.size(); ++cell) {
    const float value = grid.elevation_m[cell];
    if (std::isnan(value)) {
      map.class_of_cell[cell] = static_cast<int16_t>(kNoMaterialClass);
      continue;
    }
    const auto where = [&] {
      return Prefix(field, file_name) + ": row " + std::to_string(cell / grid.cols + 1) + ", column " +
             std::to_string(cell % grid.cols + 1) + ": class code " + ExactNumber(value);
    };
    if (std::floor(value) != value) throw SceneInputError(where() + " is not an integer");
    if (value < 0.0f || value >= static_cast<float>(class_count)) {
      throw SceneInputError(where() + " is outside [0, " + std::to_string(class_count) +
                            ") (materials has " + std::to_string(class_count) + " names)");
    }
    map.class_of_cell[cell] = static_cast<int16_t>(value);
  }
  return map;
}

int MaterialClassAt(const MaterialMap& map, double northing_m, double easting_m) {
  const double half_cell_m = 0.5 * map.cell_size_m;
  const double row = std::floor((map.north_of_row0_m + half_cell_m - northing_m) / map.cell_size_m);
  const double col = std::floor((easting_m - (map.east_of_col0_m - half_cell_m)) / map.cell_size_m);
  // Also false for NaN.
  if (!(row >= 0.0 && row < map.rows && col >= 0.0 && col < map.cols)) return kNoMaterialClass;
  return map.class_of_cell[static_cast<size_t>(row) * static_cast<size_t>(map.cols) +
                           static_cast<size_t>(col)];
}

namespace {

Eigen::Vector3d CentroidOf(const TriangleMesh& mesh, size_t t) {
  Eigen::Vector3d centroid_W = Eigen::Vector3d::Zero();
  for (uint32_t v : mesh.triangles[t]) centroid_W += mesh.vertices_m[v].cast<double>();
  return centroid_W / 3.0;
}

}  // namespace

std::vector<Eigen::Vector2d> CentroidsInGrid(const TriangleMesh& seabed_W, const GridPlacement& placement) {
  std::vector<Eigen::Vector2d> centroids(seabed_W.triangles.size());
  for (size_t t = 0; t < centroids.size(); ++t) {
    const Eigen::Vector3d c = CentroidOf(seabed_W, t);
    centroids[t] = Eigen::Vector2d(c.x() + placement.origin_northing_m, c.y() + placement.origin_easting_m);
  }
  return centroids;
}

std::vector<Eigen::Vector2d> CentroidsInCrs(const TriangleMesh& seabed_W, const std::string& crs_wkt,
                                            const v1::GeoPoint& geo_origin) {
  std::vector<Eigen::Vector3d> points(seabed_W.triangles.size());
  for (size_t t = 0; t < points.size(); ++t) points[t] = CentroidOf(seabed_W, t);
  LocalTangentFrame(geo_origin).GeodeticFromNed(points);
  CrsToWgs84(crs_wkt).Invert(points);
  std::vector<Eigen::Vector2d> centroids(points.size());
  for (size_t t = 0; t < points.size(); ++t) centroids[t] = Eigen::Vector2d(points[t].y(), points[t].x());
  return centroids;
}

std::vector<SceneMesh> SplitSeabedByMaterial(const TriangleMesh& seabed_W, const MaterialMap& map,
                                             std::span<const Eigen::Vector2d> centroids_grid_NE,
                                             const std::vector<std::string>& class_materials,
                                             std::string_view default_material,
                                             std::string_view terrain_name) {
  std::vector<std::string> groups;
  std::vector<int> group_of_class;
  group_of_class.reserve(class_materials.size());
  for (const std::string& name : class_materials) {
    group_of_class.push_back(GroupOf(CanonicalMaterial(name), &groups));
  }
  const int default_group = GroupOf(CanonicalMaterial(default_material), &groups);

  const size_t triangle_count = seabed_W.triangles.size();
  std::vector<int> group_of_triangle(triangle_count);
  std::vector<size_t> triangles_in_group(groups.size(), 0);
  for (size_t t = 0; t < triangle_count; ++t) {
    const int k = MaterialClassAt(map, centroids_grid_NE[t].x(), centroids_grid_NE[t].y());
    const int g = k == kNoMaterialClass ? default_group : group_of_class[static_cast<size_t>(k)];
    group_of_triangle[t] = g;
    ++triangles_in_group[static_cast<size_t>(g)];
  }

  constexpr uint32_t kUnused = std::numeric_limits<uint32_t>::max();
  std::vector<uint32_t> new_index(seabed_W.vertices_m.size());
  std::vector<SceneMesh> meshes;
  for (size_t g = 0; g < groups.size(); ++g) {
    if (triangles_in_group[g] == 0) continue;
    SceneMesh& mesh = meshes.emplace_back();
    mesh.object_id = 0;
    mesh.name = std::string(terrain_name) + "#" + groups[g];
    mesh.material = groups[g];
    std::fill(new_index.begin(), new_index.end(), kUnused);
    size_t vertex_count = 0;
    for (size_t t = 0; t < triangle_count; ++t) {
      if (group_of_triangle[t] != static_cast<int>(g)) continue;
      for (uint32_t v : seabed_W.triangles[t]) {
        vertex_count += new_index[v] == kUnused;
        new_index[v] = 0;
      }
    }
    // Exactly, so the scene's memory estimate (vector capacities) stays tight.
    mesh.mesh_W.vertices_m.reserve(vertex_count);
    for (size_t v = 0; v < new_index.size(); ++v) {
      if (new_index[v] == kUnused) continue;
      new_index[v] = static_cast<uint32_t>(mesh.mesh_W.vertices_m.size());
      mesh.mesh_W.vertices_m.push_back(seabed_W.vertices_m[v]);
    }
    mesh.mesh_W.triangles.reserve(triangles_in_group[g]);
    for (size_t t = 0; t < triangle_count; ++t) {
      if (group_of_triangle[t] != static_cast<int>(g)) continue;
      const auto& tri = seabed_W.triangles[t];
      mesh.mesh_W.triangles.push_back({new_index[tri[0]], new_index[tri[1]], new_index[tri[2]]});
    }
  }
  return meshes;
}

}  // namespace bathyray
