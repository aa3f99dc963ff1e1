// Side-scan coverage on the console's map: per ping, the swath edges at horizontal range
// sqrt(R^2 - a^2) abeam of the vehicle (R the last sample's slant range, a the altitude
// over the bathymetry map), and the area of the quadrilateral between consecutive pings
// (overlap counted twice; a gap of more than 2.5 periods starts a new strip).
//
// Thread safety: none; one SwathCoverage per side-scan, used under ConsoleModel's mutex.
#pragma once

#include "bathyray/v1/console.pb.h"
#include "bathyray/v1/render_service.pb.h"
#include "dynamics_client/ui/bathymetry_map.h"

namespace bathyray {

class SwathCoverage {
 public:
  // One ping at ping_t_s with the vehicle at `truth`. Returns false (and ends the strip)
  // when the swath does not reach the seabed; else fills *segment and adds the area since
  // the previous ping of the strip to *area_m2.
  bool AddPing(double ping_t_s, double period_s, const v1::SideScanResult& ping,
               const v1::TrueState& truth, const BathymetryMap& map, double* area_m2,
               v1::CoverageSegment* segment);

 private:
  bool have_ = false;
  double t_s_ = 0.0;
  v1::PolygonVertex port_, starboard_;
};

}  // namespace bathyray
