#include "render_server/acoustic/side_scan.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "proto/proto_conversions.h"
#include "render_server/acoustic/echo_energy.h"
#include "render_server/acoustic/fast_trig.h"

namespace bathyray {
namespace {

constexpr double kHalfPi = std::numbers::pi / 2;
// Shallowest depression traced: rays closer to the horizon are left out.
constexpr double kMinDepressionRad = -0.5;

// Acoustic axis of a channel in the body frame at depression phi and along-track
// angle chi: abeam on its side, phi below the horizontal.
Eigen::Vector3d ChannelDirection_B(double side, double sin_phi, double cos_phi, double chi_rad) {
  double sin_chi, cos_chi;
  SinCos(chi_rad, &sin_chi, &cos_chi);
  return Eigen::Vector3d(sin_chi, side * cos_chi * cos_phi, cos_chi * sin_phi);
}

RigidTransform ChannelPose_B(const SideScanChannelParams& channel) {
  // Transducer frame: x the acoustic axis, y along track (body x), z = x cross y.
  const Eigen::Vector3d x = ChannelDirection_B(channel.side, std::sin(channel.depression_angle_rad),
                                               std::cos(channel.depression_angle_rad), 0.0);
  const Eigen::Vector3d y = Eigen::Vector3d::UnitX();
  Eigen::Matrix3d R;
  R.col(0) = x;
  R.col(1) = y;
  R.col(2) = x.cross(y);
  RigidTransform X = RigidTransform::Identity();
  X.linear() = R;
  X.translation() = channel.p_BT_B_m;
  return X;
}

// Shallow-part rays whose angles lie within this of an anchor take their sine and cosine
// by angle addition from the anchor's (fast_trig.h's polynomial for the difference).
constexpr double kAnchorSpanRad = 0.05;

// Fills the channel's rays: directions in W, their solid angles and off-axis angles.
// The arrays are sized once for the ping and filled by index (no reallocation per ray).
void GenerateChannelRays(const SideScanParams& params, const SideScanChannelParams& channel,
                         const Eigen::Matrix3d& R_WB, double altitude_m, SplitMix64* rng,
                         SideScanScratch* s) {
  s->directions_W.clear();
  s->weight_sr.clear();
  s->off_axis_across_rad.clear();
  const double bin_m = params.max_range_m / params.samples;
  const double across_extent = RayExtentRad(params.across_track);
  const double phi_hi = std::min(kHalfPi, channel.depression_angle_rad + across_extent);
  const double phi_lo = std::max(kMinDepressionRad, channel.depression_angle_rad - across_extent);
  if (!(phi_hi > phi_lo)) return;
  const double h = std::clamp(altitude_m, 1e-3, params.max_range_m);

  // Ray counts of the two parts first, so that the arrays are sized once.
  const double phi_far = std::max(phi_lo, std::asin(std::min(1.0, h / params.max_range_m)));
  uint32_t n_steep = 0;
  double r_near = 0.0, dr = 0.0, dphi_far = 0.0;
  if (phi_hi > phi_far) {
    r_near = h / std::sin(phi_hi);
    const double r_far = h / std::sin(phi_far);
    n_steep = static_cast<uint32_t>(
        std::ceil(params.rays_per_sample * std::max(1.0, (r_far - r_near) / bin_m)));
    dr = (r_far - r_near) / n_steep;
    dphi_far = h / (r_far * std::sqrt(r_far * r_far - h * h)) * dr;
  }
  uint32_t n_shallow = 0;
  double dphi_shallow = 0.0;
  if (phi_far > phi_lo) {
    if (!(dphi_far > 0.0)) dphi_far = (phi_far - phi_lo) / (params.rays_per_sample * params.samples);
    n_shallow = static_cast<uint32_t>(std::min<double>(
        std::ceil((phi_far - phi_lo) / dphi_far), 1.0 * params.rays_per_sample * params.samples));
    dphi_shallow = (phi_far - phi_lo) / n_shallow;
  }
  const size_t total = static_cast<size_t>(n_steep) + n_shallow;
  s->directions_W.resize(total);
  s->weight_sr.resize(total);
  s->off_axis_across_rad.resize(total);
  Eigen::Vector3f* const directions_W = s->directions_W.data();
  double* const weight_sr = s->weight_sr.data();
  double* const off_axis_across_rad = s->off_axis_across_rad.data();

  const double along_integral_rad = params.along_track_sampler.integral_rad();
  size_t k = 0;
  auto add = [&](double phi, double sin_phi, double cos_phi, double dphi) {
    const double chi = params.along_track_sampler.Sample(rng->NextUniform());
    double sin_chi, cos_chi;
    SinCos(chi, &sin_chi, &cos_chi);
    const Eigen::Vector3d d_B(sin_chi, channel.side * cos_chi * cos_phi, cos_chi * sin_phi);
    directions_W[k] = (R_WB * d_B).cast<float>();  // unit: R is a rotation
    // (phi, chi) -> direction has the area element cos(chi) dphi dchi.
    weight_sr[k] = d_B.x() == 0.0 ? dphi * along_integral_rad
                                  : std::sqrt(1.0 - d_B.x() * d_B.x()) * dphi *
                                        along_integral_rad;  // cos(chi)
    off_axis_across_rad[k] = phi - channel.depression_angle_rad;
    ++k;
  };

  // Steep part: evenly in range on a flat seabed at altitude h.
  for (uint32_t i = 0; i < n_steep; ++i) {
    const double r = std::max(h * (1.0 + 1e-12), r_near + (i + rng->NextUniform()) * dr);
    // sin(phi) = h / r exactly: no trigonometry for the direction.
    const double sin_phi = std::min(1.0, h / r);
    const double cos_phi = std::sqrt(std::max(0.0, 1.0 - sin_phi * sin_phi));
    const double dphi = h / (r * std::sqrt(r * r - h * h)) * dr;
    add(std::asin(sin_phi), sin_phi, cos_phi, std::min(dphi, phi_hi - phi_lo));
  }
  // Shallow part (beyond max range on a flat seabed; rising terrain and objects): evenly
  // in angle at the density the steep part ended with. The library's sincos only at
  // anchors kAnchorSpanRad apart; the rays between by angle addition.
  const uint32_t anchor_every = static_cast<uint32_t>(
      std::clamp(std::floor(kAnchorSpanRad / dphi_shallow) - 1.0, 1.0, 256.0));
  double anchor = phi_lo, sin_anchor = 0.0, cos_anchor = 1.0;
  for (uint32_t i = 0; i < n_shallow; ++i) {
    if (i % anchor_every == 0) {
      anchor = phi_lo + i * dphi_shallow;
      sin_anchor = std::sin(anchor);
      cos_anchor = std::cos(anchor);
    }
    const double phi = phi_lo + (i + rng->NextUniform()) * dphi_shallow;
    double sin_d, cos_d;
    SinCos(phi - anchor, &sin_d, &cos_d);
    add(phi, sin_anchor * cos_d + cos_anchor * sin_d, cos_anchor * cos_d - sin_anchor * sin_d,
        dphi_shallow);
  }
}

void RenderChannel(const Scene& scene, const RigidTransform& X_WB, const SideScanParams& params,
                   const SideScanChannelParams& channel, const SonarSignal& signal, SplitMix64* rng,
                   SideScanScratch* s, google::protobuf::RepeatedField<float>* level_db,
                   google::protobuf::RepeatedField<uint32_t>* quantised,
                   google::protobuf::RepeatedPtrField<v1::SampleTruth>* truth, v1::Pose* pose_ned,
                   uint64_t* rays_traced) {
  const RigidTransform X_WT = X_WB * ChannelPose_B(channel);
  ToProto(X_WT, pose_ned);
  const Eigen::Vector3d p_WT = X_WT.translation();
  const double bin_m = params.max_range_m / params.samples;

  // Altitude for the ray density: straight down in the world.
  const RayHit down = scene.bvh().Intersect(p_WT.cast<float>(), Eigen::Vector3f::UnitZ(),
                                            static_cast<float>(params.max_range_m));
  const double altitude_m = down.hit() ? down.distance_m : params.max_range_m;
  GenerateChannelRays(params, channel, X_WB.linear(), altitude_m, rng, s);

  const size_t n = s->directions_W.size();
  *rays_traced += n + 1;

  const EchoEnergy energy(signal, s->materials, &s->mu_linear);
  s->intensity.assign(params.samples, 0.0);
  if (params.ground_truth) {
    s->strongest.assign(params.samples, 0.0);
    truth->Clear();
    for (uint32_t k = 0; k < params.samples; ++k) truth->Add();
  }
  // Traced and summed in blocks, while a block's hits are in cache.
  s->hits.resize(std::min(n, kRaysPerTraceBlock));
  for (size_t first = 0; first < n; first += kRaysPerTraceBlock) {
    const size_t count = std::min(kRaysPerTraceBlock, n - first);
    TraceAcousticRays(scene.bvh(), signal, p_WT,
                      std::span<const Eigen::Vector3f>(s->directions_W).subspan(first, count),
                      params.max_range_m, &s->rays, std::span<AcousticHit>(s->hits).first(count));
    for (size_t q = 0; q < count; ++q) {
      const size_t i = first + q;
      const AcousticHit& hit = s->hits[q];
      if (!hit.hit || hit.range_m >= params.max_range_m) continue;
      const auto bin = static_cast<uint32_t>(hit.range_m / bin_m);
      if (bin >= params.samples) continue;
      const double intensity =
          energy.Intensity(hit.path_length_m, hit.sin_grazing, s->weight_sr[i],
                           params.across_track_sampler.TwoWayGain(s->off_axis_across_rad[i]),
                           hit.geometry_index);
      s->intensity[bin] += intensity;
      if (params.ground_truth && intensity > s->strongest[bin]) {
        s->strongest[bin] = intensity;
        v1::SampleTruth* t = truth->Mutable(static_cast<int>(bin));
        SetNedArray(hit.point_W, t->mutable_hit_ned_m());
        t->set_object_id(hit.object_id);
        t->set_grazing_angle_rad(static_cast<float>(std::asin(std::min(1.0, hit.sin_grazing))));
      }
    }
  }
  FinishLevels(signal, s->intensity, bin_m, rng, level_db, quantised);
}

}  // namespace

SideScanParams MakeSideScanParams(const v1::SideScanSpec& spec) {
  SideScanParams p;
  p.port.p_BT_B_m = ToEigen(spec.port().position_body_m());
  p.port.depression_angle_rad = spec.port().depression_angle_rad();
  p.port.side = -1.0;
  p.starboard.p_BT_B_m = ToEigen(spec.starboard().position_body_m());
  p.starboard.depression_angle_rad = spec.starboard().depression_angle_rad();
  p.starboard.side = 1.0;
  p.max_range_m = spec.max_range_m();
  p.samples = spec.samples_per_channel();
  p.along_track = MakeBeamPattern(spec.along_track());
  p.across_track = MakeBeamPattern(spec.across_track());
  p.along_track_sampler = BeamSampler(p.along_track);
  p.across_track_sampler = BeamSampler(p.across_track);
  p.rays_per_sample = spec.rays_per_sample() == 0 ? kDefaultRaysPerSample : spec.rays_per_sample();
  p.signal_spec = spec.signal();
  p.ground_truth = spec.ground_truth();
  return p;
}

uint64_t SideScanRayBudget(const SideScanParams& params) {
  return SideScanRayBudget(params.rays_per_sample, params.samples);
}

uint64_t SideScanRayBudget(uint32_t rays_per_sample, uint32_t samples_per_channel) {
  const uint64_t per_sample = rays_per_sample == 0 ? kDefaultRaysPerSample : rays_per_sample;
  // Steep part <= rays_per_sample * (samples + 1); shallow part <= rays_per_sample * samples.
  return 2ull * (2ull * per_sample * samples_per_channel + per_sample + 1);
}

void RenderSideScan(const Scene& scene, const RigidTransform& X_WB, const SideScanParams& params,
                    uint64_t seed, double t_s, SideScanScratch* scratch,
                    v1::SideScanResult* result) {
  result->Clear();
  result->set_t_s(t_s);
  result->set_sample_spacing_m(params.max_range_m / params.samples);
  const SonarSignal signal = MakeSonarSignal(params.signal_spec, X_WB.translation().z());
  SceneMaterials(scene, &scratch->materials);
  uint64_t rays = 0;
  // Independent generators per channel: port and starboard share nothing.
  SplitMix64 port_rng(MixSeed(seed, 11));
  RenderChannel(scene, X_WB, params, params.port, signal, &port_rng, scratch,
                result->mutable_port(), result->mutable_port_quantised(),
                result->mutable_truth()->mutable_port(), result->mutable_port_pose_ned(), &rays);
  SplitMix64 starboard_rng(MixSeed(seed, 12));
  RenderChannel(scene, X_WB, params, params.starboard, signal, &starboard_rng, scratch,
                result->mutable_starboard(), result->mutable_starboard_quantised(),
                result->mutable_truth()->mutable_starboard(), result->mutable_starboard_pose_ned(),
                &rays);
  if (!params.ground_truth) result->clear_truth();
  result->set_rays_traced(rays);
}

}  // namespace bathyray
