#include "node/scene/mesh_import.hpp"

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <assimp/Importer.hpp>
#include <glm/geometric.hpp>

#include <cmath>
#include <filesystem>

#include "core/errors.hpp"

namespace cl {

namespace {

bool finite(const aiVector3D& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

}  // namespace

Mesh importMesh(const std::string& path, const std::string& where) {
  auto fail = [&](const std::string& message) -> InputError {
    return InputError(where + ": " + path + ": " + message);
  };
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw fail("mesh file not found");
  if (!std::filesystem::is_regular_file(path, ec)) throw fail("not a regular file");

  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(
      path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_GenSmoothNormals |
                aiProcess_PreTransformVertices | aiProcess_SortByPType);
  if (scene == nullptr) throw fail(std::string("cannot read mesh: ") + importer.GetErrorString());

  Mesh out;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[m];
    if (!(mesh->mPrimitiveTypes & aiPrimitiveType_TRIANGLE)) continue;
    const auto base = static_cast<std::uint32_t>(out.positions.size());
    for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
      const aiVector3D& p = mesh->mVertices[v];
      if (!finite(p))
        throw fail("vertex " + std::to_string(v) + " of mesh " + std::to_string(m) +
                   " is not finite");
      out.positions.emplace_back(p.x, p.y, p.z);
      glm::vec3 n(0.0f, 1.0f, 0.0f);
      if (mesh->HasNormals() && finite(mesh->mNormals[v])) {
        const glm::vec3 candidate(mesh->mNormals[v].x, mesh->mNormals[v].y, mesh->mNormals[v].z);
        if (glm::length(candidate) > 1e-12f) n = glm::normalize(candidate);
      }
      out.normals.push_back(n);
    }
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices != 3) continue;
      const glm::vec3 a = out.positions[base + face.mIndices[0]];
      const glm::vec3 b = out.positions[base + face.mIndices[1]];
      const glm::vec3 c = out.positions[base + face.mIndices[2]];
      if (glm::length(glm::cross(b - a, c - a)) == 0.0f) continue;  // degenerate
      for (int k = 0; k < 3; ++k) out.indices.push_back(base + face.mIndices[k]);
    }
  }
  if (out.indices.empty()) throw fail("the file contains no (non-degenerate) triangles");
  return out;
}

}  // namespace cl
