#include "render_server/acoustic/acoustic_rays.h"

#include <algorithm>
#include <cmath>

#include "render_server/acoustic/render_stop.h"

namespace bathyray {
namespace {

constexpr double kMinSinGrazing = 1e-3;
// Chords keep within 1 cm of the true arc.
constexpr double kChordSagittaM = 0.01;

void TraceRefracted(const EmbreeScene& bvh, const SonarSignal& signal,
                    const Eigen::Vector3d& origin_W, const Eigen::Vector3f& direction_W,
                    double max_range_m, std::vector<RayChord>* chords, AcousticHit* out) {
  *out = AcousticHit{};
  const double max_time_s = max_range_m / signal.sound_speed_mps;
  // A range so short that its travel time underflows (a subnormal max_range_m) reaches
  // nothing.
  if (!(max_time_s > 0.0)) return;
  TraceRefractedRay(*signal.profile, origin_W, direction_W.cast<double>().normalized(), max_time_s,
                    kChordSagittaM, chords);
  double path_m = 0.0;
  for (const RayChord& chord : *chords) {
    const RayHit hit = bvh.Intersect(chord.start_ned_m.cast<float>(),
                                     chord.direction_ned.cast<float>(),
                                     static_cast<float>(chord.length_m));
    if (!hit.hit()) {
      path_m += chord.length_m;
      continue;
    }
    const double s_m = hit.distance_m;
    out->hit = true;
    out->range_m = signal.sound_speed_mps * TimeAlongChord(chord, s_m);
    out->path_length_m = path_m + s_m;
    out->point_W = chord.start_ned_m + s_m * chord.direction_ned;
    out->sin_grazing = std::max(kMinSinGrazing,
                                std::abs(static_cast<double>(hit.normal_W.cast<double>().dot(chord.direction_ned))));
    out->object_id = hit.object_id;
    out->geometry_index = hit.geometry_index;
    return;
  }
}

}  // namespace

void TraceAcousticRays(const EmbreeScene& bvh, const SonarSignal& signal,
                       const Eigen::Vector3d& origin_W, std::span<const Eigen::Vector3f> directions_W,
                       double max_range_m, AcousticRayScratch* scratch, std::span<AcousticHit> hits) {
  if (signal.profile && origin_W.z() >= 0.0) {
    for (size_t i = 0; i < directions_W.size(); ++i) {
      // A refracted ray is many chords: check more often than for straight rays.
      if (i % (kRaysPerStopCheck / 16) == 0) CheckRenderStop();
      TraceRefracted(bvh, signal, origin_W, directions_W[i], max_range_m, &scratch->chords, &hits[i]);
    }
    return;
  }
  scratch->hits.resize(directions_W.size());
  const Eigen::Vector3f origin = origin_W.cast<float>();
  const std::span<RayHit> all_hits(scratch->hits);
  for (size_t base = 0; base < directions_W.size(); base += kRaysPerStopCheck) {
    CheckRenderStop();
    const size_t count = std::min(kRaysPerStopCheck, directions_W.size() - base);
    bvh.IntersectFan(origin, directions_W.subspan(base, count), static_cast<float>(max_range_m),
                     all_hits.subspan(base, count));
  }
  for (size_t i = 0; i < directions_W.size(); ++i) {
    const RayHit& h = scratch->hits[i];
    AcousticHit& out = hits[i];
    out = AcousticHit{};
    if (!h.hit()) continue;
    out.hit = true;
    out.range_m = h.distance_m;
    out.path_length_m = h.distance_m;
    out.point_W = origin_W + static_cast<double>(h.distance_m) * directions_W[i].cast<double>();
    out.sin_grazing = std::max(kMinSinGrazing, std::abs(static_cast<double>(h.normal_W.dot(directions_W[i]))));
    out.object_id = h.object_id;
    out.geometry_index = h.geometry_index;
  }
}

}  // namespace bathyray
