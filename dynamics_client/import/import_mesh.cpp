#include "dynamics_client/import/import_mesh.h"

#include "dynamics_client/import/assimp_reader.h"
#include "dynamics_client/import/vrml_reader.h"
#include "proto/text_scan.h"

namespace bathyray {

TriangleMesh ReadImportMesh(const std::string& content, const std::string& file) {
  const std::string ext = LowercaseExtension(file);
  if (ext == ".wrl" || ext == ".vrml" || ext == ".iv") return ReadVrmlTriangles(content, file);
  return ReadAssimpTriangles(content, file);
}

}  // namespace bathyray
