// Forward-looking imaging sonar (FLS): N beams over a horizontal aperture; each beam is a
// column of range bins that sums the echoes of every ray of its vertical aperture at
// that range, so an echo's elevation is lost in the image (as on the instrument) and
// kept only in the truth. Levels follow the sonar equation (echo_energy.h), then
// FinishLevels (speckle, noise, TVG) and the receiver gain.
//
// Rays: per beam, azimuth_rays columns (azimuths importance-sampled from the horizontal
// pattern, stratified, seeded), each of elevation_rays + 1 rays at evenly spaced
// elevations from -E to +E (E = RayExtentRad of the vertical pattern). The elevation
// stratum between two neighbouring rays carries the solid angle dE cos(theta) times the
// two-way vertical gain at its centre; when both rays hit the same surface and their
// ranges differ no more than a continuous surface allows (2 r dE cot(grazing) + a bin),
// its echo is spread evenly over the bins between the two ranges, which leaves no holes
// in the image however few rays there are. Otherwise (an occluding edge, a miss) each
// ray takes half the stratum in its own bin.
//
// The scanning head (scanning_sonar.h) renders one such beam per ping.
//
// Thread safety: any number of threads, each with its own ImagingScratch.
#pragma once

#include <span>
#include <vector>

#include <google/protobuf/repeated_field.h>

#include "bathyray/v1/imaging_sonar.pb.h"
#include "proto/frames.h"
#include "render_server/acoustic/acoustic_rays.h"
#include "render_server/acoustic/beam_sampler.h"
#include "render_server/acoustic/sonar_signal.h"
#include "render_server/scene/scene.h"

namespace bathyray {

inline constexpr uint32_t kDefaultElevationRays = 64;
inline constexpr uint32_t kMaxElevationRays = 4096;

// What every beam of an imaging head shares.
struct ImagingBeamParams {
  BeamPattern horizontal, vertical;
  BeamSampler horizontal_sampler, vertical_sampler;
  uint32_t elevation_rays = kDefaultElevationRays;
  uint32_t azimuth_rays = 1;
  double max_range_m = 0.0;
  double range_resolution_m = 0.0;
  double gain_db = 0.0;
  v1::SonarSignalSpec signal_spec;

  uint32_t bin_count() const;
  // Rays one beam traces: azimuth_rays x (elevation_rays + 1).
  uint64_t rays_per_beam() const;
};

// 0 means the default (64 elevation rays, 1 column).
uint32_t ElevationRaysOf(uint32_t requested);
uint32_t AzimuthRaysOf(uint32_t requested);

ImagingBeamParams MakeImagingBeamParams(const v1::BeamPatternSpec& horizontal,
                                        const v1::BeamPatternSpec& vertical,
                                        uint32_t elevation_rays, uint32_t azimuth_rays,
                                        double max_range_m, double range_resolution_m,
                                        double gain_db, const v1::SonarSignalSpec& signal);

struct ImagingScratch {
  std::vector<Eigen::Vector3f> directions_W;
  std::vector<AcousticHit> hits;
  std::vector<double> intensity;  // beams x bins
  // With truth: per cell the sum of intensity x elevation, the strongest echo, its id.
  std::vector<double> elevation_sum;
  std::vector<double> strongest;
  std::vector<uint32_t> strongest_id;
  std::vector<SeabedMaterial> materials;
  std::vector<double> mu_linear;
  google::protobuf::RepeatedField<float> beam_levels_db;
  google::protobuf::RepeatedField<uint32_t> beam_codes;
  AcousticRayScratch rays;
};

// The echo intensity (linear, re 1 uPa^2) of beams at the given bearings of head X_WS,
// their axes depressed by tilt_rad towards S +z, into scratch->intensity (beams x bins,
// beam-major); with truth also elevation_sum / strongest / strongest_id. Returns the rays
// traced. The rng draws the azimuths.
uint64_t AccumulateImagingBeams(const Scene& scene, const RigidTransform& X_WS,
                                std::span<const double> bearings_rad, double tilt_rad,
                                const ImagingBeamParams& params, const SonarSignal& signal,
                                bool truth, SplitMix64* rng, ImagingScratch* scratch);

// Levels of one beam's intensity (FinishLevels, then gain_db) appended to levels_db.
void AppendImagingLevels(const SonarSignal& signal, std::span<const double> intensity,
                         const ImagingBeamParams& params, SplitMix64* rng, ImagingScratch* scratch,
                         google::protobuf::RepeatedField<float>* levels_db);

struct ImagingSonarParams {
  RigidTransform X_BS = RigidTransform::Identity();
  uint32_t beam_count = 0;
  double horizontal_aperture_rad = 0.0;
  ImagingBeamParams beams;
  bool truth = false;
};

ImagingSonarParams MakeImagingSonarParams(const v1::ImagingSonarSpec& spec);  // spec valid

// Bearing of beam i, radians: equiangular from -aperture/2 to +aperture/2.
double ImagingBeamBearing(const ImagingSonarParams& params, uint32_t beam);

void RenderImagingSonar(const Scene& scene, const RigidTransform& X_WB,
                        const ImagingSonarParams& params, uint64_t seed, double t_s,
                        ImagingScratch* scratch, v1::ImagingSonarResult* result);

}  // namespace bathyray
