#include "render_server/camera/camera_projection.h"

#include <cmath>

namespace bathyray {

Eigen::Vector2d ProjectPinhole(const CameraIntrinsics& k, const Eigen::Vector3d& p_C) {
  return {k.fx_px * p_C.x() / p_C.z() + k.cx_px, k.fy_px * p_C.y() / p_C.z() + k.cy_px};
}

CameraIntrinsics IntrinsicsFromHorizontalFov(int width_px, int height_px, double fov_rad) {
  CameraIntrinsics k;
  k.width_px = width_px;
  k.height_px = height_px;
  k.fx_px = 0.5 * width_px / std::tan(0.5 * fov_rad);
  k.fy_px = k.fx_px;
  k.cx_px = 0.5 * (width_px - 1);
  k.cy_px = 0.5 * (height_px - 1);
  return k;
}

Eigen::Matrix4d ClipFromCamera(const CameraIntrinsics& k, double near_m, double far_m) {
  const double w = k.width_px, h = k.height_px;
  Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
  // x_ndc = (2 fx / w) x / z + (2 (cx + 0.5) / w - 1)
  m(0, 0) = 2.0 * k.fx_px / w;
  m(0, 2) = 2.0 * (k.cx_px + 0.5) / w - 1.0;
  m(1, 1) = 2.0 * k.fy_px / h;
  m(1, 2) = 2.0 * (k.cy_px + 0.5) / h - 1.0;
  m(2, 2) = (far_m + near_m) / (far_m - near_m);
  m(2, 3) = -2.0 * far_m * near_m / (far_m - near_m);
  m(3, 2) = 1.0;
  return m;
}

}  // namespace bathyray
