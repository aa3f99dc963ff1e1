// Reader for scattered soundings (.xyz, .csv): one "easting northing elevation" point per
// line, metres, elevation positive up; separated by whitespace and/or commas; '#' starts
// a comment; blank lines are skipped. The points are triangulated by a 2-D Delaunay
// triangulation in the horizontal plane, so the surface spans their convex hull.
// Thread safety: pure function.
#pragma once

#include <string_view>

#include "render_server/scene/elevation_grid.h"
#include "render_server/scene/triangle_mesh.h"

namespace bathyray {

// Terrain mesh in W (NED): one vertex per distinct sounding, in file order, at
// x = northing - origin_northing_m, y = easting - origin_easting_m, z = -elevation;
// triangle normals (v1 - v0) x (v2 - v0) point up (negative z). A sounding repeated with
// the same elevation is kept once. file_name is only used in error messages.
// Throws SceneError (with the line where one applies) for: a line without exactly three
// values, a non-numeric or non-finite value, a sounding that lies beyond the float range
// of vertex coordinates (about 3.4e38 m) from the scene origin, two soundings at the same horizontal
// position with different elevations (naming both lines), fewer than 3 distinct
// soundings (an empty file), all soundings on one line.
TriangleMesh TriangulateXyzSoundings(std::string_view content, std::string_view file_name,
                                     const GridPlacement& placement);

}  // namespace bathyray
