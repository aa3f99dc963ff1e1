// An immutable scene: the terrain and object meshes in NED, and the Embree BVH over
// them. Shared read-only by every request that names the scene's id.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "bathyray/v1/scene.pb.h"
#include "render_server/scene/embree_scene.h"
#include "render_server/scene/triangle_mesh.h"

namespace bathyray {

// Embree's BVH bytes per triangle for our build settings (RTC_BUILD_QUALITY_HIGH,
// RTC_SCENE_FLAG_ROBUST), beyond its vertex and index buffers. Measured once (Embree
// 3.13.5, grid terrains of 0.125 to 3.9 M triangles, rtcSetDeviceMemoryMonitorFunction
// and /proc/self/statm): Embree holds 72-85 B/triangle after the build, of which
// 53-67 B are the BVH and the rest its buffer copies; RSS grew by 65-77 B/triangle.
// A build briefly needs about 35 B/triangle more (Embree's peak: 105-118 B/triangle).
inline constexpr uint64_t kEmbreeBvhBytesPerTriangle = 64;

struct SceneMesh {
  uint32_t object_id = 0;  // 0 = seabed
  std::string name;
  std::string material;
  TriangleMesh mesh_W;  // vertices in NED, metres
};

// Where a georeferenced scene lies (SceneInfo.crs_wkt, .geo_origin), and what its
// reader warned of (SceneInfo.warnings); empty for a scene in local metres.
struct SceneGeoreference {
  std::string crs_wkt;
  v1::GeoPoint geo_origin;
  std::vector<std::string> warnings;
};

class Scene {
 public:
  // Builds the BVH. Throws std::runtime_error if Embree fails.
  Scene(std::string scene_id, std::string name, std::vector<SceneMesh> meshes,
        double parse_time_s, const SceneGeoreference& georeference = {});

  const std::string& id() const { return info_.scene_id(); }
  const v1::SceneInfo& info() const { return info_; }
  // True when the scene has a CRS and geographic origin (W is their local tangent frame).
  bool georeferenced() const { return !info_.crs_wkt().empty(); }
  const EmbreeScene& bvh() const { return *bvh_; }
  const std::vector<SceneMesh>& meshes() const { return meshes_; }
  // Estimated bytes this scene holds: its meshes (vertices, indices, names), Embree's
  // copies of them and the BVH (kEmbreeBvhBytesPerTriangle), and the info. Not counted:
  // the camera's tiled geometry with its normals, which the camera caches separately.
  uint64_t memory_bytes() const { return memory_bytes_; }

 private:
  std::vector<SceneMesh> meshes_;
  std::unique_ptr<EmbreeScene> bvh_;
  v1::SceneInfo info_;
  uint64_t memory_bytes_ = 0;
};

}  // namespace bathyray
