#include "dynamics_client/dataset/object_catalogue.h"

#include <cmath>
#include <filesystem>
#include <set>
#include <stdexcept>

#include "proto/checks.h"
#include "proto/message_file.h"
#include "proto/seabed_material.h"
#include "proto/text_scan.h"
#include "render_server/scene/object_mesh.h"
#include "render_server/scene/scene_error.h"
#include "render_server/scene/triangle_mesh.h"

namespace bathyray {
namespace {

[[noreturn]] void Fail(const std::string& path, const std::string& field, const std::string& what) {
  Throw<std::runtime_error>(path, ": ", field, ": ", what);
}

bool IsClassNameChar(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
}

void CheckClass(const std::string& path, const std::string& field, const v1::CatalogueObject& object) {
  if (object.class_name().empty()) Fail(path, field + ".class_name", "must be set");
  for (char c : object.class_name()) {
    if (!IsClassNameChar(c)) {
      Fail(path, field + ".class_name",
           "'" + object.class_name() + "' may only hold letters, digits, '_' and '-'");
    }
  }
  for (int m = 0; m < object.materials_size(); ++m) {
    if (!ParseSeabedMaterial(object.materials(m)) || object.materials(m).empty()) {
      Fail(path, field + ".materials[" + std::to_string(m) + "]",
           "unknown material '" + object.materials(m) + "' (known: " + KnownMaterialNames() + ")");
    }
  }
  const double scale_min = object.scale().min();
  const double scale_max = object.scale().max();
  const bool scale_default = scale_min == 0.0 && scale_max == 0.0;
  if (!scale_default &&
      (!std::isfinite(scale_min) || !std::isfinite(scale_max) || scale_min <= 0.0 || scale_max < scale_min)) {
    Fail(path, field + ".scale",
         "needs 0 < min <= max (both 0 means 1), got min " + FormatNumber(scale_min) + ", max " +
             FormatNumber(scale_max));
  }
  if (!std::isfinite(object.max_tilt_deg()) || object.max_tilt_deg() < 0.0 || object.max_tilt_deg() >= 90.0) {
    Fail(path, field + ".max_tilt_deg",
         "must be in [0, 90), got " + FormatNumber(object.max_tilt_deg()));
  }
  if (object.mesh().empty()) Fail(path, field + ".mesh", "must be set");
}

}  // namespace

int LoadedCatalogue::IndexOf(const std::string& class_name) const {
  for (int i = 0; i < spec.objects_size(); ++i) {
    if (spec.objects(i).class_name() == class_name) return i;
  }
  return -1;
}

std::string DefaultCataloguePath() { return std::string(BATHYRAY_SOURCE_DIR) + "/terrains/objects/catalogue.yaml"; }

LoadedCatalogue LoadObjectCatalogue(const std::string& path) {
  LoadedCatalogue catalogue;
  catalogue.path = path;
  LoadMessageFile(path, &catalogue.spec);
  if (catalogue.spec.objects_size() == 0) Fail(path, "objects", "the catalogue has no objects");
  const std::filesystem::path directory = std::filesystem::path(path).parent_path();
  std::set<std::string> names;
  for (int i = 0; i < catalogue.spec.objects_size(); ++i) {
    const v1::CatalogueObject& object = catalogue.spec.objects(i);
    const std::string field = "objects[" + std::to_string(i) + "]";
    CheckClass(path, field, object);
    if (!names.insert(object.class_name()).second) {
      Fail(path, field + ".class_name", "duplicate class '" + object.class_name() + "'");
    }
    CatalogueClass loaded;
    loaded.mesh_file_name = object.mesh();
    const std::filesystem::path mesh_path = std::filesystem::path(object.mesh()).is_absolute()
                                                ? std::filesystem::path(object.mesh())
                                                : directory / object.mesh();
    loaded.mesh_path = mesh_path.string();
    if (!std::filesystem::is_regular_file(mesh_path)) {
      Fail(path, field + ".mesh", "mesh file '" + object.mesh() + "' not found (looked for " + loaded.mesh_path + ")");
    }
    loaded.mesh_bytes = ReadFileBytes(loaded.mesh_path);
    TriangleMesh mesh_O;
    try {
      mesh_O = ParseObjectMesh(loaded.mesh_bytes, object.mesh());
    } catch (const SceneError& error) {
      Fail(path, field + ".mesh", error.what());
    }
    const Eigen::AlignedBox3d bounds = Bounds(mesh_O);
    loaded.bounds_min_O_m = bounds.min();
    loaded.bounds_max_O_m = bounds.max();
    loaded.triangle_count = mesh_O.triangles.size();
    if (std::abs(bounds.max().z()) > kCatalogueFrameToleranceM) {
      Fail(path, field + ".mesh",
           "'" + object.mesh() +
               "' must rest with its lowest point at z = 0 (z down, every vertex z <= 0), "
               "its largest z is " +
               FormatNumber(bounds.max().z()) + " m");
    }
    const Eigen::Vector3d centre_O = bounds.center();
    if (std::abs(centre_O.x()) > kCatalogueFrameToleranceM || std::abs(centre_O.y()) > kCatalogueFrameToleranceM) {
      Fail(path, field + ".mesh",
           "'" + object.mesh() + "' must be centred on x = y = 0, its bounding box centre is (" +
               FormatNumber(centre_O.x()) + ", " + FormatNumber(centre_O.y()) + ") m");
    }
    if (!(bounds.sizes().minCoeff() > 0.0)) {
      Fail(path, field + ".mesh",
           "'" + object.mesh() + "' is flat (bounds " + FormatNumber(bounds.sizes().x()) + " x " +
               FormatNumber(bounds.sizes().y()) + " x " + FormatNumber(bounds.sizes().z()) + " m)");
    }
    loaded.vertices_O_m.reserve(mesh_O.vertices_m.size());
    for (const Eigen::Vector3f& p_O : mesh_O.vertices_m) loaded.vertices_O_m.push_back(p_O.cast<double>());
    catalogue.classes.push_back(std::move(loaded));
  }
  return catalogue;
}

}  // namespace bathyray
