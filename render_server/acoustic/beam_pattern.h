// Transducer beam patterns: the one-way gain (dB re the on-axis response) at an angle off
// the beam axis, and the angle over which a sensor must spread rays to cover the beam.
//
// Angles are radians, measured in one plane (along- or across-track) from the axis; the
// patterns are symmetric, so the sign does not matter. A 2-D beam is separable: its gain
// is the sum in dB of the along- and across-track patterns.
//
// Thread safety: pure functions. Nothing here throws or allocates; OneWayBeamGainDb runs
// per ray.
#pragma once

namespace bathyray {

// The schema's BeamPatternSpec.Shape (MakeBeamPattern maps it).
enum class BeamShape { kGaussian, kSinc };

struct BeamPattern {
  BeamShape shape = BeamShape::kGaussian;
  double beamwidth_rad = 0;  // full width at -3 dB, > 0
  bool side_lobes = false;   // sinc only: follow the side lobes beyond the first null
};

// Gains never go below this; it stands for "no response" (beyond the main lobe of a
// truncated sinc, at its nulls, far out on a Gaussian).
inline constexpr double kBeamGainFloorDb = -200.0;

// The sinc argument x where 20 log10|sin(pi x) / (pi x)| = -3 dB, so that a sinc beam of
// full width bw has gain sinc(2 x theta / bw), -3 dB at theta = bw / 2.
inline constexpr double kSincMinus3DbArgument = 0.4422433896262681;

// One-way gain, dB (0 on axis, -3 at off_axis_rad = +-beamwidth_rad / 2), never below
// kBeamGainFloorDb.
//   Gaussian: -3 (2 theta / bw)^2.
//   Sinc: the uniform line array 20 log10|sinc(k theta)|, sinc(x) = sin(pi x) / (pi x),
//     k = 2 kSincMinus3DbArgument / bw (small-angle form: theta rather than sin theta).
//     Without side lobes the pattern stops at its first null (theta = 1 / k) and is
//     kBeamGainFloorDb beyond; with side lobes it follows them (first at -13.26 dB).
// A beamwidth <= 0 is a delta beam: 0 dB on axis, the floor elsewhere. NaN gives NaN.
double OneWayBeamGainDb(const BeamPattern& beam, double off_axis_rad);

// The level, dB one-way, down to which RayExtentRad covers the main lobe.
inline constexpr double kRayExtentLevelDb = -20.0;

// Half-angle off the axis that rays must cover, radians, at most pi/2: where the main
// lobe falls to kRayExtentLevelDb (Gaussian: 1.29 bw; sinc: 1.03 bw, just inside the first
// null at 1.13 bw), or, for a sinc with side lobes, out to the end of the second side
// lobe (the third null, 3.39 bw). 0 for a beamwidth <= 0.
double RayExtentRad(const BeamPattern& beam);

// Two-way gain of a separable 2-D beam used to transmit and receive, dB:
// 2 (one-way along + one-way across).
inline double TwoWayBeamGainDb(const BeamPattern& along, const BeamPattern& across,
                               double off_axis_along_rad, double off_axis_across_rad) {
  return 2.0 * (OneWayBeamGainDb(along, off_axis_along_rad) +
                OneWayBeamGainDb(across, off_axis_across_rad));
}

}  // namespace bathyray
