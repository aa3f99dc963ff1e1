// Contact sensor (SubSim: collisions within the sensor's domain; NEPTUNE: the robot's
// enclosing sphere). Rays leave the hull centre S along the spec's directions; the
// server traces them and the nearest range, through the error model, is the
// clearance. A collision is reported when the clearance is below hull_radius_m, i.e.
// terrain lies inside the hull sphere along some ray. With no return on any ray the
// clearance is +inf.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "bathyray/v1/internal_sensors.pb.h"
#include "dynamics_client/sensors/internal/error_model.h"
#include "dynamics_client/sensors/internal/ray_w.h"
#include "dynamics_client/sensors/internal/true_motion.h"
#include "proto/frames.h"

namespace bathyray {

struct ContactReading {
  double t_s = 0.0;
  bool valid = false;
  bool collision = false;
  // Nearest measured range over all rays, m (+inf without any return).
  double clearance_m = 0.0;
  // Index of the ray with the nearest return, -1 without any.
  int nearest_ray = -1;
};

class ContactSensor {
 public:
  // Throws std::invalid_argument naming "contact.FIELD" and the value.
  ContactSensor(const v1::ContactSpec& spec, uint64_t seed);

  int ray_count() const { return static_cast<int>(directions_S_.size()); }
  // Replaces *rays with one ray per direction, from S's origin, in W.
  void Rays(const TrueMotion& motion, std::vector<Ray_W>* rays) const;
  // ranges_m: one per ray of Rays(), nullopt for no return (std::invalid_argument on a
  // size mismatch).
  bool Sample(const TrueMotion& motion, std::span<const std::optional<double>> ranges_m,
              ContactReading* out);

  void ForceDropout(bool on) { error_.ForceDropout(on); }
  void ForceStuck(bool on) { error_.ForceStuck(on); }

 private:
  RigidTransform X_BS_;
  double hull_radius_m_;
  double max_range_m_;
  double ray_half_angle_rad_;
  std::vector<Eigen::Vector3d> directions_S_;
  ErrorModel error_;
};

}  // namespace bathyray
