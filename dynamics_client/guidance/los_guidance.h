// Lookahead-based line-of-sight (LOS) guidance for straight legs between waypoints
// (Fossen 2021, Handbook of Marine Craft Hydrodynamics and Motion Control, 2nd ed.,
// §12.3.2, eqs. 12.46-12.56), in the horizontal plane of W (north, east):
//   path angle     pi_p = atan2(y_k+1 - y_k, x_k+1 - x_k)
//   along-track    s = (x - x_k) cos pi_p + (y - y_k) sin pi_p
//   cross-track    e = -(x - x_k) sin pi_p + (y - y_k) cos pi_p   (> 0: right of the leg)
//   desired course chi_d = pi_p - atan(e / Delta),  Delta > 0 the lookahead distance.
// With chi = chi_d exactly, e' = -U e / sqrt(Delta^2 + e^2): e decays monotonically to 0.
// A waypoint counts as reached inside its circle of acceptance
// (x_k+1 - x)^2 + (y_k+1 - y)^2 <= R^2, or once s >= the leg length (the vehicle has
// passed the line through the waypoint perpendicular to the leg).
//
// Pure functions; no heap allocation; thread safe.
#pragma once

#include <Eigen/Core>

namespace bathyray {

struct LosSteering {
  double path_angle_rad = 0.0;
  double along_track_m = 0.0;
  double cross_track_m = 0.0;
  double leg_length_m = 0.0;
  // Horizontal distance from the vehicle to the leg's end.
  double distance_to_end_m = 0.0;
  double desired_course_rad = 0.0;
};

// The leg runs from p_from_NE_m to p_to_NE_m ((north, east), m). A leg shorter than
// 1 mm is steered as a pure pursuit of its end (e = 0). lookahead_m > 0 (not checked).
LosSteering LookaheadLos(const Eigen::Vector2d& p_from_NE_m, const Eigen::Vector2d& p_to_NE_m,
                         const Eigen::Vector2d& p_vehicle_NE_m, double lookahead_m);

// The switching rule above.
bool LegCompleted(const LosSteering& steering, double acceptance_radius_m);

}  // namespace bathyray
