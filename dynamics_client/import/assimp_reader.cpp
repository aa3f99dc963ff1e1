#include "dynamics_client/import/assimp_reader.h"

#include <filesystem>
#include <stdexcept>

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include "dynamics_client/import/import_limits.h"

namespace bathyray {

TriangleMesh ReadAssimpTriangles(const std::string& content, const std::string& file) {
  CheckImportFileSize(content, file, "the mesh reader (Assimp)");
  std::string hint = std::filesystem::path(file).extension().string();
  if (!hint.empty() && hint[0] == '.') hint = hint.substr(1);
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFileFromMemory(
      content.data(), content.size(),
      aiProcess_Triangulate | aiProcess_PreTransformVertices | aiProcess_JoinIdenticalVertices,
      hint.c_str());
  if (scene == nullptr) {
    throw std::runtime_error(file + ": not a readable mesh: " + importer.GetErrorString());
  }
  TriangleMesh mesh;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* in = scene->mMeshes[m];
    const auto base = static_cast<uint32_t>(mesh.vertices_m.size());
    for (unsigned v = 0; v < in->mNumVertices; ++v) {
      mesh.vertices_m.emplace_back(in->mVertices[v].x, in->mVertices[v].y, in->mVertices[v].z);
    }
    for (unsigned f = 0; f < in->mNumFaces; ++f) {
      const aiFace& face = in->mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines have no surface
      mesh.triangles.push_back(
          {base + face.mIndices[0], base + face.mIndices[1], base + face.mIndices[2]});
    }
  }
  if (mesh.triangles.empty()) throw std::runtime_error(file + ": no triangles");
  return mesh;
}

}  // namespace bathyray
