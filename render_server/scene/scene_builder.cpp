#include "render_server/scene/scene_builder.h"

#include <algorithm>
#include <chrono>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>

#include "proto/content_hash.h"
#include "proto/proto_conversions.h"
#include "proto/seabed_material.h"
#include "render_server/scene/material_map.h"
#include "render_server/scene/object_mesh.h"
#include "render_server/scene/terrain_loader.h"
#include "proto/text_scan.h"

namespace bathyray {
namespace {


std::string ReadServerFile(const std::filesystem::path& terrains_dir, const std::string& name,
                           const std::string& field) {
  if (terrains_dir.empty()) {
    throw SceneInputError(field + ": file '" + name +
                          "' has no content and this server has no --terrains directory");
  }
  const std::filesystem::path relative(name);
  if (relative.is_absolute()) {
    throw SceneInputError(field + ": file '" + name +
                          "' must be relative to the server's --terrains directory");
  }
  for (const auto& part : relative) {
    if (part == "..") {
      throw SceneInputError(field + ": file '" + name + "' must not leave the --terrains directory");
    }
  }
  const std::filesystem::path full = terrains_dir / relative;
  std::ifstream in(full, std::ios::binary);
  if (!in) {
    throw SceneFileMissing(field + ": file '" + name + "' not found in " + terrains_dir.string());
  }
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

void ResolveFile(const std::filesystem::path& terrains_dir, const std::string& field,
                 bool wants_sidecar, v1::SceneFile* file) {
  if (file->name().empty()) throw SceneInputError(field + ".name must be set");
  // A NUL would cut the name short in every error message (what()) and in the path opened.
  const auto is_control = [](char c) { return static_cast<unsigned char>(c) < 0x20; };
  if (std::any_of(file->name().begin(), file->name().end(), is_control)) {
    throw SceneInputError(field + ".name " + Quoted(file->name()) + " contains a control character");
  }
  if (file->content().empty()) {
    file->set_content(ReadServerFile(terrains_dir, file->name(), field));
  }
  if (wants_sidecar && file->sidecar_content().empty()) {
    file->set_sidecar_content(ReadServerFile(terrains_dir, file->name() + ".yaml", field));
  }
}

}  // namespace

void ResolveSceneFiles(const std::filesystem::path& terrains_dir, v1::SceneDescription* scene) {
  v1::SceneFile* terrain = scene->mutable_terrain()->mutable_file();
  ResolveFile(terrains_dir, "scene.terrain.file", LowercaseExtension(terrain->name()) == ".png", terrain);
  if (scene->terrain().has_material_map()) {
    ResolveFile(terrains_dir, "scene.terrain.material_map.file", false,
                scene->mutable_terrain()->mutable_material_map()->mutable_file());
  }
  for (int i = 0; i < scene->objects_size(); ++i) {
    ResolveFile(terrains_dir, "scene.objects[" + std::to_string(i) + "].mesh", false,
                scene->mutable_objects(i)->mutable_mesh());
  }
}

std::shared_ptr<const Scene> BuildScene(const v1::SceneDescription& scene) {
  const auto start = std::chrono::steady_clock::now();
  std::vector<SceneMesh> meshes;
  meshes.reserve(1 + scene.objects_size());

  const v1::Terrain& terrain = scene.terrain();
  GridPlacement placement;
  placement.origin_northing_m = terrain.origin_northing_m();
  placement.origin_easting_m = terrain.origin_easting_m();
  SceneMesh seabed;
  seabed.object_id = 0;
  seabed.name = terrain.file().name();
  seabed.material = terrain.material().empty() ? "sand" : terrain.material();
  LoadedTerrain loaded = LoadTerrain(terrain);
  seabed.mesh_W = std::move(loaded.mesh_W);
  if (seabed.mesh_W.triangles.empty()) {
    throw SceneInputError(terrain.file().name() + ": terrain has no triangles");
  }
  SceneGeoreference georeference{std::move(loaded.crs_wkt), loaded.geo_origin, std::move(loaded.warnings)};
  if (terrain.has_material_map()) {
    const v1::MaterialMap& map_spec = terrain.material_map();
    const MaterialMap map = ParseMaterialMap(map_spec.file().content(), map_spec.file().name(),
                                             map_spec.materials_size(), "scene.terrain.material_map.file");
    // A georeferenced terrain's map is in its CRS (material_map.h).
    const std::vector<Eigen::Vector2d> centroids =
        georeference.crs_wkt.empty()
            ? CentroidsInGrid(seabed.mesh_W, placement)
            : CentroidsInCrs(seabed.mesh_W, georeference.crs_wkt, georeference.geo_origin);
    std::vector<SceneMesh> parts = SplitSeabedByMaterial(
        seabed.mesh_W, map, centroids,
        std::vector<std::string>(map_spec.materials().begin(), map_spec.materials().end()),
        seabed.material, seabed.name);
    for (SceneMesh& part : parts) meshes.push_back(std::move(part));
  } else {
    meshes.push_back(std::move(seabed));
  }

  for (const v1::SceneObject& object : scene.objects()) {
    SceneMesh placed;
    placed.object_id = object.id();
    placed.name = object.name().empty() ? object.mesh().name() : object.name();
    placed.material = object.material().empty() ? "object" : object.material();
    const TriangleMesh mesh_O = ParseObjectMesh(object.mesh().content(), object.mesh().name());
    const double scale = object.scale() == 0.0 ? 1.0 : object.scale();
    AppendTransformed(mesh_O, ToEigen(object.pose_ned()), scale, &placed.mesh_W);
    // Scale and pose are finite doubles, but a placed vertex is a float.
    const auto finite = [](const Eigen::Vector3f& p_W) { return p_W.allFinite(); };
    if (!std::all_of(placed.mesh_W.vertices_m.begin(), placed.mesh_W.vertices_m.end(), finite)) {
      std::ostringstream os;
      os << object.mesh().name() << ": scale " << scale
         << " and pose_ned place vertices beyond the float range (about 3.4e38 m)";
      throw SceneInputError(os.str());
    }
    meshes.push_back(std::move(placed));
  }
  const double parse_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return std::make_shared<const Scene>(ComputeSceneId(scene), scene.name(), std::move(meshes),
                                       parse_time_s, georeference);
}

}  // namespace bathyray
