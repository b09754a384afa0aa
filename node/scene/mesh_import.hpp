#pragma once
// Meshes from files (OBJ, PLY, glTF and the other formats Assimp reads).
#include <string>

#include "node/scene/mesh.hpp"

namespace cl {

// All triangles of the file, flattened into one mesh (node transforms applied). Throws InputError
// naming `where` (the config location) and the path for a missing, unreadable or empty file, or
// non-finite vertices. Zero-area triangles are dropped.
[[nodiscard]] Mesh importMesh(const std::string& path, const std::string& where);

}  // namespace cl
