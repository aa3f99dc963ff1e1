#include "render_server/acoustic/multibeam.h"

#include <algorithm>
#include <cmath>

#include <optional>

#include "proto/proto_conversions.h"
#include "proto/geodesy.h"
#include "render_server/acoustic/range_bins.h"
#include "render_server/acoustic/echo_energy.h"
#include "render_server/acoustic/fast_trig.h"

namespace bathyray {
namespace {

// Unit direction in S for steering angle psi (in the fan) and along-track angle chi.
Eigen::Vector3d BeamDirection_S(double psi_rad, double chi_rad) {
  const double c = std::cos(chi_rad);
  return Eigen::Vector3d(c * std::cos(psi_rad), c * std::sin(psi_rad), std::sin(chi_rad));
}

// The same for psi = beam + across, from the beam's own sine and cosine (angle
// addition), so that only the small off-axis angles need trigonometry; *cos_chi gets
// cos(chi) for the ray's solid angle.
Eigen::Vector3d BeamDirection_S(double sin_beam, double cos_beam, double across_rad,
                                double chi_rad, double* cos_chi_out) {
  double sin_a, cos_a, sin_chi, cos_chi;
  SinCos(across_rad, &sin_a, &cos_a);
  SinCos(chi_rad, &sin_chi, &cos_chi);
  const double cos_psi = cos_beam * cos_a - sin_beam * sin_a;
  const double sin_psi = sin_beam * cos_a + cos_beam * sin_a;
  *cos_chi_out = cos_chi;
  return Eigen::Vector3d(cos_chi * cos_psi, cos_chi * sin_psi, sin_chi);
}

// Beam b's detection from its traced rays: s->hits holds the rays of the block that
// starts at ray first (the beam's ray j is s->hits[b * m + j - first]).
void BeamDetection(const MultibeamParams& params, const SonarSignal& signal,
                   const EchoEnergy& energy, double weight_sr, uint32_t b, size_t first,
                   MultibeamScratch* s, const std::optional<LocalTangentFrame>& frame,
                   const Eigen::Vector3d& p_WS, const Eigen::Matrix3d& R_WS,
                   const RigidTransform& X_BW, v1::MultibeamBeam* beam) {
  const uint32_t m = params.rays_per_beam;
  const uint32_t bins = params.bin_count();
  const double psi = MultibeamBeamAngle(params, b);
  beam->set_angle_rad(psi);
  double sum_intensity = 0.0, sum_range = 0.0, strongest = 0.0;
  uint32_t hit_count = 0;
  const size_t beam_first = static_cast<size_t>(b) * m;
  const AcousticHit* const hits = s->hits.data() + (beam_first - first);
  const double* const cos_along = s->cos_along.data() + beam_first;
  for (uint32_t j = 0; j < m; ++j) {
    const AcousticHit& hit = hits[j];
    if (!hit.hit || hit.range_m >= params.max_range_m) continue;
    ++hit_count;
    if (j == 0) continue;
    // The beam pattern is in the sampling: unit gain here.
    const double intensity = energy.Intensity(hit.path_length_m, hit.sin_grazing,
                                              weight_sr * cos_along[j], 1.0, hit.geometry_index);
    if (params.water_column) {
      const auto bin = static_cast<uint32_t>(hit.range_m / params.range_resolution_m);
      if (bin < bins) s->intensity[static_cast<size_t>(b) * bins + bin] += intensity;
    }
    sum_intensity += intensity;
    sum_range += intensity * hit.range_m;
    if (intensity > strongest) {
      strongest = intensity;
      beam->set_object_id(hit.object_id);
    }
  }
  const AcousticHit& axis = hits[0];
  const bool axis_ok = axis.hit && axis.range_m < params.max_range_m;
  if (!axis_ok && !(sum_intensity > 0.0)) {
    beam->set_valid(false);
    beam->set_quality(0);
    return;
  }
  const double range_m = axis_ok ? axis.range_m : sum_range / sum_intensity;
  const Eigen::Vector3d point_W =
      axis_ok ? axis.point_W : p_WS + range_m * (R_WS * BeamDirection_S(psi, 0.0));
  beam->set_range_m(range_m);
  beam->set_two_way_travel_time_s(2.0 * range_m / signal.sound_speed_mps);
  SetNedArray(point_W, beam->mutable_point_ned_m());
  if (frame) SetGeoPosition(*frame, point_W, beam->mutable_point_geo());
  SetNedArray(X_BW * point_W, beam->mutable_point_body_m());
  beam->set_intensity_db(static_cast<float>(IntensityToDb(sum_intensity)));
  beam->set_valid(true);
  beam->set_quality(hit_count == m ? 3 : (2 * hit_count >= m ? 2 : 1));
}

}  // namespace

uint32_t MultibeamParams::bin_count() const {
  return static_cast<uint32_t>(RangeBinCount(max_range_m, range_resolution_m));
}

std::optional<bool> IsEquidistantSpacing(v1::MultibeamSpec::Spacing spacing) {
  switch (spacing) {
    case v1::MultibeamSpec::equiangular:
      return false;
    case v1::MultibeamSpec::equidistant:
      return true;
    default:
      return std::nullopt;
  }
}

MultibeamParams MakeMultibeamParams(const v1::MultibeamSpec& spec) {
  MultibeamParams p;
  p.X_BS = ToEigen(spec.mount_body());
  p.beam_count = spec.beam_count();
  p.swath_angle_rad = spec.swath_angle_rad();
  p.equidistant = IsEquidistantSpacing(spec.spacing()).value_or(false);
  p.along_track = MakeBeamPattern(spec.along_track());
  p.across_track = MakeBeamPattern(spec.across_track());
  p.along_track_sampler = BeamSampler(p.along_track);
  p.across_track_sampler = BeamSampler(p.across_track);
  p.rays_per_beam = spec.rays_per_beam() == 0 ? kDefaultRaysPerBeam : spec.rays_per_beam();
  p.max_range_m = spec.max_range_m();
  p.range_resolution_m = spec.range_resolution_m();
  p.signal_spec = spec.signal();
  p.water_column = spec.water_column();
  return p;
}

double MultibeamBeamAngle(const MultibeamParams& params, uint32_t beam) {
  if (params.beam_count == 1) return 0.0;
  const double u = -1.0 + 2.0 * beam / (params.beam_count - 1.0);
  const double half = 0.5 * params.swath_angle_rad;
  // Equidistant: equal steps of tan(psi), i.e. of across-track distance on a flat seabed.
  return params.equidistant ? std::atan(u * std::tan(half)) : u * half;
}

void RenderMultibeam(const Scene& scene, const RigidTransform& X_WB, const MultibeamParams& params,
                     uint64_t seed, double t_s, MultibeamScratch* s, v1::MultibeamResult* result) {
  result->Clear();
  result->set_t_s(t_s);
  const RigidTransform X_WS = X_WB * params.X_BS;
  ToProto(X_WS, result->mutable_sensor_pose_ned());
  const Eigen::Matrix3d R_WS = X_WS.linear();
  const Eigen::Vector3d p_WS = X_WS.translation();
  const uint32_t bins = params.bin_count();
  const uint32_t beams = params.beam_count;
  const uint32_t m = params.rays_per_beam;
  const SonarSignal signal = MakeSonarSignal(params.signal_spec, p_WS.z());
  SceneMaterials(scene, &s->materials);
  SplitMix64 rng(MixSeed(seed, 21));
  // One PROJ pipeline per frame for the detections' geographic positions.
  const std::optional<LocalTangentFrame> frame =
      scene.georeferenced() ? std::optional<LocalTangentFrame>(scene.info().geo_origin()) : std::nullopt;

  // Rays 1..m-1 share the beam's pattern integral; ray 0 (the axis) only detects.
  const double weight_sr = params.along_track_sampler.integral_rad() *
                           params.across_track_sampler.integral_rad() / (m - 1);
  const size_t total = static_cast<size_t>(beams) * m;
  s->directions_W.resize(total);
  s->cos_along.resize(total);
  const EchoEnergy energy(signal, s->materials, &s->mu_linear);
  // The beam x range grid only when the water column is asked for (it is large).
  s->intensity.assign(params.water_column ? static_cast<size_t>(beams) * bins : 0, 0.0);
  const RigidTransform X_BW = X_WB.inverse();
  // Whole beams in blocks of about kRaysPerTraceBlock rays, generated, traced and summed
  // while their rays are in cache; the draws keep the order of one pass over all rays.
  const uint32_t beams_per_block = std::max<uint32_t>(1, static_cast<uint32_t>(kRaysPerTraceBlock / m));
  s->hits.resize(std::min(total, static_cast<size_t>(beams_per_block) * m));
  for (uint32_t b0 = 0; b0 < beams; b0 += beams_per_block) {
    const uint32_t b1 = std::min(beams, b0 + beams_per_block);
    for (uint32_t b = b0; b < b1; ++b) {
      const double psi = MultibeamBeamAngle(params, b);
      const double sin_beam = std::sin(psi), cos_beam = std::cos(psi);
      // Ray 0 on the axis; the others stratified across the beam, jittered.
      const size_t i0 = static_cast<size_t>(b) * m;
      s->directions_W[i0] =
          (R_WS * BeamDirection_S(sin_beam, cos_beam, 0.0, 0.0, &s->cos_along[i0])).cast<float>();
      for (uint32_t j = 1; j < m; ++j) {
        const double across =
            params.across_track_sampler.Sample(((j - 1) + rng.NextUniform()) / (m - 1));
        const double along = params.along_track_sampler.Sample(rng.NextUniform());
        s->directions_W[i0 + j] =
            (R_WS * BeamDirection_S(sin_beam, cos_beam, across, along, &s->cos_along[i0 + j]))
                .cast<float>();
      }
    }
    const size_t first = static_cast<size_t>(b0) * m;
    const size_t count = static_cast<size_t>(b1 - b0) * m;
    TraceAcousticRays(scene.bvh(), signal, p_WS,
                      std::span<const Eigen::Vector3f>(s->directions_W).subspan(first, count),
                      params.max_range_m, &s->rays, std::span<AcousticHit>(s->hits).first(count));
    for (uint32_t b = b0; b < b1; ++b) {
      BeamDetection(params, signal, energy, weight_sr, b, first, s, frame, p_WS, R_WS, X_BW,
                    result->add_beams());
    }
  }
  result->set_rays_traced(total);

  result->set_bin_count(bins);
  result->set_bin_size_m(params.range_resolution_m);
  if (params.water_column) {
    result->mutable_water_column_db()->Reserve(static_cast<int>(beams * bins));
    for (uint32_t b = 0; b < beams; ++b) {
      FinishLevels(signal,
                   std::span<const double>(s->intensity.data() + static_cast<size_t>(b) * bins, bins),
                   params.range_resolution_m, &rng, &s->beam_levels_db, &s->beam_codes);
      result->mutable_water_column_db()->Add(s->beam_levels_db.begin(), s->beam_levels_db.end());
    }
  }
}

}  // namespace bathyray
