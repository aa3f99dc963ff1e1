// Writing one camera's frames of a run as they arrive:
//   BASE/000000.png (or .jpg, .rgb for raw RGB8 per the spec's encoding), frame numbers
//   counting every frame added (failed ones too);
//   BASE/000000_depth.tiff (float32 metres along the optical axis, 0 = nothing) and
//   BASE/000000_mask.png (16-bit object ids, 0 = seabed, 65535 = open water) when the
//   spec asks for them;
//   BASE.csv with kCameraCsvHeader: frame number, t_s, status code, the camera pose X_WC
//   in NED (position metres, quaternion w x y z) and the image file name (empty for a
//   failed frame).
// Not thread safe; one writer per camera.
#pragma once

#include <cstdint>
#include <fstream>
#include <string>

#include "bathyray/v1/render_service.pb.h"
#include "bathyray/v1/sensors.pb.h"
#include "dynamics_client/output/sensor_log.h"

namespace bathyray {

inline constexpr const char* kCameraCsvHeader = "frame,t_s,status,x_m,y_m,z_m,qw,qx,qy,qz,file";

class CameraLog {
 public:
  // base_path: the folder and sensor name, without extension. Throws
  // std::invalid_argument when config is not a camera, std::runtime_error when the
  // folder or the CSV cannot be created.
  CameraLog(const v1::SensorConfig& config, const std::string& base_path);

  // One frame, in time order. Throws std::runtime_error when a file cannot be written.
  void Add(const v1::RenderResult& result);

  // Closes the CSV and returns the summary (returns = frames rendered).
  SensorSummary Finish();

 private:
  std::string name_;
  std::string base_path_;
  std::ofstream csv_;
  uint64_t frames_ = 0;
  uint64_t rendered_ = 0;
  uint64_t failed_ = 0;
};

// Writers shared with `dynamics_client render`. Throw std::runtime_error naming the
// path when the data do not match the size or the file cannot be written.
// depth: float32 metres, width x height, rows top-down. .png: 16-bit millimetres
// (clamped to 65535, 0 stays 0); .tif / .tiff: float32.
void WriteDepthImage(const std::string& depth_bytes, uint32_t width, uint32_t height,
                     const std::string& path);
// mask: uint16 ids, as a 16-bit PNG.
void WriteMaskImage(const std::string& mask_bytes, uint32_t width, uint32_t height,
                    const std::string& path);
// The encoded image bytes as they are (PNG, JPEG) or raw RGB8.
void WriteImageBytes(const std::string& bytes, const std::string& path);
// "png", "jpg" or "rgb" for an encoding.
std::string ImageExtension(v1::ImageEncoding encoding);

}  // namespace bathyray
