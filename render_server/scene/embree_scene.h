// One Embree BVH over a scene's meshes. Geometry i of the BVH is mesh i of the scene;
// its object id travels with the hit.
//
// Thread safety: built once, then Intersect may be called from any number of threads.
// Throws std::runtime_error when Embree fails (out of memory, bad geometry).
#pragma once

#include <embree3/rtcore.h>

#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "render_server/scene/triangle_mesh.h"

namespace bathyray {

// The process-wide Embree device (created on first use).
RTCDevice SharedEmbreeDevice();

struct RayHit {
  float distance_m = std::numeric_limits<float>::infinity();  // along the unit direction
  uint32_t geometry_index = 0;
  uint32_t object_id = 0;
  uint32_t triangle_index = 0;
  Eigen::Vector3f normal_W = Eigen::Vector3f::Zero();  // unit geometric normal, not oriented
  bool hit() const { return distance_m < std::numeric_limits<float>::infinity(); }
};

class EmbreeScene {
 public:
  // meshes_W: vertices in the world frame (NED, m); object_ids[i] labels meshes_W[i].
  EmbreeScene(std::span<const TriangleMesh* const> meshes_W, std::span<const uint32_t> object_ids);
  ~EmbreeScene();
  EmbreeScene(const EmbreeScene&) = delete;
  EmbreeScene& operator=(const EmbreeScene&) = delete;

  // First hit of the ray origin + t * direction for t in [0, max_distance_m].
  // direction_W must be unit length. A ray Embree cannot trace (a component of the origin
  // or direction beyond 1.844e18 or not finite, a NaN max_distance_m) is a miss.
  RayHit Intersect(const Eigen::Vector3f& origin_W, const Eigen::Vector3f& direction_W,
                   float max_distance_m) const;

  // First hits of a fan of rays from one origin, traced in packets of 16
  // (rtcIntersect16): hits[i] belongs to directions_W[i]. Same results as Intersect.
  void IntersectFan(const Eigen::Vector3f& origin_W, std::span<const Eigen::Vector3f> directions_W,
                    float max_distance_m, std::span<RayHit> hits) const;

  RTCScene handle() const { return scene_; }

 private:
  RTCScene scene_ = nullptr;
  std::vector<uint32_t> object_ids_;
};

}  // namespace bathyray
