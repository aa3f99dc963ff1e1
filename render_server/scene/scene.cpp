#include "render_server/scene/scene.h"

#include <algorithm>
#include <chrono>

#include "proto/proto_conversions.h"

namespace bathyray {
namespace {

uint64_t StringBytes(const std::string& s) {
  // Short strings live inside the std::string object itself.
  return s.capacity() > 15 ? s.capacity() + 1 : 0;
}

// Per geometry Embree copies the vertices (plus 16 bytes of padding) and indices.
uint64_t MeshBytes(const SceneMesh& m) {
  const uint64_t vertices = m.mesh_W.vertices_m.size(), triangles = m.mesh_W.triangles.size();
  return StringBytes(m.name) + StringBytes(m.material) +
         m.mesh_W.vertices_m.capacity() * sizeof(Eigen::Vector3f) +
         m.mesh_W.triangles.capacity() * sizeof(std::array<uint32_t, 3>) +
         vertices * 3 * sizeof(float) + 16 + triangles * 3 * sizeof(uint32_t) +
         triangles * kEmbreeBvhBytesPerTriangle;
}

}  // namespace

Scene::Scene(std::string scene_id, std::string name, std::vector<SceneMesh> meshes,
             double parse_time_s, const SceneGeoreference& georeference)
    : meshes_(std::move(meshes)) {
  const auto start = std::chrono::steady_clock::now();
  std::vector<const TriangleMesh*> meshes_W;
  std::vector<uint32_t> object_ids;
  meshes_W.reserve(meshes_.size());
  uint64_t triangles = 0, vertices = 0;
  Eigen::AlignedBox3d bounds;
  for (const SceneMesh& m : meshes_) {
    meshes_W.push_back(&m.mesh_W);
    object_ids.push_back(m.object_id);
    triangles += m.mesh_W.triangles.size();
    vertices += m.mesh_W.vertices_m.size();
    if (!m.mesh_W.vertices_m.empty()) bounds.extend(Bounds(m.mesh_W));
  }
  bvh_ = std::make_unique<EmbreeScene>(meshes_W, object_ids);
  const double bvh_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  info_.set_scene_id(std::move(scene_id));
  info_.set_name(std::move(name));
  info_.set_triangle_count(triangles);
  info_.set_vertex_count(vertices);
  // Objects only: a material map splits the seabed (object id 0) into several meshes.
  info_.set_object_count(static_cast<uint32_t>(std::count_if(
      meshes_.begin(), meshes_.end(), [](const SceneMesh& m) { return m.object_id != 0; })));
  if (!bounds.isEmpty()) {
    ToProto(Eigen::Vector3d(bounds.min()), info_.mutable_bounds_min_ned_m());
    ToProto(Eigen::Vector3d(bounds.max()), info_.mutable_bounds_max_ned_m());
  }
  info_.set_build_time_s(parse_time_s + bvh_time_s);
  if (!georeference.crs_wkt.empty()) {
    info_.set_crs_wkt(georeference.crs_wkt);
    *info_.mutable_geo_origin() = georeference.geo_origin;
  }
  for (const std::string& warning : georeference.warnings) info_.add_warnings(warning);

  memory_bytes_ = sizeof(Scene) + sizeof(EmbreeScene) +
                  meshes_.capacity() * sizeof(SceneMesh) +
                  object_ids.size() * sizeof(uint32_t) + info_.SpaceUsedLong();
  for (const SceneMesh& m : meshes_) memory_bytes_ += MeshBytes(m);
}

}  // namespace bathyray
