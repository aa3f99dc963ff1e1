// `dynamics_client render`: one frame at one pose, written as JSON (the result message
// in protobuf's JSON mapping with proto field names, e.g. range_m, hit_ned_m); for the
// camera, the image itself (--out FILE.png or .jpg), with the depth (--depth FILE: .png
// 16-bit millimetres or .tiff/.tif float32 metres) and object-id mask (--mask FILE.png,
// 16-bit) when asked for. Imaging sonars: fls writes the result JSON and, with --image,
// the fan PNG; msis and profiler render --pings pings from ping 0 at the pose and write
// one result per line (JSON Lines) and, with --image, the scan PNG.
#pragma once

#include <string>

#include "dynamics_client/transport/render_connection.h"

namespace bathyray {

struct RenderCommandOptions {
  std::string scene_path;
  // echo, sss (side-scan), mbes (multibeam), camera, fls, msis or profiler.
  std::string sensor = "echo";
  // Whether --sensor was given (a --preset alone then sets the kind).
  bool sensor_given = false;
  // A presets/ instrument whose spec is the base (sensor_presets.h); --spec merges over it.
  std::string preset;
  // Imaging sonars: the fan / scan picture (.png), range rings every ring_spacing_m
  // (0: none), and the pings of a scanning head.
  std::string image_path;
  double ring_spacing_m = 0.0;
  uint32_t pings = 1;
  std::string pose;  // "N,E,D,ROLL,PITCH,YAW": metres and degrees
  // Instead of pose, for a georeferenced scene: "LAT,LON,DEPTH,ROLL,PITCH,YAW" (WGS 84
  // degrees, metres below the ellipsoid, degrees from the local north-east-down).
  std::string pose_geo;
  std::string spec_path;
  std::string out_path;
  uint64_t seed = 0;
  // Side-scan: fill the per-sample ground truth.
  bool truth = false;
  // Camera: where to write the depth and mask images (empty: not requested).
  std::string depth_path;
  std::string mask_path;
};

// Parses "N,E,D,ROLL,PITCH,YAW" (degrees) into X_WB; throws std::invalid_argument.
v1::Pose ParsePoseArgument(const std::string& text);

// X_WB of "LAT,LON,DEPTH,ROLL,PITCH,YAW" in the scene info's local tangent frame
// (proto/geodesy.h). Throws std::invalid_argument naming --pose-geo and the value when
// the text is malformed, the scene is not georeferenced, or the point lies outside the
// scene's horizontal bounds.
v1::Pose ParseGeoPoseArgument(const std::string& text, const v1::SceneInfo& info);

// Throws std::invalid_argument for bad input, std::runtime_error for failures.
void RunRenderCommand(const RenderCommandOptions& options, RenderConnection& connection);

}  // namespace bathyray
