#include "proto/scene_upload.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>

#include "proto/content_hash.h"
#include "proto/number_text.h"
#include "proto/proto_conversions.h"
#include "proto/seabed_material.h"
#include "proto/text_scan.h"

namespace bathyray {
namespace {

void HashFile(const v1::SceneFile& file, ContentHasher* hasher) {
  hasher->Add(LowercaseExtension(file.name()));
  hasher->Add(file.content());
  hasher->Add(file.sidecar_content());
}

std::string CheckFile(const v1::SceneFile& file, const std::string& field, bool wants_sidecar) {
  if (file.name().empty()) return field + ".name must be set";
  if (file.content().empty()) {
    return field + " '" + file.name() +
           "' has no content (a bundle carries file bytes, not server-side names)";
  }
  if (wants_sidecar && file.sidecar_content().empty()) {
    return field + ".sidecar_content of '" + file.name() +
           "' is empty (a .png heightmap needs its sidecar YAML inline in a bundle)";
  }
  return {};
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

std::string ValidateGeoFields(const v1::Terrain& terrain) {
  const bool gdal = ReadsTerrainWithGdal(terrain);
  const auto only_gdal = [&](const char* field) {
    return std::string("scene.terrain.") + field + " is only for rasters GDAL reads, not " +
           Quoted(terrain.file().name());
  };
  if (terrain.has_bounds()) {
    if (!gdal) return only_gdal("bounds");
    const v1::RasterBounds& b = terrain.bounds();
    if (!(std::isfinite(b.x_min()) && std::isfinite(b.y_min()) && std::isfinite(b.x_max()) &&
          std::isfinite(b.y_max()) && b.x_min() < b.x_max() && b.y_min() < b.y_max())) {
      std::string error = "scene.terrain.bounds ";
      error += MessageNumbers({b.x_min(), b.y_min(), b.x_max(), b.y_max()});
      error += " must be finite with x_min < x_max and y_min < y_max";
      return error;
    }
  }
  if (terrain.overview_level() != 0 && !gdal) return only_gdal("overview_level");
  if (!terrain.crs().empty() && !gdal) return only_gdal("crs");
  if (terrain.has_geo_origin()) {
    if (!gdal) return only_gdal("geo_origin");
    const v1::GeoPoint& origin = terrain.geo_origin();
    if (!(std::abs(origin.lat_deg()) <= 90.0) || !(std::abs(origin.lon_deg()) <= 180.0)) {
      std::string error = "scene.terrain.geo_origin (lat_deg ";
      error += MessageNumber(origin.lat_deg());
      error += ", lon_deg ";
      error += MessageNumber(origin.lon_deg());
      error += ") must lie within [-90, 90] x [-180, 180]";
      return error;
    }
  }
  return {};
}

}  // namespace

bool ReadsTerrainWithGdal(const v1::Terrain& terrain) {
  const std::string extension = LowercaseExtension(terrain.file().name());
  if (extension == ".png" || extension == ".xyz" || extension == ".csv") return false;
  if (extension != ".asc") return true;
  return terrain.has_bounds() || terrain.overview_level() != 0 || !terrain.crs().empty() ||
         terrain.has_geo_origin();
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
  if (std::string error = ValidateGeoFields(scene.terrain()); !error.empty()) return error;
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
  // Each only when set, so that the ids of scenes without them stay what they were.
  const v1::Terrain& terrain = scene.terrain();
  if (terrain.has_bounds()) {
    hasher.Add("bounds");
    for (double value : {terrain.bounds().x_min(), terrain.bounds().y_min(), terrain.bounds().x_max(),
                         terrain.bounds().y_max()}) {
      hasher.AddDouble(value);
    }
  }
  if (terrain.overview_level() != 0) {
    hasher.Add("overview_level");
    hasher.AddUint(terrain.overview_level());
  }
  if (!terrain.crs().empty()) {
    hasher.Add("crs");
    hasher.Add(terrain.crs());
  }
  if (terrain.has_geo_origin()) {
    hasher.Add("geo_origin");
    hasher.AddDouble(terrain.geo_origin().lat_deg());
    hasher.AddDouble(terrain.geo_origin().lon_deg());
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

bool IsSceneId(const std::string& id) {
  return id.size() == 64 && std::all_of(id.begin(), id.end(), [](char c) {
           return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f');
         });
}

std::string FindFileWithoutContent(const v1::SceneDescription& scene) {
  const v1::SceneFile& terrain = scene.terrain().file();
  std::string error =
      CheckFile(terrain, "scene.terrain.file", LowercaseExtension(terrain.name()) == ".png");
  if (error.empty() && scene.terrain().has_material_map()) {
    error = CheckFile(scene.terrain().material_map().file(), "scene.terrain.material_map.file", false);
  }
  for (int i = 0; error.empty() && i < scene.objects_size(); ++i) {
    error =
        CheckFile(scene.objects(i).mesh(), "scene.objects[" + std::to_string(i) + "].mesh", false);
  }
  return error;
}

std::vector<v1::SceneUploadChunk> ChunkSceneBundle(const v1::SceneDescription& scene,
                                                   const std::string& scene_id,
                                                   size_t chunk_bytes) {
  if (chunk_bytes == 0) throw std::invalid_argument("ChunkSceneBundle: chunk_bytes must be >= 1");
  if (!IsSceneId(scene_id)) {
    throw std::invalid_argument("scene_id '" + scene_id + "' is not 64 lower-case hex characters");
  }
  if (std::string error = FindFileWithoutContent(scene); !error.empty()) {
    throw std::invalid_argument(error);
  }
  const std::string bytes = scene.SerializeAsString();
  std::vector<v1::SceneUploadChunk> chunks;
  chunks.reserve((bytes.size() + chunk_bytes - 1) / chunk_bytes);
  for (size_t offset = 0; offset < bytes.size(); offset += chunk_bytes) {
    v1::SceneUploadChunk& chunk = chunks.emplace_back();
    chunk.set_scene_id(scene_id);
    chunk.set_total_bytes(bytes.size());
    chunk.set_offset(offset);
    chunk.set_data(bytes.substr(offset, chunk_bytes));
  }
  return chunks;
}

}  // namespace bathyray
