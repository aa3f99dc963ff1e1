#include "render_server/scene/embree_scene.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <stdexcept>
#include <string>

namespace bathyray {
namespace {

void ReportEmbreeError(void* /*user*/, RTCError code, const char* message) {
  std::fprintf(stderr, "embree error %d: %s\n", static_cast<int>(code), message ? message : "");
}

// Embree asserts that a ray is valid (RayK::valid(): every origin and direction component
// within FLT_LARGE = 1.844e18 in magnitude, tnear and tfar not NaN), and Debian's
// libembree3 keeps its assertions: one such ray would abort the whole server. A pose
// that is finite as a double can still be out there (or infinite as a float), so rays
// Embree would refuse are misses and never reach it.
constexpr float kEmbreeLargest = 1.844e18f;

bool EmbreeAcceptsOrigin(const Eigen::Vector3f& origin_W, float max_distance_m) {
  return (origin_W.array().abs() <= kEmbreeLargest).all() && !std::isnan(max_distance_m);
}

bool EmbreeAcceptsDirection(const Eigen::Vector3f& direction_W) {
  return (direction_W.array().abs() <= kEmbreeLargest).all();
}

}  // namespace

RTCDevice SharedEmbreeDevice() {
  static RTCDevice device = [] {
    RTCDevice d = rtcNewDevice(nullptr);
    if (d == nullptr) {
      throw std::runtime_error("embree: rtcNewDevice failed (error " +
                               std::to_string(rtcGetDeviceError(nullptr)) + ")");
    }
    rtcSetDeviceErrorFunction(d, ReportEmbreeError, nullptr);
    return d;
  }();
  return device;
}

EmbreeScene::EmbreeScene(std::span<const TriangleMesh* const> meshes_W,
                         std::span<const uint32_t> object_ids)
    : object_ids_(object_ids.begin(), object_ids.end()) {
  if (meshes_W.size() != object_ids.size()) {
    throw std::invalid_argument("EmbreeScene: one object id per mesh");
  }
  RTCDevice device = SharedEmbreeDevice();
  scene_ = rtcNewScene(device);
  rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_HIGH);
  // Watertight: rays through shared edges and vertices of the terrain grid must hit.
  rtcSetSceneFlags(scene_, RTC_SCENE_FLAG_ROBUST);
  for (size_t i = 0; i < meshes_W.size(); ++i) {
    const TriangleMesh& mesh = *meshes_W[i];
    RTCGeometry geometry = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    // Embree pads its own buffers, so copying avoids the 16-byte over-read rule of
    // shared buffers.
    auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(
        geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float),
        mesh.vertices_m.size()));
    auto* indices = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(
        geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(uint32_t),
        mesh.triangles.size()));
    if (vertices == nullptr || indices == nullptr) {
      rtcReleaseGeometry(geometry);
      rtcReleaseScene(scene_);
      throw std::runtime_error("embree: cannot allocate geometry buffers");
    }
    for (size_t v = 0; v < mesh.vertices_m.size(); ++v) {
      std::memcpy(vertices + 3 * v, mesh.vertices_m[v].data(), 3 * sizeof(float));
    }
    std::memcpy(indices, mesh.triangles.data(), mesh.triangles.size() * 3 * sizeof(uint32_t));
    rtcCommitGeometry(geometry);
    rtcAttachGeometryByID(scene_, geometry, static_cast<unsigned>(i));
    rtcReleaseGeometry(geometry);
  }
  rtcCommitScene(scene_);
  const RTCError error = rtcGetDeviceError(device);
  if (error != RTC_ERROR_NONE) {
    rtcReleaseScene(scene_);
    throw std::runtime_error("embree: scene build failed (error " +
                             std::to_string(static_cast<int>(error)) + ")");
  }
}

EmbreeScene::~EmbreeScene() {
  if (scene_ != nullptr) rtcReleaseScene(scene_);
}

RayHit EmbreeScene::Intersect(const Eigen::Vector3f& origin_W, const Eigen::Vector3f& direction_W,
                              float max_distance_m) const {
  if (!EmbreeAcceptsOrigin(origin_W, max_distance_m) || !EmbreeAcceptsDirection(direction_W)) return RayHit{};
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit query;
  query.ray.org_x = origin_W.x();
  query.ray.org_y = origin_W.y();
  query.ray.org_z = origin_W.z();
  query.ray.dir_x = direction_W.x();
  query.ray.dir_y = direction_W.y();
  query.ray.dir_z = direction_W.z();
  query.ray.tnear = 0.0f;
  query.ray.tfar = max_distance_m;
  query.ray.time = 0.0f;
  query.ray.mask = 0xFFFFFFFFu;
  query.ray.id = 0;
  query.ray.flags = 0;
  query.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  query.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(scene_, &context, &query);

  RayHit hit;
  if (query.hit.geomID == RTC_INVALID_GEOMETRY_ID) return hit;
  hit.distance_m = query.ray.tfar;
  hit.geometry_index = query.hit.geomID;
  hit.object_id = object_ids_[query.hit.geomID];
  hit.triangle_index = query.hit.primID;
  hit.normal_W = Eigen::Vector3f(query.hit.Ng_x, query.hit.Ng_y, query.hit.Ng_z).normalized();
  return hit;
}

void EmbreeScene::IntersectFan(const Eigen::Vector3f& origin_W,
                               std::span<const Eigen::Vector3f> directions_W, float max_distance_m,
                               std::span<RayHit> hits) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  alignas(64) RTCRayHit16 packet;
  alignas(64) int valid[16];
  const size_t n = directions_W.size();
  if (!EmbreeAcceptsOrigin(origin_W, max_distance_m)) {
    std::fill(hits.begin(), hits.begin() + static_cast<std::ptrdiff_t>(n), RayHit{});
    return;
  }
  for (size_t base = 0; base < n; base += 16) {
    const size_t count = std::min<size_t>(16, n - base);
    for (size_t k = 0; k < 16; ++k) {
      const bool live = k < count;
      const Eigen::Vector3f& d = directions_W[live ? base + k : base];
      valid[k] = live && EmbreeAcceptsDirection(d) ? -1 : 0;
      packet.ray.org_x[k] = origin_W.x();
      packet.ray.org_y[k] = origin_W.y();
      packet.ray.org_z[k] = origin_W.z();
      packet.ray.dir_x[k] = d.x();
      packet.ray.dir_y[k] = d.y();
      packet.ray.dir_z[k] = d.z();
      packet.ray.tnear[k] = 0.0f;
      packet.ray.tfar[k] = max_distance_m;
      packet.ray.time[k] = 0.0f;
      packet.ray.mask[k] = 0xFFFFFFFFu;
      packet.ray.id[k] = static_cast<unsigned>(k);
      packet.ray.flags[k] = 0;
      packet.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
      packet.hit.instID[0][k] = RTC_INVALID_GEOMETRY_ID;
    }
    rtcIntersect16(valid, scene_, &context, &packet);
    for (size_t k = 0; k < count; ++k) {
      RayHit& hit = hits[base + k];
      hit = RayHit{};
      const unsigned geometry = packet.hit.geomID[k];
      if (geometry == RTC_INVALID_GEOMETRY_ID) continue;
      hit.distance_m = packet.ray.tfar[k];
      hit.geometry_index = geometry;
      hit.object_id = object_ids_[geometry];
      hit.triangle_index = packet.hit.primID[k];
      hit.normal_W =
          Eigen::Vector3f(packet.hit.Ng_x[k], packet.hit.Ng_y[k], packet.hit.Ng_z[k]).normalized();
    }
  }
}

}  // namespace bathyray
