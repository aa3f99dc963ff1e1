#include "dynamics_client/guidance/los_guidance.h"

#include <cmath>

namespace bathyray {

LosSteering LookaheadLos(const Eigen::Vector2d& p_from_NE_m, const Eigen::Vector2d& p_to_NE_m,
                         const Eigen::Vector2d& p_vehicle_NE_m, double lookahead_m) {
  LosSteering out;
  const Eigen::Vector2d leg = p_to_NE_m - p_from_NE_m;
  const Eigen::Vector2d to_end = p_to_NE_m - p_vehicle_NE_m;
  out.leg_length_m = leg.norm();
  out.distance_to_end_m = to_end.norm();
  if (out.leg_length_m < 1e-3) {
    out.path_angle_rad = std::atan2(to_end.y(), to_end.x());
    out.along_track_m = 0.0;
    out.cross_track_m = 0.0;
    out.desired_course_rad = out.path_angle_rad;
    return out;
  }
  out.path_angle_rad = std::atan2(leg.y(), leg.x());
  const double c = std::cos(out.path_angle_rad);
  const double s = std::sin(out.path_angle_rad);
  const Eigen::Vector2d offset = p_vehicle_NE_m - p_from_NE_m;
  out.along_track_m = offset.x() * c + offset.y() * s;
  out.cross_track_m = -offset.x() * s + offset.y() * c;
  out.desired_course_rad = out.path_angle_rad - std::atan(out.cross_track_m / lookahead_m);
  return out;
}

bool LegCompleted(const LosSteering& steering, double acceptance_radius_m) {
  return steering.distance_to_end_m <= acceptance_radius_m ||
         steering.along_track_m >= steering.leg_length_m;
}

}  // namespace bathyray
