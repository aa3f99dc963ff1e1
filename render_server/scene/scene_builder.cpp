#include "render_server/scene/scene_builder.h"

#include <algorithm>
#include <chrono>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>

#include "proto/content_hash.h"
#include "proto/proto_conversions.h"
#include "render_server/acoustic/seabed_material.h"
#include "render_server/scene/material_map.h"
#include "render_server/scene/object_mesh.h"
#include "render_server/scene/terrain_loader.h"
#include "render_server/scene/text_scan.h"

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

// The map's cells are checked where they are parsed (BuildScene), once.
std::string ValidateMaterialMap(const v1::MaterialMap& map) {
  const std::string field = "scene.terrain.material_map";
  const v1::SceneFile& file = map.file();
  if (file.name().empty()) return field + ".file.name must be set";
  if (LowercaseExtension(file.name()) != ".asc") {
    return field + ".file " + Quoted(file.name()) + " must be an ESRI ASCII grid (.asc)";
  }
  if (file.content().empty()) return field + ".file " + Quoted(file.name()) + " is empty";
  if (!file.sidecar_content().empty()) {
    return field + ".file " + Quoted(file.name()) + " has a sidecar, but a material map takes none";
  }
  if (map.materials_size() < 1 || map.materials_size() > kMaxMaterialClasses) {
    return field + ".materials must name 1 to " + std::to_string(kMaxMaterialClasses) +
           " materials (class code k names materials[k]), got " + std::to_string(map.materials_size());
  }
  for (int k = 0; k < map.materials_size(); ++k) {
    const std::optional<SeabedMaterial> material =
        map.materials(k).empty() ? std::nullopt : ParseSeabedMaterial(map.materials(k));
    if (!material || *material == SeabedMaterial::kObject) {
      return field + ".materials[" + std::to_string(k) + "] " + Quoted(map.materials(k)) +
             " is not a seabed material (mud, sand, gravel, rock)";
    }
  }
  return {};
}

void HashFile(const v1::SceneFile& file, ContentHasher* hasher) {
  hasher->Add(LowercaseExtension(file.name()));
  hasher->Add(file.content());
  hasher->Add(file.sidecar_content());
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

std::string ValidateSceneDescription(const v1::SceneDescription& scene) {
  if (!scene.has_terrain() || scene.terrain().file().name().empty()) {
    return "scene.terrain.file.name must be set";
  }
  if (scene.terrain().file().content().empty()) {
    return "scene.terrain.file '" + scene.terrain().file().name() + "' is empty";
  }
  if (!std::isfinite(scene.terrain().origin_northing_m()) ||
      !std::isfinite(scene.terrain().origin_easting_m())) {
    return "scene.terrain.origin_northing_m/origin_easting_m must be finite";
  }
  if (!ParseSeabedMaterial(scene.terrain().material())) {
    return "scene.terrain.material '" + scene.terrain().material() +
           "' is unknown (known: " + KnownMaterialNames() + ")";
  }
  if (scene.terrain().has_material_map()) {
    std::string error = ValidateMaterialMap(scene.terrain().material_map());
    if (!error.empty()) return error;
  }
  std::set<uint32_t> ids;
  for (int i = 0; i < scene.objects_size(); ++i) {
    const v1::SceneObject& object = scene.objects(i);
    const std::string field = "scene.objects[" + std::to_string(i) + "]";
    if (!ParseSeabedMaterial(object.material())) {
      return field + ".material '" + object.material() + "' is unknown (known: " +
             KnownMaterialNames() + ")";
    }
    if (object.id() == 0) return field + ".id must be >= 1 (0 is the seabed)";
    if (!ids.insert(object.id()).second) {
      return field + ".id " + std::to_string(object.id()) + " is used twice";
    }
    if (object.mesh().content().empty()) {
      return field + ".mesh '" + object.mesh().name() + "' is empty";
    }
    if (!object.has_pose_ned()) return field + ".pose_ned must be set";
    std::string error = ValidatePose(object.pose_ned(), field + ".pose_ned");
    if (!error.empty()) return error;
    if (!std::isfinite(object.scale()) || object.scale() < 0.0) {
      std::ostringstream os;
      os << field << ".scale must be >= 0 (0 means 1), got " << object.scale();
      return os.str();
    }
  }
  return {};
}

std::string ComputeSceneId(const v1::SceneDescription& scene) {
  ContentHasher hasher;
  hasher.Add("bathyray.v1.scene");
  HashFile(scene.terrain().file(), &hasher);
  hasher.AddDouble(scene.terrain().origin_northing_m());
  hasher.AddDouble(scene.terrain().origin_easting_m());
  hasher.Add(scene.terrain().material());
  // Only with a map, so that the ids of scenes without one stay what they were.
  if (scene.terrain().has_material_map()) {
    const v1::MaterialMap& map = scene.terrain().material_map();
    hasher.Add("material_map");
    HashFile(map.file(), &hasher);
    hasher.AddUint(static_cast<uint64_t>(map.materials_size()));
    for (const std::string& material : map.materials()) hasher.Add(material);
  }
  hasher.AddUint(static_cast<uint64_t>(scene.objects_size()));
  for (const v1::SceneObject& object : scene.objects()) {
    hasher.AddUint(object.id());
    HashFile(object.mesh(), &hasher);
    const v1::Pose& pose = object.pose_ned();
    for (double value : {pose.position_m().x(), pose.position_m().y(), pose.position_m().z(),
                         pose.orientation().w(), pose.orientation().x(), pose.orientation().y(),
                         pose.orientation().z(), object.scale()}) {
      hasher.AddDouble(value);
    }
    hasher.Add(object.material());
  }
  return hasher.HexDigest();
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
  seabed.mesh_W = LoadTerrainMesh(terrain.file().name(), terrain.file().content(),
                                  terrain.file().sidecar_content(), placement);
  if (seabed.mesh_W.triangles.empty()) {
    throw SceneInputError(terrain.file().name() + ": terrain has no triangles");
  }
  if (terrain.has_material_map()) {
    const v1::MaterialMap& map_spec = terrain.material_map();
    const MaterialMap map = ParseMaterialMap(map_spec.file().content(), map_spec.file().name(),
                                             map_spec.materials_size(), "scene.terrain.material_map.file");
    std::vector<SceneMesh> parts = SplitSeabedByMaterial(
        seabed.mesh_W, map, placement,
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
                                       parse_time_s);
}

}  // namespace bathyray
