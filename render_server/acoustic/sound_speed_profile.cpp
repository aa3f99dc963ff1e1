#include "render_server/acoustic/sound_speed_profile.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace bathyray {
namespace {

[[noreturn]] void ThrowBadPoint(const char* field, std::size_t index, double value,
                                const char* requirement) {
  std::ostringstream os;
  os.precision(17);
  os << "SoundSpeedProfile: " << field << "[" << index << "] = " << value << " " << requirement;
  throw std::invalid_argument(os.str());
}

void Append(const SoundSpeedLayer& layer, std::vector<SoundSpeedLayer>* layers) {
  if (!layers->empty() && layers->back().gradient_per_s == layer.gradient_per_s) {
    layers->back().bottom_depth_m = layer.bottom_depth_m;
    return;
  }
  layers->push_back(layer);
}

}  // namespace

SoundSpeedProfile SoundSpeedProfile::Make(std::vector<double> depth_m,
                                          std::vector<double> speed_mps) {
  if (depth_m.empty() || depth_m.size() != speed_mps.size()) {
    std::ostringstream os;
    os << "SoundSpeedProfile: need at least 1 point and one speed per depth, got " << depth_m.size()
       << " depths and " << speed_mps.size() << " speeds";
    throw std::invalid_argument(os.str());
  }
  for (std::size_t i = 0; i < depth_m.size(); ++i) {
    if (!std::isfinite(depth_m[i]) || depth_m[i] < 0.0) {
      ThrowBadPoint("depth_m", i, depth_m[i], "must be finite and >= 0");
    }
    if (i > 0 && !(depth_m[i] > depth_m[i - 1])) {
      std::ostringstream os;
      os.precision(17);
      os << "must be strictly greater than depth_m[" << i - 1 << "] = " << depth_m[i - 1];
      ThrowBadPoint("depth_m", i, depth_m[i], os.str().c_str());
    }
    if (i > 0 && depth_m[i] - depth_m[i - 1] < kMinSoundSpeedLayerM) {
      std::ostringstream os;
      os.precision(17);
      os << "must be at least " << kMinSoundSpeedLayerM << " m below depth_m[" << i - 1 << "] = " << depth_m[i - 1];
      ThrowBadPoint("depth_m", i, depth_m[i], os.str().c_str());
    }
    if (!(std::isfinite(speed_mps[i]) && speed_mps[i] >= kMinSoundSpeedMps &&
          speed_mps[i] <= kMaxSoundSpeedMps)) {
      ThrowBadPoint("speed_mps", i, speed_mps[i], "must be finite and in [1300, 1800] m/s");
    }
  }

  SoundSpeedProfile profile;
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<SoundSpeedLayer>& layers = profile.layers_;
  layers.reserve(depth_m.size() + 1);
  if (depth_m.front() > 0.0) Append({0.0, depth_m.front(), speed_mps.front(), 0.0}, &layers);
  for (std::size_t i = 0; i + 1 < depth_m.size(); ++i) {
    const double gradient_per_s = (speed_mps[i + 1] - speed_mps[i]) / (depth_m[i + 1] - depth_m[i]);
    Append({depth_m[i], depth_m[i + 1], speed_mps[i], gradient_per_s}, &layers);
  }
  Append({depth_m.back(), inf, speed_mps.back(), 0.0}, &layers);
  profile.depth_m_ = std::move(depth_m);
  profile.speed_mps_ = std::move(speed_mps);
  return profile;
}

std::size_t SoundSpeedProfile::LayerIndexAt(double depth_m) const {
  const auto above = std::upper_bound(
      layers_.begin(), layers_.end(), depth_m,
      [](double z_m, const SoundSpeedLayer& layer) { return z_m < layer.top_depth_m; });
  return above == layers_.begin() ? 0 : static_cast<std::size_t>(above - layers_.begin()) - 1;
}

double SoundSpeedProfile::SpeedAt(double depth_m) const {
  const SoundSpeedLayer& layer = layers_[LayerIndexAt(depth_m)];
  if (depth_m <= layer.top_depth_m) return layer.top_speed_mps;
  return layer.SpeedAt(depth_m);
}

}  // namespace bathyray
