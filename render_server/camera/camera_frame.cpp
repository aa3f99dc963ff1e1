#include "render_server/camera/camera_frame.h"

#include <bit>
#include <chrono>
#include <cstring>
#include <optional>
#include <span>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "proto/proto_conversions.h"
#include "render_server/camera/sensor_effects.h"

namespace bathyray {
namespace {

static_assert(std::endian::native == std::endian::little,
              "CameraResult depth and mask bytes are little-endian; add a byte swap");

double Seconds(std::chrono::steady_clock::time_point a, std::chrono::steady_clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

template <typename T>
void SetBytes(const T* data, size_t count, std::string* out) {
  out->assign(reinterpret_cast<const char*>(data), count * sizeof(T));
}

}  // namespace

void RenderCameraFrame(CameraContextPool& pool, const Scene& scene, const RigidTransform& X_WB,
                       const CameraParams& params, uint64_t seed, double t_s,
                       CameraFrameScratch* scratch, v1::CameraResult* result) {
  const RigidTransform X_WC = X_WB * params.X_BC;
  const bool distorted = !params.distortion.IsZero();
  const CameraIntrinsics& k = params.intrinsics;
  if (distorted && (!scratch->plan || !PlanMatches(*scratch->plan, k, params.distortion))) {
    scratch->plan = std::make_unique<DistortionPlan>(MakeDistortionPlan(k, params.distortion));
  }
  const CameraIntrinsics& render_k = distorted ? scratch->plan->render : k;
  const std::shared_ptr<const TiledGeometry> geometry = pool.Geometry(scene);

  CameraDrawStats stats;
  {
    const auto lease = pool.Acquire();
    lease->renderer().Render(geometry, X_WC, params, render_k, CameraDrawOptions{},
                             &scratch->rendered, &stats);
  }
  const auto t0 = std::chrono::steady_clock::now();
  CameraFrameBuffers& r = scratch->rendered;
  const int w = k.width_px, h = k.height_px;
  scratch->rgb.create(h, w, CV_8UC3);
  if (!scratch->rgb.isContinuous()) throw std::runtime_error("camera: image is not continuous");
  std::optional<ExposureSettings> exposure;
  ExposureStats exposure_stats;
  if (params.exposure.enabled) {
    cv::Mat linear(r.height_px, r.width_px, CV_32FC3, r.linear_rgb.data());
    if (distorted) {
      cv::remap(linear, scratch->linear, scratch->plan->map_x, scratch->plan->map_y,
                cv::INTER_LINEAR, cv::BORDER_REPLICATE);
      linear = scratch->linear;
    }
    const std::span<const float> values(linear.ptr<float>(), linear.total() * 3);
    exposure = MeterExposure(values, params.exposure);
    exposure_stats = ExposeFrame(values, params.exposure, *exposure, seed,
                                 std::span<uint8_t>(scratch->rgb.data, scratch->rgb.total() * 3),
                                 &scratch->exposure);
  } else if (cv::Mat rgba(r.height_px, r.width_px, CV_8UC4, r.rgba.data()); distorted) {
    cv::cvtColor(rgba, scratch->distorted, cv::COLOR_RGBA2RGB);
    cv::remap(scratch->distorted, scratch->rgb, scratch->plan->map_x, scratch->plan->map_y,
              cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  } else {
    cv::cvtColor(rgba, scratch->rgb, cv::COLOR_RGBA2RGB);
  }
  ApplySensorNoise(std::span<uint8_t>(scratch->rgb.data, scratch->rgb.total() * 3), 3,
                   params.noise_stddev_dn, params.salt_pepper_fraction, seed);

  result->Clear();
  result->set_t_s(t_s);
  result->set_width_px(static_cast<uint32_t>(w));
  result->set_height_px(static_cast<uint32_t>(h));
  ToProto(X_WC, result->mutable_camera_pose_ned());
  if (exposure) {
    v1::CameraExposureResult* e = result->mutable_exposure();
    e->set_exposure_time_s(exposure->exposure_time_s);
    e->set_gain(exposure->gain);
    e->set_f_number(params.exposure.f_number);
    e->set_clipped_fraction(exposure_stats.clipped_fraction);
    e->set_mean(exposure_stats.mean);
  }
  if (params.want_depth) {
    cv::Mat depth(r.height_px, r.width_px, CV_32F, r.depth_m.data());
    if (distorted) {
      cv::remap(depth, scratch->remap_depth, scratch->plan->map_x, scratch->plan->map_y,
                cv::INTER_NEAREST, cv::BORDER_REPLICATE);
      SetBytes(scratch->remap_depth.ptr<float>(), scratch->remap_depth.total(), result->mutable_depth());
    } else {
      SetBytes(r.depth_m.data(), r.depth_m.size(), result->mutable_depth());
    }
  }
  if (params.want_mask) {
    cv::Mat mask(r.height_px, r.width_px, CV_16U, r.mask.data());
    if (distorted) {
      cv::remap(mask, scratch->remap_mask, scratch->plan->map_x, scratch->plan->map_y,
                cv::INTER_NEAREST, cv::BORDER_REPLICATE);
      SetBytes(scratch->remap_mask.ptr<uint16_t>(), scratch->remap_mask.total(), result->mutable_mask());
    } else {
      SetBytes(r.mask.data(), r.mask.size(), result->mutable_mask());
    }
  }
  const auto t1 = std::chrono::steady_clock::now();

  result->set_encoding(params.encoding);
  if (params.encoding == v1::IMAGE_ENCODING_RAW) {
    SetBytes(scratch->rgb.data, scratch->rgb.total() * 3, result->mutable_image());
  } else {
    cv::cvtColor(scratch->rgb, scratch->distorted, cv::COLOR_RGB2BGR);  // OpenCV writes BGR
    const bool jpeg = params.encoding == v1::IMAGE_ENCODING_JPEG;
    const std::vector<int> flags =
        jpeg ? std::vector<int>{cv::IMWRITE_JPEG_QUALITY, params.jpeg_quality} : std::vector<int>{};
    if (!cv::imencode(jpeg ? ".jpg" : ".png", scratch->distorted, scratch->encoded, flags)) {
      throw std::runtime_error(std::string("camera: OpenCV failed to encode the frame as ") +
                               (jpeg ? "JPEG" : "PNG"));
    }
    SetBytes(scratch->encoded.data(), scratch->encoded.size(), result->mutable_image());
  }
  const auto t2 = std::chrono::steady_clock::now();
  if (params.want_timing) {
    v1::CameraTiming* timing = result->mutable_timing();
    timing->set_render_s(stats.render_s);
    timing->set_readback_s(stats.readback_s);
    timing->set_effects_s(Seconds(t0, t1));
    timing->set_encode_s(Seconds(t1, t2));
    timing->set_triangles_drawn(stats.triangles_drawn);
    timing->set_tiles_drawn(stats.tiles_drawn);
    timing->set_tiles_total(stats.tiles_total);
  }
}

}  // namespace bathyray
