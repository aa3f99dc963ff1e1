// The parts of a ConsoleDescription that come from the run's setup and vehicle: the map's
// extent and operating areas, the planned path, and each interface's fields with their
// units (navigation, a sensor's CSV columns or rendered counters, thrusters and fins with
// their limits, mission, faults). Which interfaces exist and their order is ConsoleModel's.
//
// Thread safety: pure functions of their arguments.
#pragma once

#include <string>
#include <string_view>

#include "bathyray/v1/console.pb.h"
#include "dynamics_client/control/control_hook.h"
#include "dynamics_client/mission/run_setup.h"
#include "dynamics_client/ui/bathymetry_map.h"

namespace bathyray {

// Extent and depth range of the map, and the scenario's operating areas.
void DescribeMap(const BathymetryMap& map, const v1::Scenario& scenario, v1::ConsoleMap* out);

// Replaces out's planned path: the start position, then the mission's waypoints. Returns
// why the waypoints are missing ("" when there are none or all are there).
std::string DescribePlannedPath(const VehicleSetup& vehicle, const ControlVehicleInfo& info,
                                v1::ConsoleMap* out);

// The oneof field name of the sensor's spec ("dvl", "side_scan", ...), "" when unset.
std::string SensorTypeName(const v1::SensorConfig& config);
// Echo sounder, side-scan, multibeam and camera are rendered; the rest are internal.
bool IsRenderedSensor(const v1::SensorConfig& config);

// Fields of one interface, appended to out.
void AddNavigationFields(v1::ConsoleInterface* out);
void AddRenderedSensorFields(v1::ConsoleInterface* out);  // frames, late, failed
// An internal sensor's CSV columns after t_s and valid, with units from their names.
void AddReadingFields(std::string_view csv_header, v1::ConsoleInterface* out);
void AddThrusterFields(const VehicleModel& model, v1::ConsoleInterface* out);
void AddFinFields(const VehicleModel& model, v1::ConsoleInterface* out);
void AddMissionFields(v1::ConsoleInterface* out);  // distance_m, coverage_m2, remaining_s
void AddFaultFields(v1::ConsoleInterface* out);    // active

}  // namespace bathyray
