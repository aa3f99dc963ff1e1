// Pinhole projection of the camera optical frame C (x right, y down, z forward) and the
// one conversion to OpenGL: the clip-space matrix that rasterises C directly with image
// rows top-down in the framebuffer (row 0 of glReadPixels is image row v = 0), so no
// row flip is needed after read-back.
//
// Pixel convention (OpenCV): (u, v) = (0, 0) is the centre of the top-left pixel,
//   u = fx x / z + cx,   v = fy y / z + cy.
// OpenGL's window coordinates put pixel centres at i + 0.5, hence cx + 0.5 below.
//
// Thread safety: pure functions; nothing throws.
#pragma once

#include <Eigen/Core>

namespace bathyray {

struct CameraIntrinsics {
  int width_px = 0;
  int height_px = 0;
  double fx_px = 0.0;
  double fy_px = 0.0;
  double cx_px = 0.0;
  double cy_px = 0.0;
};

// (u, v) of p_C (z > 0) without distortion.
Eigen::Vector2d ProjectPinhole(const CameraIntrinsics& k, const Eigen::Vector3d& p_C);

// Intrinsics for a horizontal field of view: square pixels, principal point at the
// image centre ((w - 1) / 2, (h - 1) / 2). fov in (0, pi).
CameraIntrinsics IntrinsicsFromHorizontalFov(int width_px, int height_px, double fov_rad);

// clip = M [x_C, y_C, z_C, 1]^T with
//   x_ndc = 2 (u + 0.5) / w - 1,  y_ndc = 2 (v + 0.5) / h - 1,  w_clip = z_C,
//   z_ndc = -1 at near_m and +1 at far_m.
// y_ndc grows with v: GL's bottom row is the image's top row.
Eigen::Matrix4d ClipFromCamera(const CameraIntrinsics& k, double near_m, double far_m);

}  // namespace bathyray
