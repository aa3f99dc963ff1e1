// The camera's configuration in render units, made from a validated v1::CameraSpec.
// Plain data; MakeCameraParams assumes ValidateCameraRequest (request_validation.h)
// accepted the spec.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "bathyray/v1/camera.pb.h"
#include "proto/frames.h"
#include "render_server/camera/camera_projection.h"
#include "render_server/camera/jerlov_water.h"

namespace bathyray {

// At most this many lamps per camera (uniform arrays of the water shader).
inline constexpr int kMaxCameraLamps = 8;

struct CameraLampParams {
  Eigen::Vector3d p_BL_B_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis_B = Eigen::Vector3d::UnitZ();  // unit
  double cone_half_angle_rad = 0.5;
  double intensity = 1.0;
};

struct DistortionCoefficients {
  double k1 = 0.0, k2 = 0.0, p1 = 0.0, p2 = 0.0, k3 = 0.0;
  bool IsZero() const { return k1 == 0 && k2 == 0 && p1 == 0 && p2 == 0 && k3 == 0; }
};

// CameraSpec.exposure with its defaults filled in (see camera.proto).
struct ExposureParams {
  bool enabled = false;  // false: the linear DN = 255 gain pi L of CameraNoise.gain
  bool automatic = true;
  double exposure_time_s = 0.005;
  double f_number = 2.8;
  double gain = 1.0;
  double full_well_e = 10000.0;
  double read_noise_e = 3.0;
  double gamma = 2.2;
  double responsivity_e = 2e7;
  double target_mean = 0.4;
  double max_exposure_time_s = 0.02;
  double min_exposure_time_s = 1e-5;
  double max_gain = 64.0;
  double clip_fraction = 0.003;
};

struct CameraParams {
  RigidTransform X_BC = RigidTransform::Identity();
  CameraIntrinsics intrinsics;
  double near_m = 0.1;
  double far_m = 100.0;
  JerlovWater water = JerlovWater::kIB;
  double surface_irradiance = 1.0;
  std::vector<CameraLampParams> lamps;
  DistortionCoefficients distortion;
  double gain = 1.0;
  double noise_stddev_dn = 0.0;
  double salt_pepper_fraction = 0.0;
  bool vignetting = false;
  double texture_contrast = 0.3;
  ExposureParams exposure;
  bool lamp_shadows = false;
  bool seabed_detail = false;
  int shadow_map_px = 1024;
  bool full_detail = false;
  v1::ImageEncoding encoding = v1::IMAGE_ENCODING_PNG;
  int jpeg_quality = 90;
  bool want_depth = false;
  bool want_mask = false;
  bool want_timing = false;
};

CameraParams MakeCameraParams(const v1::CameraSpec& spec);

// Seabed and object albedo (R, G, B) by material name (seabed_material.h names; unknown
// names are sand): mud (0.30, 0.27, 0.22), sand (0.60, 0.55, 0.45), gravel
// (0.45, 0.43, 0.40), rock (0.35, 0.34, 0.32), object (0.70, 0.70, 0.70).
Eigen::Array3d MaterialAlbedo(std::string_view material);

}  // namespace bathyray
