// Tracing a fan of acoustic rays from one transducer: straight rays in 16-wide Embree
// packets, or, with a layered sound-speed profile, refracted rays as chains of chords.
// Either way each ray's first hit carries its nominal range (one-way travel time times
// the nominal sound speed, which is what a sonar reports) and its true path length.
//
// Thread safety: any number of threads, each with its own AcousticRayScratch.
#pragma once

#include <span>
#include <vector>

#include <Eigen/Core>

#include "render_server/acoustic/refracted_ray.h"
#include "render_server/acoustic/sonar_signal.h"
#include "render_server/scene/embree_scene.h"

namespace bathyray {

// Renderers trace and use their rays in blocks of about this many (a multiple of 16), so
// that the hits of a block are still in cache when they are summed.
inline constexpr size_t kRaysPerTraceBlock = 2048;

struct AcousticHit {
  bool hit = false;
  double range_m = 0.0;       // c_nominal * one-way travel time
  double path_length_m = 0.0;  // along the (possibly bent) ray
  Eigen::Vector3d point_W = Eigen::Vector3d::Zero();
  // sin of the grazing angle between the arriving ray and the surface, in (0, 1].
  double sin_grazing = 1.0;
  uint32_t object_id = 0;
  uint32_t geometry_index = 0;
};

struct AcousticRayScratch {
  std::vector<RayHit> hits;
  std::vector<RayChord> chords;
};

// hits[i] for directions_W[i] (unit), out to max_range_m of nominal range.
void TraceAcousticRays(const EmbreeScene& bvh, const SonarSignal& signal,
                       const Eigen::Vector3d& origin_W, std::span<const Eigen::Vector3f> directions_W,
                       double max_range_m, AcousticRayScratch* scratch, std::span<AcousticHit> hits);

}  // namespace bathyray
