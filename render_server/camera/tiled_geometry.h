// A scene's meshes laid out for rasterisation: one interleaved vertex array (position in
// NED metres, unit normal) and one index array, each mesh cut into tiles of about
// kTileTriangles triangles with their own index ranges and bounding boxes, so the
// camera can cull tiles outside its view frustum and draw far terrain tiles at a
// coarser level of detail.
//
// Normals: the seabed (object id 0) gets smooth per-vertex normals (area-weighted face
// normals). Objects' vertices are split per face; each corner's normal is the
// area-weighted mean of the face normals around that vertex within
// kObjectCreaseAngleRad of its own face (a sphere comes out smooth, a box keeps its
// edges; a corner with only coplanar neighbours keeps the face normal exactly). Normals
// are not oriented; the shader faces them towards the camera.
//
// Level of detail (seabed only): level L clusters vertices on a world-aligned grid of
// cell kLodClusterFactor^L times the mesh's mean vertex spacing and keeps, for every
// cluster, its lowest-index vertex (Rossignac-Borrel vertex clustering, with original
// vertices as representatives); triangles that collapse are dropped. On a regular grid
// this gives the grid subsampled by 4 and 16. Neighbouring tiles at different levels
// can leave sub-pixel cracks, which the selection rule (projected cluster cell below
// about two pixels) keeps invisible.
//
// Thread safety: immutable once built; BuildTiledGeometry is pure.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Geometry>

#include "proto/units.h"
#include "render_server/scene/scene.h"

namespace bathyray {

// Object faces meeting at more than this angle keep a crease (see Normals above).
inline constexpr double kObjectCreaseAngleRad = 35.0 * kDegToRad;

inline constexpr uint32_t kTileTriangles = 8192;
inline constexpr int kLodLevels = 3;
inline constexpr int kLodClusterFactor = 4;

struct GeometryTile {
  Eigen::AlignedBox3f bounds_W;
  // Index ranges per level (offsets are in indices, into TiledGeometry::indices).
  std::array<uint32_t, kLodLevels> first_index{};
  std::array<uint32_t, kLodLevels> index_count{};
};

struct MeshTiles {
  uint32_t object_id = 0;
  Eigen::Array3f albedo = Eigen::Array3f::Ones();
  bool textured = false;  // the procedural seabed texture applies (seabed only)
  // SeabedMaterial of the mesh (seabed_material.h), as int: the detail's kind.
  int material = 1;
  // Cluster cell of each level, metres (level 0: the mean vertex spacing). Levels a mesh
  // lacks repeat level 0's range.
  std::array<float, kLodLevels> lod_cell_m{};
  std::vector<GeometryTile> tiles;
};

struct TiledGeometry {
  std::string scene_id;
  // x, y, z, nx, ny, nz per vertex.
  std::vector<float> vertices;
  std::vector<uint32_t> indices;
  std::vector<MeshTiles> meshes;
  uint64_t triangle_count = 0;  // at full detail
  size_t tile_count = 0;
};

// Throws std::length_error when the scene needs more than 2^32 - 1 vertices or indices.
std::shared_ptr<const TiledGeometry> BuildTiledGeometry(const Scene& scene);

}  // namespace bathyray
