#include "render_server/acoustic/echo_sounder.h"

#include <algorithm>
#include <cmath>

#include "proto/proto_conversions.h"
#include "proto/geodesy.h"
#include "render_server/acoustic/range_bins.h"
#include "render_server/acoustic/render_stop.h"
#include "render_server/acoustic/cone_rays.h"
#include "proto/random.h"

namespace bathyray {

uint32_t EchoSounderParams::bin_count() const {
  return static_cast<uint32_t>(RangeBinCount(max_range_m, range_resolution_m));
}

EchoSounderParams MakeEchoSounderParams(const v1::EchoSounderSpec& spec) {
  EchoSounderParams params;
  params.X_BS = ToEigen(spec.mount_body());
  params.cone_half_angle_rad = spec.cone_half_angle_rad();
  params.max_range_m = spec.max_range_m();
  params.range_resolution_m = spec.range_resolution_m();
  params.ray_count = spec.ray_count() == 0 ? kDefaultEchoRayCount : spec.ray_count();
  params.range_noise_stddev_m = spec.range_noise_stddev_m();
  params.sound_speed_mps =
      spec.sound_speed_mps() == 0.0 ? kDefaultSoundSpeedMps : spec.sound_speed_mps();
  return params;
}

void RenderEchoSounder(const Scene& scene, const RigidTransform& X_WB,
                       const EchoSounderParams& params, uint64_t seed, double t_s,
                       EchoSounderScratch* scratch, v1::EchoSounderResult* result) {
  const RigidTransform X_WS = X_WB * params.X_BS;
  const Eigen::Matrix3f R_WS = X_WS.linear().cast<float>();
  const Eigen::Vector3f p_WS_W = X_WS.translation().cast<float>();
  const uint32_t bins = params.bin_count();
  const float max_range_m = static_cast<float>(params.max_range_m);

  GenerateConeRays(params.cone_half_angle_rad, params.ray_count, MixSeed(seed, 1),
                   &scratch->directions_S);
  scratch->energy.assign(bins, 0.0);

  // The whole cone in 16-wide packets.
  scratch->directions_W.resize(scratch->directions_S.size());
  for (size_t i = 0; i < scratch->directions_S.size(); ++i) {
    scratch->directions_W[i] = R_WS * scratch->directions_S[i];
  }
  scratch->hits.resize(scratch->directions_W.size());
  const std::span<const Eigen::Vector3f> directions(scratch->directions_W);
  const std::span<RayHit> hits(scratch->hits);
  for (size_t base = 0; base < directions.size(); base += kRaysPerStopCheck) {
    CheckRenderStop();
    const size_t count = std::min(kRaysPerStopCheck, directions.size() - base);
    scene.bvh().IntersectFan(p_WS_W, directions.subspan(base, count), max_range_m,
                             hits.subspan(base, count));
  }

  RayHit first;
  Eigen::Vector3f first_direction_W = Eigen::Vector3f::Zero();
  uint32_t rays_hit = 0;
  // The bins the rays reached are [bin_lo, bin_hi); every other bin stays 0.
  uint32_t bin_lo = bins, bin_hi = 0;
  for (size_t i = 0; i < scratch->hits.size(); ++i) {
    const RayHit& hit = scratch->hits[i];
    if (!hit.hit()) continue;
    ++rays_hit;
    const Eigen::Vector3f& direction_W = scratch->directions_W[i];
    if (hit.distance_m < first.distance_m) {
      first = hit;
      first_direction_W = direction_W;
    }
    const double range_m = hit.distance_m;
    const double cos_incidence = std::abs(static_cast<double>(hit.normal_W.dot(direction_W)));
    const auto bin = static_cast<uint32_t>(range_m / params.range_resolution_m);
    if (bin < bins && range_m > 0.0) {
      scratch->energy[bin] += cos_incidence / (range_m * range_m);
      bin_lo = std::min(bin_lo, bin);
      bin_hi = std::max(bin_hi, bin + 1);
    }
  }

  result->Clear();
  result->set_t_s(t_s);
  result->set_bin_size_m(params.range_resolution_m);
  result->set_rays_traced(params.ray_count);
  result->set_rays_hit(rays_hit);
  ToProto(X_WS, result->mutable_sensor_pose_ned());

  const double* const energy = scratch->energy.data();
  // std::max_element's scan over all bins, visiting only the reached ones.
  double peak = 0.0;
  if (bins > 0) {
    peak = bin_lo > 0 ? 0.0 : energy[0];
    for (uint32_t k = std::max(bin_lo, 1u); k < bin_hi; ++k) {
      if (peak < energy[k]) peak = energy[k];
    }
  }
  result->mutable_envelope()->Resize(static_cast<int>(bins), 0.0f);
  if (peak > 0.0) {
    float* const envelope = result->mutable_envelope()->mutable_data();
    for (uint32_t k = bin_lo; k < bin_hi; ++k) envelope[k] = static_cast<float>(energy[k] / peak);
  }

  if (!first.hit()) {
    result->set_has_return(false);
    result->set_range_m(params.max_range_m);
    result->set_two_way_travel_time_s(2.0 * params.max_range_m / params.sound_speed_mps);
    return;
  }
  double range_m = first.distance_m;
  if (params.range_noise_stddev_m > 0.0) {
    SplitMix64 noise(MixSeed(seed, 2));
    range_m = std::max(0.0, range_m + params.range_noise_stddev_m * noise.NextGaussian());
  }
  const Eigen::Vector3d p_hit_W =
      X_WS.translation() + static_cast<double>(first.distance_m) * first_direction_W.cast<double>();
  SetNedArray(p_hit_W, result->mutable_hit_ned_m());
  if (scene.georeferenced()) {
    SetGeoPosition(LocalTangentFrame(scene.info().geo_origin()), p_hit_W, result->mutable_hit_geo());
  }
  result->set_has_return(true);
  result->set_range_m(range_m);
  result->set_two_way_travel_time_s(2.0 * range_m / params.sound_speed_mps);
  result->set_object_id(first.object_id);
}

}  // namespace bathyray
