#include "render_server/acoustic/imaging_sonar.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "proto/proto_conversions.h"
#include "render_server/acoustic/echo_energy.h"
#include "render_server/acoustic/range_bins.h"

namespace bathyray {
namespace {

// Unit direction in S at bearing psi and elevation theta (towards S +z).
Eigen::Vector3d ImagingDirection_S(double psi_rad, double theta_rad) {
  const double c = std::cos(theta_rad);
  return Eigen::Vector3d(c * std::cos(psi_rad), c * std::sin(psi_rad), std::sin(theta_rad));
}

// Adds intensity spread evenly over slant ranges [r_lo, r_hi] to one beam's bins, and
// its truth (elevation, object) when asked.
class BeamDeposit {
 public:
  BeamDeposit(ImagingScratch* s, size_t beam_offset, uint32_t bins, double bin_m, bool truth)
      : s_(s), offset_(beam_offset), bins_(bins), bin_m_(bin_m), truth_(truth) {}

  void Add(double r_lo, double r_hi, double intensity, double elevation_rad, uint32_t object_id) {
    if (!(intensity > 0.0)) return;
    const auto first = static_cast<uint32_t>(r_lo / bin_m_);
    const auto last = std::min(static_cast<uint32_t>(r_hi / bin_m_), bins_ - 1);
    if (first >= bins_) return;
    const double span = r_hi - r_lo;
    if (first >= last || !(span > 0.0)) {
      AddToBin(first, intensity, elevation_rad, object_id);
      return;
    }
    for (uint32_t k = first; k <= last; ++k) {
      const double lo = std::max(r_lo, k * bin_m_);
      const double hi = std::min(r_hi, (k + 1) * bin_m_);
      if (hi > lo) AddToBin(k, intensity * (hi - lo) / span, elevation_rad, object_id);
    }
  }

 private:
  void AddToBin(uint32_t k, double intensity, double elevation_rad, uint32_t object_id) {
    const size_t i = offset_ + k;
    s_->intensity[i] += intensity;
    if (!truth_) return;
    s_->elevation_sum[i] += intensity * elevation_rad;
    if (intensity > s_->strongest[i]) {
      s_->strongest[i] = intensity;
      s_->strongest_id[i] = object_id;
    }
  }

  ImagingScratch* s_;
  size_t offset_;
  uint32_t bins_;
  double bin_m_;
  bool truth_;
};

bool InRange(const AcousticHit& hit, double max_range_m) {
  return hit.hit && hit.range_m < max_range_m;
}

}  // namespace

uint32_t ImagingBeamParams::bin_count() const {
  return static_cast<uint32_t>(RangeBinCount(max_range_m, range_resolution_m));
}

uint64_t ImagingBeamParams::rays_per_beam() const {
  return static_cast<uint64_t>(azimuth_rays) * (elevation_rays + 1);
}

uint32_t ElevationRaysOf(uint32_t requested) {
  return requested == 0 ? kDefaultElevationRays : requested;
}

uint32_t AzimuthRaysOf(uint32_t requested) { return requested == 0 ? 1 : requested; }

ImagingBeamParams MakeImagingBeamParams(const v1::BeamPatternSpec& horizontal,
                                        const v1::BeamPatternSpec& vertical,
                                        uint32_t elevation_rays, uint32_t azimuth_rays,
                                        double max_range_m, double range_resolution_m,
                                        double gain_db, const v1::SonarSignalSpec& signal) {
  ImagingBeamParams p;
  p.horizontal = MakeBeamPattern(horizontal);
  p.vertical = MakeBeamPattern(vertical);
  p.horizontal_sampler = BeamSampler(p.horizontal);
  p.vertical_sampler = BeamSampler(p.vertical);
  p.elevation_rays = ElevationRaysOf(elevation_rays);
  p.azimuth_rays = AzimuthRaysOf(azimuth_rays);
  p.max_range_m = max_range_m;
  p.range_resolution_m = range_resolution_m;
  p.gain_db = gain_db;
  p.signal_spec = signal;
  return p;
}

uint64_t AccumulateImagingBeams(const Scene& scene, const RigidTransform& X_WS,
                                std::span<const double> bearings_rad, double tilt_rad,
                                const ImagingBeamParams& params, const SonarSignal& signal,
                                bool truth, SplitMix64* rng, ImagingScratch* s) {
  const Eigen::Matrix3d R_WS = X_WS.linear();
  const Eigen::Vector3d p_WS = X_WS.translation();
  const uint32_t bins = params.bin_count();
  const size_t beams = bearings_rad.size();
  const uint32_t columns = params.azimuth_rays;
  const uint32_t strata = params.elevation_rays;
  const uint32_t per_column = strata + 1;
  const double extent_rad = params.vertical_sampler.extent_rad();
  const double d_el = 2.0 * extent_rad / strata;
  SceneMaterials(scene, &s->materials);

  const size_t total = beams * columns * per_column;
  s->directions_W.resize(total);
  for (size_t b = 0; b < beams; ++b) {
    for (uint32_t a = 0; a < columns; ++a) {
      // One column on the axis; several stratified over the horizontal pattern, jittered.
      const double azimuth =
          columns == 1 ? 0.0 : params.horizontal_sampler.Sample((a + rng->NextUniform()) / columns);
      const double psi = bearings_rad[b] + azimuth;
      const size_t base = (b * columns + a) * per_column;
      for (uint32_t k = 0; k < per_column; ++k) {
        const double theta = tilt_rad - extent_rad + k * d_el;
        s->directions_W[base + k] = (R_WS * ImagingDirection_S(psi, theta)).cast<float>();
      }
    }
  }
  s->hits.resize(total);
  TraceAcousticRays(scene.bvh(), signal, p_WS, s->directions_W, params.max_range_m, &s->rays,
                    s->hits);

  const EchoEnergy energy(signal, s->materials, &s->mu_linear);
  const size_t cells = beams * bins;
  s->intensity.assign(cells, 0.0);
  s->elevation_sum.assign(truth ? cells : 0, 0.0);
  s->strongest.assign(truth ? cells : 0, 0.0);
  s->strongest_id.assign(truth ? cells : 0, 0u);
  const double column_weight_rad = params.horizontal_sampler.integral_rad() / columns;
  const double bin_m = params.range_resolution_m;
  for (size_t b = 0; b < beams; ++b) {
    BeamDeposit deposit(s, b * bins, bins, bin_m, truth);
    for (uint32_t a = 0; a < columns; ++a) {
      const size_t base = (b * columns + a) * per_column;
      for (uint32_t k = 0; k < strata; ++k) {
        const AcousticHit& h0 = s->hits[base + k];
        const AcousticHit& h1 = s->hits[base + k + 1];
        const bool ok0 = InRange(h0, params.max_range_m);
        const bool ok1 = InRange(h1, params.max_range_m);
        if (!ok0 && !ok1) continue;
        const double el_mid = -extent_rad + (k + 0.5) * d_el;
        const double theta = tilt_rad + el_mid;
        const double weight_sr = column_weight_rad * d_el * std::cos(theta) *
                                 params.vertical_sampler.TwoWayGain(el_mid);
        if (ok0 && ok1 && h0.geometry_index == h1.geometry_index) {
          const double r_lo = std::min(h0.range_m, h1.range_m);
          const double r_hi = std::max(h0.range_m, h1.range_m);
          const double sin_g = std::clamp(std::min(h0.sin_grazing, h1.sin_grazing), 1e-3, 1.0);
          const double cot_g = std::sqrt(1.0 - sin_g * sin_g) / sin_g;
          if (r_hi - r_lo <= 2.0 * 0.5 * (r_lo + r_hi) * d_el * cot_g + bin_m) {
            const double intensity =
                energy.Intensity(0.5 * (h0.path_length_m + h1.path_length_m),
                                 0.5 * (h0.sin_grazing + h1.sin_grazing), weight_sr, 1.0,
                                 h0.geometry_index);
            deposit.Add(r_lo, r_hi, intensity, theta, h0.object_id);
            continue;
          }
        }
        // An edge or a miss: each ray that hit takes half the stratum at its own range.
        for (const AcousticHit* h : {&h0, &h1}) {
          if (!InRange(*h, params.max_range_m)) continue;
          const double intensity = energy.Intensity(h->path_length_m, h->sin_grazing,
                                                    0.5 * weight_sr, 1.0, h->geometry_index);
          deposit.Add(h->range_m, h->range_m, intensity, theta, h->object_id);
        }
      }
    }
  }
  return total;
}

void AppendImagingLevels(const SonarSignal& signal, std::span<const double> intensity,
                         const ImagingBeamParams& params, SplitMix64* rng, ImagingScratch* s,
                         google::protobuf::RepeatedField<float>* levels_db) {
  FinishLevels(signal, intensity, params.range_resolution_m, rng, &s->beam_levels_db,
               &s->beam_codes);
  const auto gain = static_cast<float>(params.gain_db);
  for (float level : s->beam_levels_db) levels_db->Add(level + gain);
}

ImagingSonarParams MakeImagingSonarParams(const v1::ImagingSonarSpec& spec) {
  ImagingSonarParams p;
  p.X_BS = ToEigen(spec.mount_body());
  p.beam_count = spec.beam_count();
  p.horizontal_aperture_rad = spec.horizontal_aperture_rad();
  p.beams = MakeImagingBeamParams(spec.horizontal(), spec.vertical(), spec.elevation_rays(),
                                  spec.azimuth_rays(), spec.max_range_m(),
                                  spec.range_resolution_m(), spec.gain_db(), spec.signal());
  p.truth = spec.truth();
  return p;
}

double ImagingBeamBearing(const ImagingSonarParams& params, uint32_t beam) {
  if (params.beam_count == 1) return 0.0;
  return params.horizontal_aperture_rad * (beam / (params.beam_count - 1.0) - 0.5);
}

void RenderImagingSonar(const Scene& scene, const RigidTransform& X_WB,
                        const ImagingSonarParams& params, uint64_t seed, double t_s,
                        ImagingScratch* s, v1::ImagingSonarResult* result) {
  result->Clear();
  result->set_t_s(t_s);
  const RigidTransform X_WS = X_WB * params.X_BS;
  ToProto(X_WS, result->mutable_sensor_pose_ned());
  const SonarSignal signal = MakeSonarSignal(params.beams.signal_spec, X_WS.translation().z());
  SplitMix64 rng(MixSeed(seed, 23));
  for (uint32_t b = 0; b < params.beam_count; ++b) result->add_bearings_rad(ImagingBeamBearing(params, b));
  const std::span<const double> bearings(result->bearings_rad().data(), params.beam_count);
  result->set_rays_traced(
      AccumulateImagingBeams(scene, X_WS, bearings, 0.0, params.beams, signal, params.truth, &rng, s));

  const uint32_t bins = params.beams.bin_count();
  result->set_bin_count(bins);
  result->set_bin_size_m(params.beams.range_resolution_m);
  const size_t cells = static_cast<size_t>(params.beam_count) * bins;
  result->mutable_image_db()->Reserve(static_cast<int>(cells));
  for (uint32_t b = 0; b < params.beam_count; ++b) {
    AppendImagingLevels(signal,
                        std::span<const double>(s->intensity.data() + static_cast<size_t>(b) * bins, bins),
                        params.beams, &rng, s, result->mutable_image_db());
  }
  if (!params.truth) return;
  v1::ImagingSonarTruth* truth = result->mutable_truth();
  truth->mutable_object_id()->Add(s->strongest_id.begin(), s->strongest_id.end());
  truth->mutable_elevation_rad()->Reserve(static_cast<int>(cells));
  for (size_t i = 0; i < cells; ++i) {
    truth->add_elevation_rad(s->intensity[i] > 0.0
                                 ? static_cast<float>(s->elevation_sum[i] / s->intensity[i])
                                 : std::numeric_limits<float>::quiet_NaN());
  }
}

}  // namespace bathyray
