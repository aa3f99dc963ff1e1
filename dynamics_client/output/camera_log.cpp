#include "dynamics_client/output/camera_log.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <vector>

#include "dynamics_client/output/image_codec.h"

namespace bathyray {
namespace {

std::string Lower(std::string s) {
  for (char& ch : s) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  return s;
}

void CheckSize(const std::string& bytes, size_t per_pixel, uint32_t width, uint32_t height,
               const std::string& path) {
  const size_t expected = static_cast<size_t>(width) * height * per_pixel;
  if (bytes.size() != expected) {
    throw std::runtime_error(path + ": the result holds " + std::to_string(bytes.size()) +
                             " bytes, expected " + std::to_string(expected) + " for " +
                             std::to_string(width) + " x " + std::to_string(height));
  }
}

// Shortest text that reads back to the same double.
std::string Number(double v) {
  char buf[32];
  for (int precision = 1; precision <= 17; ++precision) {
    std::snprintf(buf, sizeof buf, "%.*g", precision, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}

}  // namespace

std::string ImageExtension(v1::ImageEncoding encoding) {
  switch (encoding) {
    case v1::IMAGE_ENCODING_JPEG:
      return "jpg";
    case v1::IMAGE_ENCODING_RAW:
      return "rgb";
    default:
      return "png";
  }
}

void WriteDepthImage(const std::string& depth_bytes, uint32_t width, uint32_t height,
                     const std::string& path) {
  CheckSize(depth_bytes, sizeof(float), width, height, path);
  std::vector<float> metres(static_cast<size_t>(width) * height);
  std::memcpy(metres.data(), depth_bytes.data(), depth_bytes.size());
  const std::string ext = Lower(std::filesystem::path(path).extension().string());
  if (ext == ".tif" || ext == ".tiff") {
    WriteFloat32Tiff(path, metres, width, height);
  } else if (ext == ".png") {
    std::vector<uint16_t> mm(metres.size());
    for (size_t i = 0; i < metres.size(); ++i) {
      const double value = std::round(1000.0 * metres[i]);
      mm[i] = static_cast<uint16_t>(std::clamp(value, 0.0, 65535.0));
    }
    WritePngFile(path, {mm.data(), width, height, PixelFormat::kGray16});
  } else {
    throw std::invalid_argument("--depth " + path +
                                ": the extension must be .png (16-bit mm) or .tiff/.tif (float32 m)");
  }
}

void WriteMaskImage(const std::string& mask_bytes, uint32_t width, uint32_t height,
                    const std::string& path) {
  CheckSize(mask_bytes, sizeof(uint16_t), width, height, path);
  std::vector<uint16_t> mask(static_cast<size_t>(width) * height);
  std::memcpy(mask.data(), mask_bytes.data(), mask_bytes.size());
  WritePngFile(path, {mask.data(), width, height, PixelFormat::kGray16});
}

void WriteImageBytes(const std::string& bytes, const std::string& path) {
  std::ofstream out(path, std::ios::binary);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) throw std::runtime_error(path + ": cannot write");
}

CameraLog::CameraLog(const v1::SensorConfig& config, const std::string& base_path)
    : name_(config.name()), base_path_(base_path) {
  if (config.spec_case() != v1::SensorConfig::kCamera) {
    throw std::invalid_argument("sensor '" + config.name() + "' is not a camera");
  }
  std::error_code error;
  std::filesystem::create_directories(base_path, error);
  if (error) throw std::runtime_error(base_path + ": cannot create folder: " + error.message());
  csv_.open(base_path + ".csv");
  if (!csv_) throw std::runtime_error(base_path + ".csv: cannot write");
  csv_ << kCameraCsvHeader << "\n";
}

void CameraLog::Add(const v1::RenderResult& result) {
  char stem[32];
  std::snprintf(stem, sizeof stem, "%06llu", static_cast<unsigned long long>(frames_));
  ++frames_;
  const v1::CameraResult& frame = result.camera();
  std::string file;
  if (result.status_code() == 0 && result.has_camera()) {
    ++rendered_;
    file = std::string(stem) + "." + ImageExtension(frame.encoding());
    const std::string dir = base_path_ + "/";
    WriteImageBytes(frame.image(), dir + file);
    if (!frame.depth().empty()) {
      WriteDepthImage(frame.depth(), frame.width_px(), frame.height_px(),
                      dir + stem + "_depth.tiff");
    }
    if (!frame.mask().empty()) {
      WriteMaskImage(frame.mask(), frame.width_px(), frame.height_px(), dir + stem + "_mask.png");
    }
  } else {
    ++failed_;
  }
  const v1::Pose& pose = frame.camera_pose_ned();
  csv_ << stem << "," << Number(frame.t_s()) << "," << result.status_code() << ","
       << Number(pose.position_m().x()) << "," << Number(pose.position_m().y()) << ","
       << Number(pose.position_m().z()) << "," << Number(pose.orientation().w()) << ","
       << Number(pose.orientation().x()) << "," << Number(pose.orientation().y()) << ","
       << Number(pose.orientation().z()) << "," << file << "\n";
  if (!csv_) throw std::runtime_error(base_path_ + ".csv: cannot write");
}

SensorSummary CameraLog::Finish() {
  csv_.close();
  if (csv_.fail()) throw std::runtime_error(base_path_ + ".csv: cannot write");
  SensorSummary summary;
  summary.name = name_;
  summary.kind = "camera";
  summary.frames = frames_;
  summary.returns = rendered_;
  summary.failed = failed_;
  return summary;
}

}  // namespace bathyray
