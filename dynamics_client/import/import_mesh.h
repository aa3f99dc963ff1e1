// One entry for the geometry files NEPTUNE and SubSim name: VRML97 / Open Inventor
// (.wrl, .vrml, .iv) through Coin3D (vrml_reader.h), every other format through Assimp
// (assimp_reader.h: .ms3d, .3ds, .obj, .stl, .dae, ...). Coordinates as in the file.
#pragma once

#include <string>

#include "render_server/scene/triangle_mesh.h"

namespace bathyray {

// Throws std::runtime_error "FILE[:LINE]: ..." when the chosen reader fails.
TriangleMesh ReadImportMesh(const std::string& content, const std::string& file);

}  // namespace bathyray
