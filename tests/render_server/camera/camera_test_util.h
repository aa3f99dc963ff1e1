// Helpers for the camera tests: one process-wide context pool, a default spec and
// decoding of raw results.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "proto/proto_conversions.h"
#include "render_server/camera/camera_frame.h"
#include "render_server/camera/shader_program.h"
#include "render_server/scene/scene_builder.h"
#include "tests/render_server/test_scenes.h"

namespace bathyray::testing {

inline CameraContextPool& TestCameraPool() {
  static CameraContextPool pool(LoadShaderSources({}), 2);
  return pool;
}

// R_BC of a camera looking along body +x (forward): optical x = body y (starboard),
// optical y = body z (down), optical z = body x.
inline Eigen::Quaterniond ForwardLookingR_BC() {
  Eigen::Matrix3d r;
  r.col(0) = Eigen::Vector3d::UnitY();
  r.col(1) = Eigen::Vector3d::UnitZ();
  r.col(2) = Eigen::Vector3d::UnitX();
  return Eigen::Quaterniond(r);
}

// R_BC of a camera looking down body +z with image x to starboard (body y) and image y
// aft (body -x).
inline Eigen::Quaterniond DownLookingR_BC() {
  Eigen::Matrix3d r;
  r.col(0) = Eigen::Vector3d::UnitY();
  r.col(1) = -Eigen::Vector3d::UnitX();
  r.col(2) = Eigen::Vector3d::UnitZ();
  return Eigen::Quaterniond(r);
}

inline v1::CameraSpec SmallCameraSpec(const Eigen::Quaterniond& R_BC, int width = 160, int height = 120) {
  v1::CameraSpec spec;
  ToProto(MakeTransform(Eigen::Vector3d::Zero(), R_BC), spec.mutable_mount_body());
  spec.set_width_px(static_cast<uint32_t>(width));
  spec.set_height_px(static_cast<uint32_t>(height));
  spec.set_horizontal_fov_deg(60.0);
  spec.set_near_m(0.1);
  spec.set_far_m(200.0);
  spec.set_water_type("I");
  spec.set_encoding(v1::IMAGE_ENCODING_RAW);
  return spec;
}

inline v1::CameraResult RenderFrame(const Scene& scene, const RigidTransform& X_WB,
                                    const v1::CameraSpec& spec, uint64_t seed = 1) {
  thread_local CameraFrameScratch scratch;
  v1::CameraResult result;
  RenderCameraFrame(TestCameraPool(), scene, X_WB, MakeCameraParams(spec), seed, 0.0, &scratch,
                    &result);
  return result;
}

inline std::vector<float> DepthOf(const v1::CameraResult& r) {
  std::vector<float> d(r.depth().size() / sizeof(float));
  std::memcpy(d.data(), r.depth().data(), r.depth().size());
  return d;
}

inline std::vector<uint16_t> MaskOf(const v1::CameraResult& r) {
  std::vector<uint16_t> m(r.mask().size() / sizeof(uint16_t));
  std::memcpy(m.data(), r.mask().data(), r.mask().size());
  return m;
}

// Mean of one channel (0 R, 1 G, 2 B) of a raw RGB result.
inline double ChannelMean(const v1::CameraResult& r, int channel) {
  double sum = 0;
  const size_t n = r.image().size() / 3;
  for (size_t i = 0; i < n; ++i) sum += static_cast<uint8_t>(r.image()[3 * i + channel]);
  return sum / static_cast<double>(n);
}

// Centroid (u, v) of the pixels whose mask equals id; (-1, -1) when none.
inline Eigen::Vector2d MaskCentroid(const v1::CameraResult& r, uint16_t id, int* count) {
  const std::vector<uint16_t> mask = MaskOf(r);
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  *count = 0;
  for (uint32_t v = 0; v < r.height_px(); ++v) {
    for (uint32_t u = 0; u < r.width_px(); ++u) {
      if (mask[v * r.width_px() + u] == id) {
        sum += Eigen::Vector2d(u, v);
        ++*count;
      }
    }
  }
  return *count ? Eigen::Vector2d(sum / *count) : Eigen::Vector2d(-1, -1);
}

}  // namespace bathyray::testing
