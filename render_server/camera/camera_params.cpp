#include "render_server/camera/camera_params.h"

#include "proto/proto_conversions.h"
#include "proto/seabed_material.h"
#include "proto/units.h"

namespace bathyray {

CameraParams MakeCameraParams(const v1::CameraSpec& spec) {
  CameraParams p;
  p.X_BC = ToEigen(spec.mount_body());
  const int w = static_cast<int>(spec.width_px()), h = static_cast<int>(spec.height_px());
  if (spec.fx_px() == 0 && spec.fy_px() == 0 && spec.cx_px() == 0 && spec.cy_px() == 0) {
    p.intrinsics = IntrinsicsFromHorizontalFov(w, h, spec.horizontal_fov_deg() * kDegToRad);
  } else {
    p.intrinsics = {w, h, spec.fx_px(), spec.fy_px(), spec.cx_px(), spec.cy_px()};
  }
  p.near_m = spec.near_m();
  p.far_m = spec.far_m();
  p.water = ParseJerlovWater(spec.water_type()).value_or(JerlovWater::kIB);
  p.surface_irradiance = spec.has_surface_irradiance() ? spec.surface_irradiance() : 1.0;
  for (const v1::CameraLamp& lamp : spec.lamps()) {
    CameraLampParams l;
    l.p_BL_B_m = ToEigen(lamp.position_body_m());
    l.axis_B = ToEigen(lamp.direction_body()).normalized();
    l.cone_half_angle_rad = lamp.cone_half_angle_rad();
    l.intensity = lamp.intensity();
    p.lamps.push_back(l);
  }
  const v1::CameraDistortion& d = spec.distortion();
  p.distortion = {d.k1(), d.k2(), d.p1(), d.p2(), d.k3()};
  p.gain = spec.noise().gain() == 0.0 ? 1.0 : spec.noise().gain();
  p.noise_stddev_dn = spec.noise().gaussian_stddev_dn();
  p.salt_pepper_fraction = spec.noise().salt_pepper_fraction();
  p.vignetting = spec.noise().vignetting();
  p.texture_contrast = spec.has_texture_contrast() ? spec.texture_contrast() : 0.3;
  if (spec.has_exposure()) {
    const v1::CameraExposure& e = spec.exposure();
    ExposureParams& x = p.exposure;
    const auto or_default = [](double value, double fallback) { return value == 0.0 ? fallback : value; };
    x.enabled = true;
    x.automatic = e.mode() != v1::EXPOSURE_MODE_MANUAL;
    x.exposure_time_s = e.exposure_time_s();
    x.f_number = or_default(e.f_number(), x.f_number);
    x.gain = or_default(e.gain(), x.gain);
    x.full_well_e = or_default(e.full_well_e(), x.full_well_e);
    x.read_noise_e = e.has_read_noise_e() ? e.read_noise_e() : x.read_noise_e;
    x.gamma = or_default(e.gamma(), x.gamma);
    x.responsivity_e = or_default(e.responsivity_e(), x.responsivity_e);
    x.target_mean = or_default(e.target_mean(), x.target_mean);
    x.max_exposure_time_s = or_default(e.max_exposure_time_s(), x.max_exposure_time_s);
    x.min_exposure_time_s = or_default(e.min_exposure_time_s(), x.min_exposure_time_s);
    x.max_gain = or_default(e.max_gain(), x.max_gain);
    x.clip_fraction = or_default(e.clip_fraction(), x.clip_fraction);
  }
  p.lamp_shadows = spec.lamp_shadows();
  p.seabed_detail = spec.seabed_detail();
  p.shadow_map_px = spec.shadow_map_px() == 0 ? 1024 : static_cast<int>(spec.shadow_map_px());
  p.full_detail = spec.full_detail();
  p.encoding = spec.encoding() == v1::IMAGE_ENCODING_UNSPECIFIED ? v1::IMAGE_ENCODING_PNG
                                                                 : spec.encoding();
  p.jpeg_quality = spec.jpeg_quality() == 0 ? 90 : static_cast<int>(spec.jpeg_quality());
  p.want_depth = spec.want_depth();
  p.want_mask = spec.want_mask();
  p.want_timing = spec.want_timing();
  return p;
}

Eigen::Array3d MaterialAlbedo(std::string_view material) {
  switch (ParseSeabedMaterial(material).value_or(SeabedMaterial::kSand)) {
    case SeabedMaterial::kMud:
      return {0.30, 0.27, 0.22};
    case SeabedMaterial::kSand:
      return {0.60, 0.55, 0.45};
    case SeabedMaterial::kGravel:
      return {0.45, 0.43, 0.40};
    case SeabedMaterial::kRock:
      return {0.35, 0.34, 0.32};
    case SeabedMaterial::kObject:
      return {0.70, 0.70, 0.70};
  }
  return {0.60, 0.55, 0.45};
}

}  // namespace bathyray
