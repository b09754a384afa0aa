#pragma once
// Thesis 3.2's majorant grid (groundwork for issue 6): a coarse grid of upper bounds of the
// density, each cell the maximum over the voxels its trilinear footprint can reach — for cell
// [c·s, (c + 1)·s) in stored voxels that is voxels c·s − 1 … (c + 1)·s, since a point in the cell
// interpolates the two voxel centres around it along each axis.
#include <glm/vec3.hpp>

#include <vector>

#include "node/scene/volume.hpp"

namespace cl {

struct MajorantGrid {
  int cellVoxels = 1;      // s: voxels per cell along each axis
  glm::ivec3 cells{0};     // cells along x, y, z
  std::vector<float> max;  // x fastest

  [[nodiscard]] float at(int i, int j, int k) const {
    return max[(static_cast<std::size_t>(k) * cells.y + j) * cells.x + i];
  }
  // The cell holding stored (continuous index) coordinate u, clamped to the grid.
  [[nodiscard]] glm::ivec3 cellOf(const glm::vec3& u) const;
};

[[nodiscard]] MajorantGrid buildMajorantGrid(const DenseVolume& volume, int cellVoxels);

// The cost model for the cell size (configs/README.md, "Volumes"): over a fixed set of random
// chords through the block, each cut where the medium's optical depth reaches 1 (a path's mean
// free path), the expected tentative collisions ∫ m(t) dt with m the cell majorants, and the
// cells the DDA crosses. Woodcock's single majorant is the grid of one cell.
struct MajorantCost {
  int cellVoxels = 0;        // 0: the global majorant (Woodcock)
  double lookups = 0.0;      // expected tentative collisions (density look-ups) per chord
  double cells = 0.0;        // DDA steps per chord
  double mediumDepth = 0.0;  // the medium's own optical depth per chord: the ideal
  [[nodiscard]] double cost(double stepCost) const { return lookups + stepCost * cells; }
};
// `opticalPerVoxel`: σ_t per unit density times the voxel size (optical depth of density 1 over
// one voxel).
[[nodiscard]] MajorantCost majorantCost(const DenseVolume& volume, int cellVoxels,
                                        double opticalPerVoxel);

// A DDA step costs about as much as a density look-up: bench/freepath's times on llvmpipe fit
// t ≈ a·look-ups + b·steps with b/a ≈ 1.0 (README, "Free-path sampling").
inline constexpr double kDdaStepCost = 1.0;

// The cell size among 1, 2, 4, …, 64 voxels with the lowest modelled cost.
[[nodiscard]] int chooseCellVoxels(const DenseVolume& volume, double opticalPerVoxel);

}  // namespace cl
