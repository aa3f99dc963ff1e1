// VRML97 (and Open Inventor) geometry through Coin3D: every shape of the file is
// tessellated by SoCallbackAction's triangle callback and its vertices moved into the
// file's world coordinates by the accumulated model matrix (Transform nodes, scale,
// rotation), as VRML itself places them. Coordinates stay in the file's own y-up frame and
// unit (y_up_frame.h converts).
// Thread safety: serialised internally (Coin's database is global).
#pragma once

#include <string>

#include "render_server/scene/triangle_mesh.h"

namespace bathyray {

// Throws std::runtime_error "FILE:LINE: ..." with Coin's message for a file Coin cannot
// read, and "FILE: no geometry" when no shape gives a triangle.
TriangleMesh ReadVrmlTriangles(const std::string& content, const std::string& file);

}  // namespace bathyray
