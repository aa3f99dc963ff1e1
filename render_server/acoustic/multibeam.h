// Multibeam echo-sounder: N beams across a fan, each traced with rays_per_beam rays
// spread over its two-way beam pattern; per-beam bottom detections and the beam x range
// intensity image come from the same rays.
//
// Bottom detection: the range of the beam-axis return (ray 0 of every beam lies on the
// beam axis), which is what phase detection measures on the outer beams; when the axis
// ray finds nothing, the intensity-weighted mean range of the beam's returns (amplitude
// detection). The other rays are importance-sampled from the two-way beam pattern
// (stratified across, beam_sampler.h) and carry the echo energy; levels follow the sonar
// equation as in side_scan.h.
#pragma once

#include <optional>
#include <vector>

#include "bathyray/v1/multibeam.pb.h"
#include "proto/frames.h"
#include "render_server/acoustic/acoustic_rays.h"
#include "render_server/acoustic/beam_sampler.h"
#include "render_server/acoustic/sonar_signal.h"
#include "render_server/scene/scene.h"

namespace bathyray {

inline constexpr uint32_t kDefaultRaysPerBeam = 16;

struct MultibeamParams {
  RigidTransform X_BS = RigidTransform::Identity();
  uint32_t beam_count = 0;
  double swath_angle_rad = 0.0;
  bool equidistant = false;
  BeamPattern along_track, across_track;
  BeamSampler along_track_sampler, across_track_sampler;
  uint32_t rays_per_beam = kDefaultRaysPerBeam;
  double max_range_m = 0.0;
  double range_resolution_m = 0.0;
  v1::SonarSignalSpec signal_spec;
  bool water_column = false;

  uint32_t bin_count() const;
};

// The schema's spacing as MultibeamParams::equidistant; nullopt for a number the schema
// does not name (a request built from another schema version, or by hand), which
// validation refuses.
std::optional<bool> IsEquidistantSpacing(v1::MultibeamSpec::Spacing spacing);

MultibeamParams MakeMultibeamParams(const v1::MultibeamSpec& spec);  // spec must be valid

// Steering angle of beam i, radians (0 = centre).
double MultibeamBeamAngle(const MultibeamParams& params, uint32_t beam);

struct MultibeamScratch {
  std::vector<Eigen::Vector3f> directions_W;
  std::vector<double> cos_along;  // cos of each ray's along-track angle
  std::vector<AcousticHit> hits;
  std::vector<double> intensity;  // beams x bins
  std::vector<SeabedMaterial> materials;
  std::vector<double> mu_linear;
  google::protobuf::RepeatedField<float> beam_levels_db;
  google::protobuf::RepeatedField<uint32_t> beam_codes;
  AcousticRayScratch rays;
};

void RenderMultibeam(const Scene& scene, const RigidTransform& X_WB, const MultibeamParams& params,
                     uint64_t seed, double t_s, MultibeamScratch* scratch,
                     v1::MultibeamResult* result);

}  // namespace bathyray
