// Side-scan sonar: port and starboard channels, each from its own transducer and its
// own rays.
//
// Rays: each channel's vertical fan is sampled so that a flat seabed at the measured
// altitude gets about rays_per_sample rays in every range bin, whatever the grazing
// angle (no striping at long range): depression phi = asin(h / r) for ranges r spread
// evenly over the bins, continued evenly in angle towards the horizon, jittered by the
// seed. Along track each ray's angle is importance-sampled from the horizontal beam
// pattern (beam_sampler.h), so it carries cos(chi) dphi times the pattern's integral.
// Energy: each hit adds the sonar equation's echo level
//   EL = SL - (40 log r + 2 alpha r) + BS(material, grazing) + 10 log A + BP_across
// as intensity to the bin of its range, A = r^2 dOmega / sin(grazing) being the ray's
// footprint with the along-track pattern folded in. Shadows come from first hits. Then speckle, noise, TVG and quantisation
// (sonar_signal.h).
#pragma once

#include <vector>

#include "bathyray/v1/side_scan.pb.h"
#include "proto/frames.h"
#include "render_server/acoustic/acoustic_rays.h"
#include "render_server/acoustic/beam_sampler.h"
#include "render_server/acoustic/sonar_signal.h"
#include "render_server/scene/scene.h"

namespace bathyray {

inline constexpr uint32_t kDefaultRaysPerSample = 4;

struct SideScanChannelParams {
  Eigen::Vector3d p_BT_B_m = Eigen::Vector3d::Zero();  // transducer position in the body
  double depression_angle_rad = 0.0;
  double side = 1.0;  // +1 starboard (body +y), -1 port
};

struct SideScanParams {
  SideScanChannelParams port, starboard;
  double max_range_m = 0.0;
  uint32_t samples = 0;
  BeamPattern along_track, across_track;
  BeamSampler along_track_sampler, across_track_sampler;
  uint32_t rays_per_sample = kDefaultRaysPerSample;
  v1::SonarSignalSpec signal_spec;
  bool ground_truth = false;
};

SideScanParams MakeSideScanParams(const v1::SideScanSpec& spec);  // spec must be valid

struct SideScanScratch {
  std::vector<Eigen::Vector3f> directions_W;
  std::vector<double> weight_sr;  // dOmega per ray
  std::vector<double> off_axis_across_rad;
  std::vector<AcousticHit> hits;
  std::vector<double> intensity;
  std::vector<double> strongest;  // per bin, for ground truth
  std::vector<SeabedMaterial> materials;
  std::vector<double> mu_linear;
  AcousticRayScratch rays;
};

void RenderSideScan(const Scene& scene, const RigidTransform& X_WB, const SideScanParams& params,
                    uint64_t seed, double t_s, SideScanScratch* scratch,
                    v1::SideScanResult* result);

// Upper bound on the rays one ping traces, for request limits.
uint64_t SideScanRayBudget(const SideScanParams& params);
// The same from the spec's two numbers (rays_per_sample 0 means the default), without
// building the beam samplers: validation and memory admission run it on every request.
uint64_t SideScanRayBudget(uint32_t rays_per_sample, uint32_t samples_per_channel);

}  // namespace bathyray
