#include "dynamics_client/ui/console_camera.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <vector>

#include "dynamics_client/output/image_codec.h"

namespace bathyray {

CameraPreview MakeCameraPreview(const v1::CameraResult& camera, int max_width_px) {
  Rgb8Image rgb;
  const uint64_t pixels = uint64_t{camera.width_px()} * camera.height_px();
  if (camera.encoding() == v1::IMAGE_ENCODING_RAW) {
    if (camera.image().size() != pixels * 3) return {};
    rgb.width = camera.width_px();
    rgb.height = camera.height_px();
    rgb.rgb.assign(camera.image().begin(), camera.image().end());
  } else {
    try {
      rgb = DecodeToRgb8({reinterpret_cast<const uint8_t*>(camera.image().data()),
                          camera.image().size()},
                         pixels);
    } catch (const std::exception&) {
      return {};  // undecodable, or larger than the camera's spec
    }
  }
  if (rgb.width == 0 || rgb.height == 0) return {};
  if (rgb.width > static_cast<uint32_t>(max_width_px)) {
    // OpenCV's resize with a scale factor: each side rounded half to even.
    const double scale = static_cast<double>(max_width_px) / rgb.width;
    const auto side = [scale](uint32_t n) {
      return static_cast<uint32_t>(std::max(1.0, std::nearbyint(n * scale)));
    };
    rgb = DownscaleArea(rgb, side(rgb.width), side(rgb.height));
  }
  const std::vector<uint8_t> jpeg = EncodeJpeg(rgb, 75);
  CameraPreview preview;
  preview.jpeg.assign(jpeg.begin(), jpeg.end());
  preview.width_px = rgb.width;
  preview.height_px = rgb.height;
  return preview;
}

}  // namespace bathyray
