#include "dynamics_client/ui/console_coverage.h"

#include <algorithm>
#include <cmath>

namespace bathyray {

bool SwathCoverage::AddPing(double ping_t_s, double period_s, const v1::SideScanResult& ping,
                            const v1::TrueState& truth, const BathymetryMap& map, double* area_m2,
                            v1::CoverageSegment* segment) {
  const double range_m = ping.sample_spacing_m() * std::max(ping.port_size(), ping.starboard_size());
  const double seabed_m = map.DepthAt(truth.x_m(), truth.y_m());
  const double altitude_m = seabed_m - truth.z_m();
  if (!(altitude_m > 0.0) || !(range_m > altitude_m)) {
    have_ = false;
    return false;
  }
  const double half_m = std::sqrt(range_m * range_m - altitude_m * altitude_m);
  const double yaw = truth.yaw_rad();
  v1::PolygonVertex port, starboard;
  // Port is body -y: heading - 90 degrees.
  port.set_north_m(truth.x_m() + half_m * std::sin(yaw));
  port.set_east_m(truth.y_m() - half_m * std::cos(yaw));
  starboard.set_north_m(truth.x_m() - half_m * std::sin(yaw));
  starboard.set_east_m(truth.y_m() + half_m * std::cos(yaw));
  if (have_ && ping_t_s - t_s_ <= 2.5 * period_s + 1e-9) {
    // Shoelace area of the quadrilateral port0, starboard0, starboard1, port1.
    const v1::PolygonVertex* q[4] = {&port_, &starboard_, &starboard, &port};
    double twice = 0.0;
    for (int i = 0; i < 4; ++i) {
      const v1::PolygonVertex& a = *q[i];
      const v1::PolygonVertex& b = *q[(i + 1) % 4];
      twice += a.north_m() * b.east_m() - b.north_m() * a.east_m();
    }
    *area_m2 += 0.5 * std::abs(twice);
  }
  have_ = true;
  t_s_ = ping_t_s;
  port_ = port;
  starboard_ = starboard;
  segment->set_t_s(ping_t_s);
  *segment->mutable_port() = port;
  *segment->mutable_starboard() = starboard;
  return true;
}

}  // namespace bathyray
