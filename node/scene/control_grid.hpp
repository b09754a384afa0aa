#pragma once
// Residual ratio tracking's control (Novák, Selle & Jarosz 2014) on a grid of cells: per cell a
// constant control extinction σ_c, whose optical depth along a ray is integrated exactly (it is
// piecewise constant), and a bound r on the residual |σ − σ_c| over the cell, which sets the rate
// at which ratio tracking samples the residual: λ = k·r. Transmittance is then
//   T = exp(−∫σ_c) · Π (1 − (σ(x_i) − σ_c) / λ)   over a Poisson process of rate λ,
// unbiased for any positive rate; its second moment is T²·exp(∫(σ − σ_c)²/λ), so a control near
// the density and a rate that follows the residual make it nearly exact. σ_c is the midpoint of
// the cell's bounds (MajorantGrid's min and max over the trilinear footprint) and r half their
// spread: every factor lies in [1 − 1/k, 1 + 1/k]. With runs, a cube of cells whose density spread
// is small is crossed in one step under the cube's bounds (majorantRuns, RunSpread::kDensity).
#include <glm/vec3.hpp>

#include <vector>

#include "node/scene/majorant_grid.hpp"
#include "node/scene/volume.hpp"
#include "node/settings/volume_settings.hpp"

namespace cl {

struct ControlGrid {
  int cellVoxels = 1;
  glm::ivec3 cells{0};
  bool runs = false;
  float rate = 1.0f;  // k: samples per unit optical depth of the residual bound
  // Per cell, x fastest (density units): the control, the residual bound, the reach of its run.
  std::vector<float> control, residual, reach;
};

// The grid of `cellVoxels`-voxel cells, with runs (each at most `kRunExcess` extra look-ups per
// cell crossed at rate `rate`) or without.
[[nodiscard]] ControlGrid buildControlGrid(const DenseVolume& volume, int cellVoxels, bool runs,
                                           float rate, double opticalPerVoxel);

// The model of residual ratio tracking along the cost models' chords (modelChords), each followed
// until the medium's optical depth reaches 3 (Russian roulette ends most estimates soon after
// T < 0.1): the expected look-ups k·∫r and DDA steps, and the estimate's variance
// T²·(exp(∫(σ − σ_c)²/λ) − 1) from the medium's own density along the chord.
struct TransmittanceCost {
  int cellVoxels = 0;
  bool runs = false;
  float rate = 1.0f;
  double lookups = 0.0, cells = 0.0;  // per chord
  double variance = 0.0;              // per chord, mean
  [[nodiscard]] double cost() const;  // look-ups + DDA steps at their measured step cost
  // Variance × cost: the inverse of the efficiency the choice maximises.
  [[nodiscard]] double inefficiency() const { return variance * cost(); }
};
[[nodiscard]] TransmittanceCost transmittanceCost(const DenseVolume& volume,
                                                  const ControlGrid& grid, double opticalPerVoxel);

// The cell size (1, 2, 4, …, 64 voxels, or `cellVoxels` if > 0), the walk (`mode`) and the rate
// (1, 2, 4, 8, 16, or `rate` if > 0) of lowest modelled variance × cost; a rate is taken only if
// it beats the next lower one by more than 10 % (a higher rate costs every estimate more look-ups
// for a gain in efficiency that flattens out: variance × cost tends to (∫|σ − σ_c|²/r)·∫r).
[[nodiscard]] ControlGrid chooseControl(const DenseVolume& volume, double opticalPerVoxel,
                                        int cellVoxels = 0,
                                        MajorantRunMode mode = MajorantRunMode::kAuto,
                                        float rate = 0.0f);

// Unbiased raymarching's control grid (shaders/common/freepath.glsl, VOLUME_TRANSMITTANCE 3): it
// reads σ on a jittered lattice of `stepVoxels` only in cells where σ is not constant (residual
// bound > 0), twice (two independent estimates of τ). The estimate's variance is the lattice
// quadrature's, the same at every cell size, so the cell (1 … 64 voxels, or `cellVoxels` if > 0)
// is the one of lowest modelled cost along the model's whole chords: 2 × the lattice points in
// non-constant cells + DDA steps at kDdaStepCost; ties go to the larger cell. Plain cells only.
[[nodiscard]] ControlGrid chooseRaymarchControl(const DenseVolume& volume, double stepVoxels,
                                                int cellVoxels = 0);
[[nodiscard]] double raymarchControlCost(const DenseVolume& volume, const ControlGrid& grid,
                                         double stepVoxels);

}  // namespace cl
