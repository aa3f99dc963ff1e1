#include "render_server/camera/lens_distortion.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include <opencv2/calib3d.hpp>

namespace bathyray {

DistortionPlan MakeDistortionPlan(const CameraIntrinsics& k, const DistortionCoefficients& d) {
  const int w = k.width_px, h = k.height_px;
  const cv::Matx33d K(k.fx_px, 0, k.cx_px, 0, k.fy_px, k.cy_px, 0, 0, 1);
  const cv::Vec<double, 5> D(d.k1, d.k2, d.p1, d.p2, d.k3);
  std::vector<cv::Point2d> distorted(static_cast<size_t>(w) * static_cast<size_t>(h));
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) distorted[static_cast<size_t>(v) * w + u] = cv::Point2d(u, v);
  }
  std::vector<cv::Point2d> undistorted;
  cv::undistortPoints(distorted, undistorted, K, D, cv::noArray(), K,
                      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 100, 1e-10));
  double min_u = 0, min_v = 0, max_u = w - 1, max_v = h - 1;
  for (const cv::Point2d& p : undistorted) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) {
      throw std::invalid_argument("distortion has no inverse over the image (non-finite point)");
    }
    min_u = std::min(min_u, p.x);
    max_u = std::max(max_u, p.x);
    min_v = std::min(min_v, p.y);
    max_v = std::max(max_v, p.y);
  }
  const double margin_u = (kMaxDistortionEnlargement - 1.0) * 0.5 * w;
  const double margin_v = (kMaxDistortionEnlargement - 1.0) * 0.5 * h;
  min_u = std::max(min_u, -margin_u);
  min_v = std::max(min_v, -margin_v);
  max_u = std::min(max_u, w - 1 + margin_u);
  max_v = std::min(max_v, h - 1 + margin_v);
  const int x0 = static_cast<int>(std::floor(min_u)) - 1;
  const int y0 = static_cast<int>(std::floor(min_v)) - 1;
  const int x1 = static_cast<int>(std::ceil(max_u)) + 1;
  const int y1 = static_cast<int>(std::ceil(max_v)) + 1;

  DistortionPlan plan;
  plan.coefficients = d;
  plan.output = k;
  plan.render = k;
  plan.render.width_px = x1 - x0 + 1;
  plan.render.height_px = y1 - y0 + 1;
  plan.render.cx_px = k.cx_px - x0;
  plan.render.cy_px = k.cy_px - y0;
  plan.map_x.create(h, w, CV_32F);
  plan.map_y.create(h, w, CV_32F);
  for (int v = 0; v < h; ++v) {
    float* mx = plan.map_x.ptr<float>(v);
    float* my = plan.map_y.ptr<float>(v);
    for (int u = 0; u < w; ++u) {
      const cv::Point2d& p = undistorted[static_cast<size_t>(v) * w + u];
      mx[u] = static_cast<float>(p.x - x0);
      my[u] = static_cast<float>(p.y - y0);
    }
  }
  return plan;
}

bool PlanMatches(const DistortionPlan& plan, const CameraIntrinsics& k,
                 const DistortionCoefficients& d) {
  const DistortionCoefficients& plan_d = plan.coefficients;
  const CameraIntrinsics& o = plan.output;
  return o.width_px == k.width_px && o.height_px == k.height_px && o.fx_px == k.fx_px &&
         o.fy_px == k.fy_px && o.cx_px == k.cx_px && o.cy_px == k.cy_px && d.k1 == plan_d.k1 &&
         d.k2 == plan_d.k2 && d.p1 == plan_d.p1 && d.p2 == plan_d.p2 && d.k3 == plan_d.k3;
}

}  // namespace bathyray
