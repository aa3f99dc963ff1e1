#include "render_server/camera/tiled_geometry.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "proto/seabed_material.h"
#include "render_server/camera/camera_params.h"

namespace bathyray {
namespace {

uint32_t CheckedU32(size_t n, const char* what) {
  if (n > std::numeric_limits<uint32_t>::max()) {
    throw std::length_error(std::string("camera geometry: too many ") + what + ": " +
                            std::to_string(n));
  }
  return static_cast<uint32_t>(n);
}

// Appends the mesh's vertices (smooth or split-flat) and returns, per input triangle,
// the three output vertex indices.
std::vector<std::array<uint32_t, 3>> AppendVertices(const TriangleMesh& mesh, bool smooth,
                                                    std::vector<float>* vertices) {
  const size_t base = vertices->size() / 6;
  std::vector<std::array<uint32_t, 3>> out(mesh.triangles.size());
  if (smooth) {
    std::vector<Eigen::Vector3f> normals(mesh.vertices_m.size(), Eigen::Vector3f::Zero());
    for (size_t t = 0; t < mesh.triangles.size(); ++t) {
      const Eigen::Vector3f n = GeometricNormal(mesh, t).cast<float>();
      for (uint32_t v : mesh.triangles[t]) normals[v] += n;
    }
    CheckedU32(base + mesh.vertices_m.size(), "vertices");
    vertices->reserve(vertices->size() + 6 * mesh.vertices_m.size());
    for (size_t v = 0; v < mesh.vertices_m.size(); ++v) {
      const Eigen::Vector3f& p = mesh.vertices_m[v];
      const float len = normals[v].norm();
      const Eigen::Vector3f n = len > 0 ? Eigen::Vector3f(normals[v] / len) : Eigen::Vector3f(0, 0, -1);
      vertices->insert(vertices->end(), {p.x(), p.y(), p.z(), n.x(), n.y(), n.z()});
    }
    for (size_t t = 0; t < mesh.triangles.size(); ++t) {
      for (int k = 0; k < 3; ++k) out[t][k] = static_cast<uint32_t>(base + mesh.triangles[t][k]);
    }
  } else {
    CheckedU32(base + 3 * mesh.triangles.size(), "vertices");
    const size_t triangles = mesh.triangles.size();
    // Triangles around each vertex (compressed rows), and each triangle's normal.
    std::vector<uint32_t> first(mesh.vertices_m.size() + 1, 0), around(3 * triangles);
    std::vector<Eigen::Vector3d> area_normal(triangles), unit(triangles);
    for (size_t t = 0; t < triangles; ++t) {
      area_normal[t] = GeometricNormal(mesh, t);
      const double len = area_normal[t].norm();
      unit[t] = len > 0 ? Eigen::Vector3d(area_normal[t] / len) : Eigen::Vector3d(0, 0, -1);
      for (uint32_t v : mesh.triangles[t]) ++first[v + 1];
    }
    for (size_t v = 0; v < mesh.vertices_m.size(); ++v) first[v + 1] += first[v];
    {
      std::vector<uint32_t> cursor(first.begin(), first.end() - 1);
      for (size_t t = 0; t < triangles; ++t) {
        for (uint32_t v : mesh.triangles[t]) around[cursor[v]++] = static_cast<uint32_t>(t);
      }
    }
    const double cos_crease = std::cos(kObjectCreaseAngleRad);
    vertices->reserve(vertices->size() + 18 * triangles);
    for (size_t t = 0; t < triangles; ++t) {
      for (int k = 0; k < 3; ++k) {
        const uint32_t v = mesh.triangles[t][k];
        // Area-weighted normals of the triangles at v within the crease angle of t's.
        Eigen::Vector3d sum = Eigen::Vector3d::Zero();
        bool curved = false;
        for (uint32_t i = first[v]; i < first[v + 1]; ++i) {
          const double cosine = unit[around[i]].dot(unit[t]);
          if (cosine < cos_crease) continue;
          sum += area_normal[around[i]];
          curved = curved || cosine < 1.0 - 1e-9;
        }
        // Flat neighbourhoods keep the face normal exactly (the bytes of before).
        const double len = sum.norm();
        const Eigen::Vector3f n = (curved && len > 0 ? Eigen::Vector3d(sum / len) : unit[t]).cast<float>();
        const Eigen::Vector3f& p = mesh.vertices_m[v];
        out[t][k] = static_cast<uint32_t>(vertices->size() / 6);
        vertices->insert(vertices->end(), {p.x(), p.y(), p.z(), n.x(), n.y(), n.z()});
      }
    }
  }
  return out;
}

// Representative (lowest index) vertex of every cluster cell of size cell_m, per vertex
// of the mesh; empty when the cluster grid would be unreasonably large.
std::vector<uint32_t> ClusterRepresentatives(const TriangleMesh& mesh, const Eigen::Vector2d& origin,
                                             double cell_m, uint32_t vertex_base) {
  const Eigen::AlignedBox3d bounds = Bounds(mesh);
  const double nx_d = std::floor((bounds.max().x() - origin.x()) / cell_m) + 1;
  const double ny_d = std::floor((bounds.max().y() - origin.y()) / cell_m) + 1;
  if (!(nx_d * ny_d <= 64.0e6)) return {};
  const size_t nx = static_cast<size_t>(nx_d), ny = static_cast<size_t>(ny_d);
  std::vector<uint32_t> cell_rep(nx * ny, std::numeric_limits<uint32_t>::max());
  std::vector<uint32_t> rep(mesh.vertices_m.size());
  for (size_t v = 0; v < mesh.vertices_m.size(); ++v) {
    const Eigen::Vector3f& p = mesh.vertices_m[v];
    const size_t ix = std::min(nx - 1, static_cast<size_t>(std::max(0.0, (p.x() - origin.x()) / cell_m)));
    const size_t iy = std::min(ny - 1, static_cast<size_t>(std::max(0.0, (p.y() - origin.y()) / cell_m)));
    uint32_t& r = cell_rep[ix * ny + iy];
    if (r == std::numeric_limits<uint32_t>::max()) r = static_cast<uint32_t>(v);
    rep[v] = vertex_base + r;
  }
  return rep;
}

}  // namespace

std::shared_ptr<const TiledGeometry> BuildTiledGeometry(const Scene& scene) {
  auto geometry = std::make_shared<TiledGeometry>();
  geometry->scene_id = scene.id();
  for (const SceneMesh& scene_mesh : scene.meshes()) {
    const TriangleMesh& mesh = scene_mesh.mesh_W;
    const size_t triangle_count = mesh.triangles.size();
    if (triangle_count == 0) continue;
    const bool seabed = scene_mesh.object_id == 0;
    MeshTiles tiles;
    tiles.object_id = scene_mesh.object_id;
    tiles.albedo = MaterialAlbedo(scene_mesh.material).cast<float>();
    tiles.textured = seabed;
    tiles.material = static_cast<int>(ParseSeabedMaterial(scene_mesh.material).value_or(SeabedMaterial::kSand));

    const uint32_t vertex_base = CheckedU32(geometry->vertices.size() / 6, "vertices");
    const std::vector<std::array<uint32_t, 3>> tri = AppendVertices(mesh, seabed, &geometry->vertices);

    // Tile grid over the horizontal extent of the triangles' centroids.
    const Eigen::AlignedBox3d bounds = Bounds(mesh);
    const double ex = std::max(bounds.sizes().x(), 1e-3), ey = std::max(bounds.sizes().y(), 1e-3);
    const double spacing = std::sqrt(2.0 * ex * ey / static_cast<double>(triangle_count));
    const double tiles_wanted = std::ceil(static_cast<double>(triangle_count) / kTileTriangles);
    const double tile_m = std::sqrt(ex * ey / tiles_wanted);
    const int nx = std::max(1, static_cast<int>(std::ceil(ex / tile_m)));
    const int ny = std::max(1, static_cast<int>(std::ceil(ey / tile_m)));
    std::vector<uint32_t> tile_of(triangle_count);
    std::vector<uint32_t> tile_fill(static_cast<size_t>(nx) * ny, 0);
    for (size_t t = 0; t < triangle_count; ++t) {
      Eigen::Vector3d c = Eigen::Vector3d::Zero();
      for (uint32_t v : mesh.triangles[t]) c += mesh.vertices_m[v].cast<double>();
      c /= 3.0;
      const int ix = std::clamp(static_cast<int>((c.x() - bounds.min().x()) / ex * nx), 0, nx - 1);
      const int iy = std::clamp(static_cast<int>((c.y() - bounds.min().y()) / ey * ny), 0, ny - 1);
      tile_of[t] = static_cast<uint32_t>(ix * ny + iy);
      ++tile_fill[tile_of[t]];
    }
    // Triangles grouped by tile (counting sort, stable).
    std::vector<uint32_t> tile_start(tile_fill.size() + 1, 0);
    for (size_t k = 0; k < tile_fill.size(); ++k) tile_start[k + 1] = tile_start[k] + tile_fill[k];
    std::vector<uint32_t> order(triangle_count);
    {
      std::vector<uint32_t> cursor(tile_start.begin(), tile_start.end() - 1);
      for (size_t t = 0; t < triangle_count; ++t) order[cursor[tile_of[t]]++] = static_cast<uint32_t>(t);
    }

    // Cluster representatives per coarse level (seabed only).
    int levels = 1;
    std::array<std::vector<uint32_t>, kLodLevels> reps;
    tiles.lod_cell_m.fill(static_cast<float>(spacing));
    if (seabed) {
      const Eigen::Vector2d origin(bounds.min().x() - 0.5 * spacing, bounds.min().y() - 0.5 * spacing);
      double cell = spacing;
      for (int level = 1; level < kLodLevels; ++level) {
        cell *= kLodClusterFactor;
        reps[level] = ClusterRepresentatives(mesh, origin, cell, vertex_base);
        if (reps[level].empty()) break;
        tiles.lod_cell_m[level] = static_cast<float>(cell);
        levels = level + 1;
      }
    }

    for (size_t k = 0; k < tile_fill.size(); ++k) {
      if (tile_fill[k] == 0) continue;
      GeometryTile tile;
      tile.bounds_W.setEmpty();
      for (uint32_t i = tile_start[k]; i < tile_start[k + 1]; ++i) {
        for (uint32_t v : mesh.triangles[order[i]]) tile.bounds_W.extend(mesh.vertices_m[v]);
      }
      for (int level = 0; level < kLodLevels; ++level) {
        if (level >= levels) {
          tile.first_index[level] = tile.first_index[0];
          tile.index_count[level] = tile.index_count[0];
          continue;
        }
        tile.first_index[level] = CheckedU32(geometry->indices.size(), "indices");
        for (uint32_t i = tile_start[k]; i < tile_start[k + 1]; ++i) {
          const uint32_t t = order[i];
          if (level == 0) {
            geometry->indices.insert(geometry->indices.end(), tri[t].begin(), tri[t].end());
            continue;
          }
          const auto& src = mesh.triangles[t];
          const uint32_t a = reps[level][src[0]], b = reps[level][src[1]], c = reps[level][src[2]];
          if (a == b || b == c || a == c) continue;
          geometry->indices.insert(geometry->indices.end(), {a, b, c});
        }
        tile.index_count[level] =
            CheckedU32(geometry->indices.size() - tile.first_index[level], "indices");
      }
      tiles.tiles.push_back(tile);
    }
    geometry->triangle_count += triangle_count;
    geometry->tile_count += tiles.tiles.size();
    geometry->meshes.push_back(std::move(tiles));
  }
  return geometry;
}

}  // namespace bathyray
