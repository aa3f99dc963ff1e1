// Meshes in the formats Assimp reads (MilkShape .ms3d for SubSim's models, .3ds, .x,
// .dae, .stl, ...): every mesh of the file, triangulated, with its node transforms
// applied (aiProcess_PreTransformVertices), in the file's own frame and unit.
// Thread safety: one Assimp::Importer per call; safe to call concurrently.
#pragma once

#include <string>

#include "render_server/scene/triangle_mesh.h"

namespace bathyray {

// file names the format by its extension. Throws std::runtime_error "FILE: ..." with
// Assimp's message for a file it cannot read, and "FILE: no triangles" when it has none.
TriangleMesh ReadAssimpTriangles(const std::string& content, const std::string& file);

}  // namespace bathyray
