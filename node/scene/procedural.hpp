#pragma once
// Built-in primitives, generated in their local frame (see config.hpp for each one's extent).
#include "node/scene/mesh.hpp"
#include "node/settings/settings.hpp"

namespace cl {

[[nodiscard]] Mesh makeBox(const BoxShape& s);
[[nodiscard]] Mesh makePlane(const PlaneShape& s);
[[nodiscard]] Mesh makeSphere(const SphereShape& s);
[[nodiscard]] Mesh makeCylinder(const CylinderShape& s);
[[nodiscard]] Mesh makeArch(const ArchShape& s);
[[nodiscard]] Mesh makeStairs(const StairsShape& s);

// Applies translate · rotate(z·y·x) · scale to positions and the inverse transpose to normals.
void transformMesh(Mesh& mesh, const Transform& t);

}  // namespace cl
