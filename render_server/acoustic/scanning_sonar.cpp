#include "render_server/acoustic/scanning_sonar.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "proto/proto_conversions.h"

namespace bathyray {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

double WrapAngle(double angle_rad) {
  double a = std::remainder(angle_rad, kTwoPi);
  if (a <= -std::numbers::pi) a += kTwoPi;
  return a;
}

}  // namespace

ScanningSonarParams MakeScanningSonarParams(const v1::ScanningSonarSpec& spec) {
  ScanningSonarParams p;
  p.X_BS = ToEigen(spec.mount_body());
  p.step_angle_rad = spec.step_angle_rad();
  p.sector_start_rad = spec.sector_start_rad();
  p.sector_width_rad = spec.sector_width_rad() >= kTwoPi ? 0.0 : spec.sector_width_rad();
  p.beam_tilt_rad = spec.beam_tilt_rad();
  p.detection_snr_db = spec.detection_snr_db() == 0.0 ? kDefaultDetectionSnrDb : spec.detection_snr_db();
  p.beam = MakeImagingBeamParams(spec.horizontal(), spec.vertical(), spec.elevation_rays(),
                                 spec.azimuth_rays(), spec.max_range_m(), spec.range_resolution_m(),
                                 spec.gain_db(), spec.signal());
  return p;
}

double ScanningHeadAngle(const ScanningSonarParams& params, uint64_t ping) {
  if (params.sector_width_rad <= 0.0) {
    // Whole turns first, so that a large ping index loses no precision.
    const double steps_per_turn = kTwoPi / params.step_angle_rad;
    const double within = std::fmod(static_cast<double>(ping), steps_per_turn);
    return WrapAngle(params.sector_start_rad + within * params.step_angle_rad);
  }
  const auto n = std::max<uint64_t>(
      1, static_cast<uint64_t>(std::floor(params.sector_width_rad / params.step_angle_rad + 1e-9)));
  const uint64_t j = ping % (2 * n);
  const uint64_t position = j <= n ? j : 2 * n - j;
  return WrapAngle(params.sector_start_rad + static_cast<double>(position) * params.step_angle_rad);
}

void RenderScanningSonar(const Scene& scene, const RigidTransform& X_WB,
                         const ScanningSonarParams& params, uint64_t ping, uint64_t seed,
                         double t_s, ImagingScratch* s, v1::ScanningSonarResult* result) {
  result->Clear();
  result->set_t_s(t_s);
  result->set_ping_index(ping);
  const double head_rad = ScanningHeadAngle(params, ping);
  result->set_head_angle_rad(head_rad);
  RigidTransform X_SH = RigidTransform::Identity();
  X_SH.linear() = Eigen::AngleAxisd(head_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const RigidTransform X_WH = X_WB * params.X_BS * X_SH;
  ToProto(X_WH, result->mutable_sensor_pose_ned());
  const SonarSignal signal = MakeSonarSignal(params.beam.signal_spec, X_WH.translation().z());
  // The ping too, so that pings of one seed (render --pings) differ in speckle and noise.
  SplitMix64 rng(MixSeed(MixSeed(seed, 25), ping));
  const double bearing = 0.0;
  result->set_rays_traced(AccumulateImagingBeams(scene, X_WH, std::span<const double>(&bearing, 1),
                                                 params.beam_tilt_rad, params.beam, signal,
                                                 /*truth=*/false, &rng, s));
  const uint32_t bins = params.beam.bin_count();
  result->set_bin_count(bins);
  result->set_bin_size_m(params.beam.range_resolution_m);
  const std::span<const double> intensity(s->intensity.data(), bins);
  const double threshold = DbToIntensity(signal.noise_floor_db + params.detection_snr_db);
  for (uint32_t k = 0; k < bins; ++k) {
    if (!(intensity[k] >= threshold)) continue;
    const double range_m = (k + 0.5) * params.beam.range_resolution_m;
    const double c = std::cos(params.beam_tilt_rad);
    const Eigen::Vector3d axis_S(c, 0.0, std::sin(params.beam_tilt_rad));
    const Eigen::Vector3d point_W = X_WH * (range_m * axis_S);
    result->set_detected(true);
    result->set_first_return_range_m(range_m);
    SetNedArray(point_W, result->mutable_first_return_ned_m());
    break;
  }
  result->mutable_echo_db()->Reserve(static_cast<int>(bins));
  AppendImagingLevels(signal, intensity, params.beam, &rng, s, result->mutable_echo_db());
}

}  // namespace bathyray
