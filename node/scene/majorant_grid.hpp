#pragma once
// Thesis 3.2's majorant grid: a coarse grid of upper bounds of the
// density, each cell the maximum over the voxels its trilinear footprint can reach — for cell
// [c·s, (c + 1)·s) in stored voxels that is voxels c·s − 1 … (c + 1)·s, since a point in the cell
// interpolates the two voxel centres around it along each axis — and of lower bounds, the minimum
// over the same voxels (decomposition tracking's control, residual ratio tracking's range).
#include <glm/vec3.hpp>

#include <vector>

#include "node/scene/volume.hpp"
#include "node/settings/volume_settings.hpp"

namespace cl {

struct MajorantGrid {
  int cellVoxels = 1;      // s: voxels per cell along each axis
  glm::ivec3 cells{0};     // cells along x, y, z
  std::vector<float> max;  // x fastest
  // Lower bounds, x fastest: the footprint's minimum (equal to `max` where the density is
  // constant over the footprint).
  std::vector<float> min;

  [[nodiscard]] float at(int i, int j, int k) const {
    return max[(static_cast<std::size_t>(k) * cells.y + j) * cells.x + i];
  }
  // The cell holding stored (continuous index) coordinate u, clamped to the grid.
  [[nodiscard]] glm::ivec3 cellOf(const glm::vec3& u) const;
};

[[nodiscard]] MajorantGrid buildMajorantGrid(const DenseVolume& volume, int cellVoxels);

// Runs of cells crossed in one DDA step (an extension of 3.2: empty space, haze and other nearly
// uniform regions cost one step, not one per cell). For cell c, reach[c] = r ≥ 1 is the largest
// radius ≤ `limit` such that over the cube of cells within L∞ distance r − 1 of c (clipped to the
// grid) the spread of the bounds is at most `maxExcess` (density units); majorant[c] is the
// cube's largest majorant, which bounds the density over the whole cube (the cell's own where
// r = 1), minimum[c] its smallest lower bound. The spread, by `spread`: of the majorants (for
// distances: a ray crossing the cube with it meets at most maxExcess × (its σ_t per density) ×
// length more tentative collisions than with the cells' own majorants), or of the density itself,
// largest majorant less smallest lower bound (for residual ratio tracking, whose look-ups grow with
// that range). x fastest, as `max`. Work: three dilations (3 separable passes each) per radius, at
// most limit − 1 radii.
struct MajorantRuns {
  std::vector<float> majorant, reach, minimum;
};
enum class RunSpread { kMajorants, kDensity };
[[nodiscard]] MajorantRuns majorantRuns(const MajorantGrid& grid, int limit, float maxExcess,
                                        RunSpread spread = RunSpread::kMajorants);
// The runs the renderer uses: reach up to reachLimit(), each run at most kRunExcess tentative
// collisions per cell crossed above its cells' own majorants (`opticalPerVoxel` as below).
[[nodiscard]] MajorantRuns rendererRuns(const MajorantGrid& grid, double opticalPerVoxel);

// The reach limit for a grid of `cells` cells: 16, less where the dilations would exceed about
// 4·10⁸ cell visits (1 on the largest grids: no runs).
[[nodiscard]] int reachLimit(std::size_t cells);

// The cost models' fixed random chords through a block: lines through two uniform points, clipped
// to the box of voxel centres, in stored (continuous index) coordinates, direction unit. None where
// that box is a point (a single voxel: a brick that holds no part of the volume gets such a block).
struct ModelChord {
  glm::vec3 origin, direction;
  float length;
};
[[nodiscard]] std::vector<ModelChord> modelChords(const DenseVolume& volume, int count);

// The cost model for the cell size (configs/README.md, "Volumes"): over a fixed set of random
// chords through the block, each cut where the medium's optical depth reaches 1 (a path's mean
// free path), the expected tentative collisions ∫ m(t) dt with m the majorants of the cells — or,
// with `runs`, of the runs (rendererRuns) — the DDA crosses, and the DDA steps: one per cell or
// run. Woodcock's single majorant is the grid of one cell.
struct MajorantCost {
  int cellVoxels = 0;        // 0: the global majorant (Woodcock)
  bool runs = false;         // the DDA crosses runs of cells
  double lookups = 0.0;      // expected tentative collisions (density look-ups) per chord
  double cells = 0.0;        // DDA steps per chord
  double mediumDepth = 0.0;  // the medium's own optical depth per chord: the ideal
  [[nodiscard]] double cost(double stepCost) const { return lookups + stepCost * cells; }
  // At the step cost measured for this kind of walk (kDdaStepCost, kRunStepCost).
  [[nodiscard]] double cost() const;
};
// `opticalPerVoxel`: σ_t per unit density times the voxel size (optical depth of density 1 over
// one voxel).
[[nodiscard]] MajorantCost majorantCost(const DenseVolume& volume, int cellVoxels,
                                        double opticalPerVoxel, bool runs = false);

// A DDA step costs about as much as a density look-up: bench/freepath's times on llvmpipe fit
// t ≈ a·look-ups + b·steps with b/a ≈ 1.0 (bench/README.md, free-path sampling).
inline constexpr double kDdaStepCost = 1.0;

// How many extra tentative collisions per cell crossed a run of cells may cost (majorantRuns):
// below a DDA step's cost, so a run is taken only where it saves work.
inline constexpr double kRunExcess = 0.25 * kDdaStepCost;

// A step of the walk over runs costs more than a plain one (it reads a run's reach and may restart
// the DDA): measured on the default cloud where no run is longer than one cell, the same steps and
// look-ups took 1.2× the plain walk's time (bench/README.md, free-path sampling).
inline constexpr double kRunStepCost = 1.25 * kDdaStepCost;

// The cell sizes a cost model weighs: `cellVoxels` alone if > 0, else 1, 2, 4, …, 64 voxels up to
// the block's longest side.
[[nodiscard]] std::vector<int> candidateCells(const DenseVolume& volume, int cellVoxels);

// The cell size among 1, 2, 4, …, 64 voxels (or `cellVoxels` if > 0) and whether to walk runs
// (`mode` auto: both ways) with the lowest modelled cost; ties go to plain cells, then to the
// larger cell. With the choice come its grid and its walk (the runs, or each cell its own), as
// the renderer uploads them.
struct MajorantChoice {
  int cellVoxels = 1;
  bool runs = false;
  MajorantGrid grid;
  MajorantRuns walk;
};
[[nodiscard]] MajorantChoice chooseMajorant(const DenseVolume& volume, double opticalPerVoxel,
                                            int cellVoxels = 0,
                                            MajorantRunMode mode = MajorantRunMode::kAuto);

}  // namespace cl
