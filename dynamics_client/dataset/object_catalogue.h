// The object catalogue of the dataset tool (ObjectCatalogue in dataset.proto, shipped as
// terrains/objects/catalogue.yaml): which objects a world may hold, their meshes, scales,
// materials, tilt and burial. Loading reads every mesh with the render server's reader
// (render_server/scene/object_mesh.h), so a catalogue that loads here builds on a server.
//
// Mesh frame O (CatalogueObject.mesh): FRD-like and right-handed (x along the object, z
// down), metres, resting upright: lowest point at z = 0, every vertex at z <= 0, the
// horizontal bounding box centred on x = y = 0. Checked to kCatalogueFrameToleranceM.
// Thread safety: pure functions; LoadedCatalogue is plain data.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "bathyray/v1/dataset.pb.h"

namespace bathyray {

// How far a mesh may stray from the frame convention above: 1 mm.
inline constexpr double kCatalogueFrameToleranceM = 1e-3;

struct CatalogueClass {
  std::string mesh_file_name;  // as written in the catalogue (relative to it)
  std::string mesh_path;       // resolved path that was read
  std::string mesh_bytes;      // the whole file, sent to the server as SceneFile.content
  // Axis-aligned bounds of the mesh vertices in O, metres (after the frame checks).
  Eigen::Vector3d bounds_min_O_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d bounds_max_O_m = Eigen::Vector3d::Zero();
  // Every vertex in O, metres, for placement (footprint and lowest point after a tilt).
  std::vector<Eigen::Vector3d> vertices_O_m;
  uint64_t triangle_count = 0;
};

struct LoadedCatalogue {
  std::string path;          // the catalogue file
  v1::ObjectCatalogue spec;  // as read, defaults not filled in
  std::vector<CatalogueClass> classes;  // classes[i] belongs to spec.objects(i)

  // Index into spec.objects / classes, or -1.
  int IndexOf(const std::string& class_name) const;
};

// The shipped catalogue, terrains/objects/catalogue.yaml of the source tree.
std::string DefaultCataloguePath();

// Reads and checks a catalogue file. Throws std::runtime_error "PATH: objects[i].FIELD: ..."
// naming the file, the field and the offending value for: an unreadable or malformed file
// (LoadMessageFile's errors), no objects, an empty or duplicate class_name or one with
// characters other than letters, digits, '_' and '-', an empty or missing mesh file, a mesh
// the server's reader refuses (its message), a mesh whose lowest point (largest z) is not
// at z = 0 within 1 mm or whose horizontal bounding box is not centred on x = y = 0 within
// 1 mm, an unknown material (ParseSeabedMaterial, listing the known names), a scale range
// that is not finite, not > 0 or has min > max, max_tilt_deg outside [0, 90).
LoadedCatalogue LoadObjectCatalogue(const std::string& path);

}  // namespace bathyray
