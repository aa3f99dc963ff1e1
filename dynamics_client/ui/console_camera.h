// A camera frame as the console shows it: decoded (raw RGB or an encoded image no larger
// than the camera's spec), downscaled by area to at most max_width_px like OpenCV's
// resize with a scale factor, and JPEG-encoded at quality 75.
//
// Thread safety: a pure function; ConsoleModel calls it without its mutex.
#pragma once

#include <cstdint>
#include <string>

#include "bathyray/v1/render_service.pb.h"

namespace bathyray {

struct CameraPreview {
  std::string jpeg;  // empty when the frame is undecodable or empty
  uint32_t width_px = 0, height_px = 0;
};

CameraPreview MakeCameraPreview(const v1::CameraResult& camera, int max_width_px);

}  // namespace bathyray
