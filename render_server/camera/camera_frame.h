// One camera frame end to end: X_WC = X_WB X_BC, a context from the pool renders the
// (distortion-enlarged) pinhole view and reads it back, the context goes back to the
// pool, then, off the render path, lens distortion, exposure (sensor_exposure.h, when
// the spec asks for it), sensor noise and encoding (raw RGB8,
// PNG or JPEG via OpenCV) fill the result.
//
// Thread safety: concurrent calls are safe with one scratch per thread.
// Throws std::runtime_error on GL or encoder failures.
#pragma once

#include <cstdint>
#include <memory>

#include "bathyray/v1/camera.pb.h"
#include "proto/frames.h"
#include "render_server/camera/camera_context_pool.h"
#include "render_server/camera/camera_params.h"
#include "render_server/camera/lens_distortion.h"
#include "render_server/camera/sensor_exposure.h"

namespace bathyray {

struct CameraFrameScratch {
  CameraFrameBuffers rendered;
  cv::Mat rgb, distorted, remap_depth, remap_mask, linear;
  ExposureScratch exposure;
  std::vector<uint8_t> encoded;
  std::unique_ptr<DistortionPlan> plan;
};

void RenderCameraFrame(CameraContextPool& pool, const Scene& scene, const RigidTransform& X_WB,
                       const CameraParams& params, uint64_t seed, double t_s,
                       CameraFrameScratch* scratch, v1::CameraResult* result);

}  // namespace bathyray
