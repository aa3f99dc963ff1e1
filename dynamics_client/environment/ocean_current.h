// The ocean current of one run: a constant plus a seeded first-order Gauss-Markov
// process in speed and in direction (NEPTUNE §V; Fossen 2011 §8.3, V_c' + mu V_c = w),
// bounded, scaled by the depth profile. Horizontal, in NED.
//
// Discretisation: the exact one of the Ornstein-Uhlenbeck process over a step h,
//   x_{k+1} = phi x_k + s n_k,   phi = exp(-mu h),   s^2 = sigma^2 (1 - phi^2) / (2 mu),
// (s^2 = sigma^2 h when mu = 0), n_k standard normal, so the stationary variance is
// sigma^2 / (2 mu) for every h. The speed V0 + x is then clamped to its bounds (the
// state is clamped with it, Fossen's saturating integrator). Draws come from SplitMix64
// and Box-Muller (proto/random.h): the same seed gives the same current on every
// platform.
//
// Not thread safe; one per vehicle run. Step allocates nothing.
#pragma once

#include <cstdint>

#include <Eigen/Core>

#include "dynamics_client/environment/environment_model.h"
#include "proto/random.h"

namespace bathyray {

class OceanCurrent {
 public:
  // The model is copied by reference: it must outlive this object. Starts at the mean.
  OceanCurrent(const CurrentModel& model, uint64_t seed);

  // Advances the random processes by dt_s > 0 (throws std::invalid_argument otherwise).
  void Step(double dt_s);

  // Speed (m/s, >= 0) and direction (rad, towards, clockwise from north) at the surface.
  double speed_mps() const { return model_->speed_mps + speed_deviation_mps_; }
  double direction_rad() const { return model_->direction_rad + direction_deviation_rad_; }

  // The current's velocity in W at depth_m (NED z): horizontal, speed times the
  // profile factor at that depth.
  Eigen::Vector3d VelocityAt_W_mps(double depth_m) const;

  // The profile's factor at depth_m (1 without a profile).
  double ProfileFactor(double depth_m) const;

 private:
  const CurrentModel* model_;
  SplitMix64 rng_;
  double speed_deviation_mps_ = 0.0;
  double direction_deviation_rad_ = 0.0;
};

}  // namespace bathyray
