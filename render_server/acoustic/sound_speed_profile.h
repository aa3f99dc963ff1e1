// A layered sound-speed profile: speed as a function of depth (NED z, m, positive down),
// piecewise linear between the measured points, so the water column is a stack of
// constant-gradient layers in which acoustic rays are circular arcs (refracted_ray.h).
// Above the first point and below the last one the speed is constant.
//
// Layers cover [0, +inf) without gaps: a constant layer from the sea surface down to the
// first point (when that point is below the surface), one layer between each pair of
// consecutive points, and a constant layer of infinite thickness below the last point.
// Adjacent layers with exactly the same gradient are merged (a constant profile is one
// layer), so a ray crosses a boundary only where the gradient really changes.
//
// Thread safety: immutable after Make; any number of threads may read it.
#pragma once

#include <cstddef>
#include <vector>

namespace bathyray {

// Lowest and highest sound speed accepted (sea water spans about 1400 to 1600 m/s).
inline constexpr double kMinSoundSpeedMps = 1300.0;
inline constexpr double kMaxSoundSpeedMps = 1800.0;
// Thinnest layer between two points, m. Thinner ones make gradients so steep (up to
// 500 (m/s) / 1e-308 m) that the arc arithmetic overflows and a ray is never finished.
inline constexpr double kMinSoundSpeedLayerM = 1e-3;

// c(z) = top_speed_mps + gradient_per_s * (z - top_depth_m) for z in [top_depth_m,
// bottom_depth_m]. bottom_depth_m is +inf for the deepest layer (whose gradient is 0).
struct SoundSpeedLayer {
  double top_depth_m = 0.0;
  double bottom_depth_m = 0.0;
  double top_speed_mps = 0.0;
  double gradient_per_s = 0.0;  // dc/dz, (m/s) per m

  double SpeedAt(double depth_m) const {
    return top_speed_mps + gradient_per_s * (depth_m - top_depth_m);
  }
};

class SoundSpeedProfile {
 public:
  // depth_m[i] (m, positive down) and speed_mps[i] (m/s) are the profile's points.
  // Throws std::invalid_argument naming the offending index and value unless the two
  // vectors have the same size >= 1, every depth is finite, >= 0, strictly greater than
  // the previous one and at least kMinSoundSpeedLayerM below it, and every speed is
  // finite and in [kMinSoundSpeedMps, kMaxSoundSpeedMps].
  static SoundSpeedProfile Make(std::vector<double> depth_m, std::vector<double> speed_mps);

  // True when every point has the same speed (one layer, straight rays).
  bool IsConstant() const { return layers_.size() == 1; }

  // Speed (m/s) at depth_m; depths above the first point (including negative ones) give
  // the first point's speed. depth_m must not be NaN.
  double SpeedAt(double depth_m) const;

  std::size_t layer_count() const { return layers_.size(); }
  const SoundSpeedLayer& layer(std::size_t i) const { return layers_[i]; }
  const std::vector<SoundSpeedLayer>& layers() const { return layers_; }

  // Index of the layer with top <= depth_m < bottom; 0 for depth_m < 0.
  std::size_t LayerIndexAt(double depth_m) const;

  const std::vector<double>& depth_m() const { return depth_m_; }
  const std::vector<double>& speed_mps() const { return speed_mps_; }

 private:
  SoundSpeedProfile() = default;

  std::vector<double> depth_m_;
  std::vector<double> speed_mps_;
  std::vector<SoundSpeedLayer> layers_;
};

}  // namespace bathyray
