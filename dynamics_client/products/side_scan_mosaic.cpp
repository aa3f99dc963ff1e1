#include "dynamics_client/products/side_scan_mosaic.h"

#include <algorithm>
#include <cmath>

#include "proto/proto_conversions.h"

namespace bathyray {

std::optional<double> FirstReturnRange(std::span<const float> levels_db, double sample_spacing_m,
                                       double min_rise_db) {
  if (levels_db.empty() || !(sample_spacing_m > 0.0)) return std::nullopt;
  const size_t window = std::max<size_t>(1, levels_db.size() / 50);
  std::vector<float> head(levels_db.begin(), levels_db.begin() + static_cast<std::ptrdiff_t>(window));
  std::nth_element(head.begin(), head.begin() + static_cast<std::ptrdiff_t>(window / 2), head.end());
  const double water_db = head[window / 2];
  const double peak_db = *std::max_element(levels_db.begin(), levels_db.end());
  if (!(peak_db - water_db >= min_rise_db)) return std::nullopt;
  const double threshold_db = 0.5 * (water_db + peak_db);
  for (size_t k = window; k < levels_db.size(); ++k) {
    if (levels_db[k] >= threshold_db) return static_cast<double>(k) * sample_spacing_m;
  }
  return std::nullopt;
}

namespace {

void AppendChannel(std::span<const float> levels_db, double spacing_m, const v1::Pose& pose_ned,
                   std::vector<Eigen::Vector3d>* points_W, std::vector<float>* out_db) {
  const std::optional<double> altitude_m = FirstReturnRange(levels_db, spacing_m);
  if (!altitude_m) return;
  const RigidTransform X_WS = ToEigen(pose_ned);
  const Eigen::Vector3d axis_W = X_WS.rotation() * Eigen::Vector3d::UnitX();
  const Eigen::Vector2d horizontal(axis_W.x(), axis_W.y());
  if (!(horizontal.norm() > 1e-9)) return;  // a transducer looking straight down
  const Eigen::Vector2d along = horizontal.normalized();
  const Eigen::Vector3d p_WS = X_WS.translation();
  const double a = *altitude_m;
  for (size_t k = 0; k < levels_db.size(); ++k) {
    const double r = (static_cast<double>(k) + 0.5) * spacing_m;
    if (r < a) continue;
    const double g = std::sqrt(r * r - a * a);
    points_W->emplace_back(p_WS.x() + g * along.x(), p_WS.y() + g * along.y(), p_WS.z() + a);
    out_db->push_back(levels_db[k]);
  }
}

}  // namespace

void AppendMosaicSamples(const v1::SideScanResult& ping, std::vector<Eigen::Vector3d>* points_W,
                         std::vector<float>* levels_db) {
  AppendChannel(std::span<const float>(ping.port().data(), static_cast<size_t>(ping.port_size())), ping.sample_spacing_m(), ping.port_pose_ned(), points_W, levels_db);
  AppendChannel(std::span<const float>(ping.starboard().data(), static_cast<size_t>(ping.starboard_size())), ping.sample_spacing_m(), ping.starboard_pose_ned(), points_W, levels_db);
}

}  // namespace bathyray
