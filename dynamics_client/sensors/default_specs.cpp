#include "dynamics_client/sensors/default_specs.h"

#include "proto/proto_conversions.h"
#include "proto/units.h"

namespace bathyray {
namespace {

// Pitch -90 deg turns a sensor's +x boresight onto body +z (down).
v1::Pose DownLookingMount() {
  return MakePoseProto(Eigen::Vector3d::Zero(), {0.0, -90.0 * kDegToRad, 0.0});
}

}  // namespace

v1::EchoSounderSpec DefaultEchoSounderSpec() {
  v1::EchoSounderSpec spec;
  *spec.mutable_mount_body() = DownLookingMount();
  spec.set_cone_half_angle_rad(3.0 * kDegToRad);
  spec.set_max_range_m(200.0);
  spec.set_range_resolution_m(0.05);
  spec.set_ray_count(1024);
  return spec;
}

v1::SideScanSpec DefaultSideScanSpec() {
  v1::SideScanSpec spec;
  spec.mutable_port()->mutable_position_body_m()->set_y(-0.2);
  spec.mutable_port()->set_depression_angle_rad(15.0 * kDegToRad);
  spec.mutable_starboard()->mutable_position_body_m()->set_y(0.2);
  spec.mutable_starboard()->set_depression_angle_rad(15.0 * kDegToRad);
  spec.set_max_range_m(75.0);
  spec.set_samples_per_channel(2048);
  spec.mutable_along_track()->set_beamwidth_rad(1.0 * kDegToRad);
  spec.mutable_across_track()->set_beamwidth_rad(50.0 * kDegToRad);
  spec.set_rays_per_sample(4);
  v1::SonarSignalSpec* signal = spec.mutable_signal();
  signal->set_frequency_hz(400e3);
  signal->set_source_level_db(210.0);
  signal->set_tvg("40log");
  signal->set_noise_floor_db(50.0);
  signal->set_speckle(true);
  signal->set_quantisation_min_db(80.0);
  signal->set_quantisation_max_db(200.0);
  signal->set_quantisation_bits(8);
  return spec;
}

v1::MultibeamSpec DefaultMultibeamSpec() {
  v1::MultibeamSpec spec;
  *spec.mutable_mount_body() = DownLookingMount();
  spec.set_beam_count(256);
  spec.set_swath_angle_rad(120.0 * kDegToRad);
  spec.set_spacing(v1::MultibeamSpec::equiangular);
  spec.mutable_along_track()->set_beamwidth_rad(1.0 * kDegToRad);
  spec.mutable_across_track()->set_beamwidth_rad(1.0 * kDegToRad);
  spec.set_rays_per_beam(16);
  spec.set_max_range_m(100.0);
  spec.set_range_resolution_m(0.05);
  v1::SonarSignalSpec* signal = spec.mutable_signal();
  signal->set_frequency_hz(300e3);
  signal->set_source_level_db(210.0);
  signal->set_noise_floor_db(50.0);
  signal->set_tvg("off");
  signal->set_quantisation_min_db(40.0);
  signal->set_quantisation_max_db(200.0);
  return spec;
}

namespace {

void ImagingSignal(double frequency_hz, v1::SonarSignalSpec* signal) {
  signal->set_frequency_hz(frequency_hz);
  signal->set_source_level_db(200.0);
  signal->set_noise_floor_db(40.0);
  signal->set_tvg("40log");
  signal->set_speckle(true);
  signal->set_quantisation_min_db(40.0);
  signal->set_quantisation_max_db(160.0);
  signal->set_quantisation_bits(8);
}

}  // namespace

v1::ImagingSonarSpec DefaultFlsSpec() {
  v1::ImagingSonarSpec spec;
  *spec.mutable_mount_body() = MakePoseProto(Eigen::Vector3d::Zero(), {0.0, -20.0 * kDegToRad, 0.0});
  spec.set_beam_count(256);
  spec.set_horizontal_aperture_rad(130.0 * kDegToRad);
  spec.mutable_horizontal()->set_beamwidth_rad(1.0 * kDegToRad);
  spec.mutable_vertical()->set_beamwidth_rad(20.0 * kDegToRad);
  spec.set_elevation_rays(64);
  spec.set_max_range_m(50.0);
  spec.set_range_resolution_m(0.1);
  ImagingSignal(900e3, spec.mutable_signal());
  return spec;
}

v1::ScanningSonarSpec DefaultMsisSpec() {
  v1::ScanningSonarSpec spec;
  *spec.mutable_mount_body() = MakePoseProto(Eigen::Vector3d::Zero(), {0.0, 0.0, 0.0});
  spec.set_step_angle_rad(0.9 * kDegToRad);
  spec.mutable_horizontal()->set_beamwidth_rad(2.0 * kDegToRad);
  spec.mutable_vertical()->set_beamwidth_rad(25.0 * kDegToRad);
  spec.set_elevation_rays(64);
  spec.set_max_range_m(50.0);
  spec.set_range_resolution_m(0.05);
  ImagingSignal(750e3, spec.mutable_signal());
  return spec;
}

v1::ScanningSonarSpec DefaultProfilerSpec() {
  v1::ScanningSonarSpec spec = DefaultMsisSpec();
  spec.mutable_horizontal()->set_beamwidth_rad(1.0 * kDegToRad);
  spec.mutable_vertical()->set_beamwidth_rad(1.0 * kDegToRad);
  spec.set_elevation_rays(16);
  return spec;
}

v1::CameraSpec DefaultCameraSpec() {
  v1::CameraSpec spec;
  // R_BC = Rz(90 deg): optical x = body y (starboard), optical y = -body x, z = body z.
  *spec.mutable_mount_body() = MakePoseProto(Eigen::Vector3d::Zero(), {0.0, 0.0, 90.0 * kDegToRad});
  spec.set_width_px(640);
  spec.set_height_px(480);
  spec.set_horizontal_fov_deg(70.0);
  spec.set_near_m(0.1);
  spec.set_far_m(50.0);
  spec.set_water_type("IB");
  for (double y : {-0.3, 0.3}) {
    v1::CameraLamp* lamp = spec.add_lamps();
    lamp->mutable_position_body_m()->set_y(y);
    lamp->mutable_direction_body()->set_z(1.0);
    lamp->set_cone_half_angle_rad(0.6);
    lamp->set_intensity(20.0);
  }
  // The physical exposure model with auto-exposure (issue 23): frames neither black nor
  // clipped from 1 to 8 m. A spec file giving noise.gain and no exposure turns it off
  // (ResolveCameraSpec), as before. Lamp shadows and seabed detail on.
  spec.mutable_exposure()->set_mode(v1::EXPOSURE_MODE_AUTO);
  spec.set_lamp_shadows(true);
  spec.set_seabed_detail(true);
  spec.set_encoding(v1::IMAGE_ENCODING_PNG);
  return spec;
}

}  // namespace bathyray
