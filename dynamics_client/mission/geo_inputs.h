// Start poses, waypoints, survey areas and operating areas given in lat/lon
// (GeoPose, GeoPoint fields of scenario.proto and mission.proto), resolved into the NED
// frame W of a georeferenced scene once the server has said where W is.
//
// A scenario file is read before the scene is (only the server reads a raster's CRS),
// so LoadScenarioRun keeps the geographic fields and ValidateRunSetup leaves the checks
// that need their positions (polygon shapes, the mission's lines) for later; RunMission
// (and `dynamics_client run`, before it builds the console) resolves them here and then
// validates the run in full. docs/geodesy.md: "Geographic inputs".
#pragma once

#include <optional>
#include <string>

#include <Eigen/Core>

#include "dynamics_client/mission/run_setup.h"
#include "proto/geodesy.h"

namespace bathyray {

// W of a georeferenced scene and the horizontal extent of its geometry in W.
struct SceneGeo {
  LocalTangentFrame frame;
  Eigen::Vector2d min_NE_m;
  Eigen::Vector2d max_NE_m;
};

// True when any start pose, waypoint, survey corner or polygon vertex, or operating
// area vertex of the run is given in lat/lon.
bool HasGeoInputs(const RunSetup& setup);
bool HasGeoInputs(const v1::MissionSpec& mission);

// Replaces every geographic input by its NED equivalent in the scenario and the
// vehicles (the scenario as flown then holds NED only), then validates the run as
// ValidateRunSetup(source). Throws std::runtime_error "SOURCE: FIELD ..." when scene is
// empty (the scene has no CRS), when a field is given both ways, or when a position is
// outside [-90, 90] x [-180, 180] or off the terrain.
void ResolveGeoInputs(const std::optional<SceneGeo>& scene, const std::string& source, RunSetup* setup);

}  // namespace bathyray
