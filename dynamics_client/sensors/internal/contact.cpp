#include "dynamics_client/sensors/internal/contact.h"

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include "dynamics_client/sensors/internal/spec_check.h"

namespace bathyray {
namespace {

using internal_sensors::kSpecCheck;

const v1::ContactSpec& Checked(const v1::ContactSpec& spec) {
  RequirePositive(spec.hull_radius_m(), "contact.hull_radius_m", kSpecCheck);
  Require(spec.ray_half_angle_rad() > 0.0 && spec.ray_half_angle_rad() < 0.5 * std::numbers::pi,
          spec.ray_half_angle_rad(), "contact.ray_half_angle_rad", "must be in (0, pi/2)",
          kSpecCheck);
  Require(spec.max_range_m() == 0.0 ||
              (std::isfinite(spec.max_range_m()) && spec.max_range_m() >= spec.hull_radius_m()),
          spec.max_range_m(), "contact.max_range_m", "must be 0 or finite and >= hull_radius_m",
          kSpecCheck);
  for (int i = 0; i < spec.directions_size(); ++i) {
    const v1::Vector3& d = spec.directions(i);
    const double norm = std::sqrt(d.x() * d.x() + d.y() * d.y() + d.z() * d.z());
    Require(std::isfinite(norm) && norm > 1e-9, norm,
            "contact.directions[" + std::to_string(i) + "] (norm)", "must be finite and non-zero",
            kSpecCheck);
  }
  return spec;
}

std::vector<Eigen::Vector3d> Directions(const v1::ContactSpec& spec) {
  std::vector<Eigen::Vector3d> directions;
  for (const v1::Vector3& d : spec.directions()) {
    directions.push_back(Eigen::Vector3d(d.x(), d.y(), d.z()).normalized());
  }
  if (directions.empty()) {
    for (int axis = 0; axis < 3; ++axis) {
      directions.push_back(Eigen::Vector3d::Unit(axis));
      directions.push_back(-Eigen::Vector3d::Unit(axis));
    }
  }
  return directions;
}

}  // namespace

ContactSensor::ContactSensor(const v1::ContactSpec& spec, uint64_t seed)
    : X_BS_(internal_sensors::MountPose(Checked(spec).has_mount_body(), spec.mount_body(),
                                        "contact.mount_body")),
      hull_radius_m_(spec.hull_radius_m()),
      max_range_m_(spec.max_range_m() > 0.0 ? spec.max_range_m() : 2.0 * spec.hull_radius_m()),
      ray_half_angle_rad_(spec.ray_half_angle_rad()),
      directions_S_(Directions(spec)),
      error_(spec.range(), 1, seed, "contact.range") {}

void ContactSensor::Rays(const TrueMotion& motion, std::vector<Ray_W>* rays) const {
  const Eigen::Matrix3d R_WS = motion.q_WB.toRotationMatrix() * X_BS_.linear();
  const Eigen::Vector3d p_WS_W = motion.p_WB_W_m + motion.q_WB * X_BS_.translation();
  rays->resize(directions_S_.size());
  for (size_t i = 0; i < directions_S_.size(); ++i) {
    Ray_W& ray = (*rays)[i];
    ray.origin_W_m = p_WS_W;
    ray.direction_W = R_WS * directions_S_[i];
    ray.max_range_m = max_range_m_;
    ray.cone_half_angle_rad = ray_half_angle_rad_;
  }
}

bool ContactSensor::Sample(const TrueMotion& motion,
                           std::span<const std::optional<double>> ranges_m, ContactReading* out) {
  if (ranges_m.size() != directions_S_.size()) {
    throw std::invalid_argument("contact: Sample given " + std::to_string(ranges_m.size()) +
                                " ranges, expects " + std::to_string(directions_S_.size()));
  }
  double clearance_m = std::numeric_limits<double>::infinity();
  int nearest = -1;
  for (size_t i = 0; i < ranges_m.size(); ++i) {
    if (ranges_m[i].has_value() && *ranges_m[i] < clearance_m) {
      clearance_m = *ranges_m[i];
      nearest = static_cast<int>(i);
    }
  }
  out->t_s = motion.t_s;
  out->valid = error_.Apply(motion.t_s, std::span<double>(&clearance_m, 1));
  out->clearance_m = clearance_m;
  out->nearest_ray = nearest;
  out->collision = out->valid && clearance_m < hull_radius_m_;
  return out->valid;
}

}  // namespace bathyray
