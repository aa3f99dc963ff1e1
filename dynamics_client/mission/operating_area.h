// Operating areas of a scenario (Scenario.areas, scenario.proto): NED polygons the vehicle
// should stay inside (allowed) or out of (forbidden). The browser console draws them and
// logs each crossing.
// Point in polygon: the even-odd crossing rule on the north/east plane (a point exactly
// on an edge may fall either way).
#pragma once

#include <string>

#include "bathyray/v1/scenario.pb.h"

namespace bathyray {

// Throws std::invalid_argument naming `field` ("areas[1].vertices[2].north_m = nan")
// for fewer than 3 vertices, a vertex that is not finite, repeated names, a zero-area
// polygon or two edges that cross.
void ValidateOperatingAreas(const google::protobuf::RepeatedPtrField<v1::OperatingArea>& areas,
                            const std::string& field);

bool AreaContains(const v1::OperatingArea& area, double north_m, double east_m);

// Whether (north, east) breaks the areas: outside every allowed area (when any is given)
// or inside a forbidden one. *which names the area broken (empty when none).
bool BreaksOperatingAreas(const google::protobuf::RepeatedPtrField<v1::OperatingArea>& areas,
                          double north_m, double east_m, std::string* which);

}  // namespace bathyray
