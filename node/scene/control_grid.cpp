#include "node/scene/control_grid.hpp"

#include <glm/vector_relational.hpp>

#include <algorithm>
#include <cmath>

#include "core/check.hpp"

namespace cl {

namespace {

ControlGrid fromBounds(const MajorantGrid& bounds, const MajorantRuns& walk, bool runs,
                       float rate) {
  ControlGrid g;
  g.cellVoxels = bounds.cellVoxels;
  g.cells = bounds.cells;
  g.runs = runs;
  g.rate = rate;
  const std::size_t n = bounds.max.size();
  g.control.resize(n), g.residual.resize(n);
  for (std::size_t c = 0; c < n; ++c) {
    const float hi = walk.majorant[c], lo = std::min(walk.minimum[c], hi);
    g.control[c] = 0.5f * (hi + lo);
    g.residual[c] = 0.5f * (hi - lo);
  }
  g.reach = walk.reach;
  return g;
}

// The largest spread of density a run may have: its residual bound (half the spread) at rate k
// costs k·r look-ups per unit optical depth, at most kRunExcess per cell crossed.
float runExcess(int cellVoxels, float rate, double opticalPerVoxel) {
  const double opticalPerCell = opticalPerVoxel * cellVoxels;
  return opticalPerCell > 0.0 ? static_cast<float>(2.0 * kRunExcess / (rate * opticalPerCell))
                              : 0.0f;
}

ControlGrid fromMajorants(const MajorantGrid& bounds, bool runs, float rate,
                          double opticalPerVoxel) {
  const MajorantRuns walk =
      runs ? majorantRuns(bounds, reachLimit(bounds.max.size()),
                          runExcess(bounds.cellVoxels, rate, opticalPerVoxel), RunSpread::kDensity)
           : MajorantRuns{bounds.max, std::vector<float>(bounds.max.size(), 1.0f), bounds.min};
  return fromBounds(bounds, walk, runs, rate);
}

// The density along the model's chords, sampled every kStep voxels until the medium's optical
// depth reaches kDepth.
constexpr float kStep = 0.25f;
constexpr double kDepth = 3.0;

struct ChordSamples {
  std::vector<glm::vec3> at;  // stored coordinates
  std::vector<float> density;
};

std::vector<ChordSamples> sampleChords(const DenseVolume& volume, double opticalPerVoxel) {
  std::vector<ChordSamples> out;
  for (const ModelChord& ch : modelChords(volume, 256)) {
    ChordSamples s;
    double tau = 0.0;
    for (float t = 0.5f * kStep; t < ch.length && tau < kDepth; t += kStep) {
      const glm::vec3 u = ch.origin + t * ch.direction;
      const float sigma = volume.trilinearStored(u);
      s.at.push_back(u), s.density.push_back(sigma);
      tau += sigma * kStep * opticalPerVoxel;
    }
    out.push_back(std::move(s));
  }
  return out;
}

TransmittanceCost modelCost(const std::vector<ChordSamples>& chords, const ControlGrid& grid,
                            double opticalPerVoxel) {
  TransmittanceCost c;
  c.cellVoxels = grid.cellVoxels;
  c.runs = grid.runs;
  c.rate = grid.rate;
  if (chords.empty()) return c;
  const double k = grid.rate, dt = kStep * opticalPerVoxel;
  MajorantGrid cellsOnly;  // for cellOf
  cellsOnly.cellVoxels = grid.cellVoxels;
  cellsOnly.cells = grid.cells;
  for (const ChordSamples& ch : chords) {
    glm::ivec3 lo(1), hi(0);
    double control = 0.0, residual = 0.0, tau = 0.0, exponent = 0.0, lookups = 0.0;
    int steps = 0;
    for (std::size_t i = 0; i < ch.at.size(); ++i) {
      const glm::ivec3 cell = cellsOnly.cellOf(ch.at[i]);
      if (glm::any(glm::lessThan(cell, lo)) || glm::any(glm::greaterThan(cell, hi))) {
        const std::size_t at =
            (static_cast<std::size_t>(cell.z) * grid.cells.y + cell.y) * grid.cells.x + cell.x;
        const int r = static_cast<int>(grid.reach[at]) - 1;
        lo = cell - r, hi = cell + r;
        control = grid.control[at], residual = grid.residual[at];
        ++steps;
      }
      const double mu = ch.density[i] - control;
      if (residual > 0.0) exponent += mu * mu / (k * residual) * dt;
      lookups += k * residual * dt;
      tau += ch.density[i] * dt;
    }
    c.lookups += lookups, c.cells += steps;
    c.variance += std::exp(-2.0 * tau) * std::expm1(std::min(exponent, 50.0));
  }
  const double n = static_cast<double>(chords.size());
  c.lookups /= n, c.cells /= n, c.variance /= n;
  return c;
}

}  // namespace

double TransmittanceCost::cost() const {
  return lookups + (runs ? kRunStepCost : kDdaStepCost) * cells;
}

ControlGrid buildControlGrid(const DenseVolume& volume, int cellVoxels, bool runs, float rate,
                             double opticalPerVoxel) {
  CL_CHECK_OP(rate, >, 0.0f);
  return fromMajorants(buildMajorantGrid(volume, cellVoxels), runs, rate, opticalPerVoxel);
}

TransmittanceCost transmittanceCost(const DenseVolume& volume, const ControlGrid& grid,
                                    double opticalPerVoxel) {
  return modelCost(sampleChords(volume, opticalPerVoxel), grid, opticalPerVoxel);
}

ControlGrid chooseControl(const DenseVolume& volume, double opticalPerVoxel, int cellVoxels,
                          MajorantRunMode mode, float rate) {
  const std::vector<int> cells = candidateCells(volume, cellVoxels);
  std::vector<float> rates;
  if (rate > 0.0f) {
    rates.push_back(rate);
  } else {
    for (float k = 1.0f; k <= 16.0f; k *= 2.0f) rates.push_back(k);
  }
  const std::vector<ChordSamples> chords = sampleChords(volume, opticalPerVoxel);
  ControlGrid best;
  double bestScore = 1e300;
  for (int cell : cells) {
    const MajorantGrid bounds = buildMajorantGrid(volume, cell);
    // The rate on plain cells: each doubling kept only if it gains more than 10 %.
    float k = rates.front();
    double score =
        modelCost(chords, fromMajorants(bounds, false, k, opticalPerVoxel), opticalPerVoxel)
            .inefficiency();
    for (std::size_t i = 1; i < rates.size(); ++i) {
      const double s = modelCost(chords, fromMajorants(bounds, false, rates[i], opticalPerVoxel),
                                 opticalPerVoxel)
                           .inefficiency();
      if (s >= 0.9 * score) break;
      k = rates[i], score = s;
    }
    std::vector<bool> walks;
    if (mode != MajorantRunMode::kOn) walks.push_back(false);
    if (mode != MajorantRunMode::kOff) walks.push_back(true);
    for (bool runs : walks) {
      ControlGrid g = fromMajorants(bounds, runs, k, opticalPerVoxel);
      const double s = runs ? modelCost(chords, g, opticalPerVoxel).inefficiency() : score;
      // Ties go to plain cells (they step faster), then to the larger cell (less memory).
      const bool tieWins = !runs || best.runs;
      if (tieWins ? s <= bestScore * (1.0 + 1e-9) : s < bestScore * (1.0 - 1e-9)) {
        bestScore = std::min(s, bestScore);
        best = std::move(g);
      }
    }
  }
  return best;
}

namespace {

// raymarchControlCost over a given set of chords.
double raymarchCost(const std::vector<ModelChord>& set, const ControlGrid& grid,
                    double stepVoxels) {
  if (set.empty()) return 0.0;
  MajorantGrid cellsOnly;  // for cellOf
  cellsOnly.cellVoxels = grid.cellVoxels;
  cellsOnly.cells = grid.cells;
  double cost = 0.0;
  for (const ModelChord& ch : set) {
    glm::ivec3 last(-1);
    for (float t = 0.5f * kStep; t < ch.length; t += kStep) {
      const glm::ivec3 cell = cellsOnly.cellOf(ch.origin + t * ch.direction);
      const std::size_t at =
          (static_cast<std::size_t>(cell.z) * grid.cells.y + cell.y) * grid.cells.x + cell.x;
      if (cell != last) cost += kDdaStepCost, last = cell;
      if (grid.residual[at] > 0.0f) cost += 2.0 * kStep / stepVoxels;
    }
  }
  return cost / static_cast<double>(set.size());
}

}  // namespace

double raymarchControlCost(const DenseVolume& volume, const ControlGrid& grid, double stepVoxels) {
  return raymarchCost(modelChords(volume, 256), grid, stepVoxels);
}

ControlGrid chooseRaymarchControl(const DenseVolume& volume, double stepVoxels, int cellVoxels) {
  const std::vector<int> cells = candidateCells(volume, cellVoxels);
  const std::vector<ModelChord> chords =
      cells.size() > 1 ? modelChords(volume, 256) : std::vector<ModelChord>();
  ControlGrid best;
  double bestCost = 1e300;
  for (int cell : cells) {
    ControlGrid g = fromMajorants(buildMajorantGrid(volume, cell), false, 1.0f, 0.0);
    const double cost = raymarchCost(chords, g, stepVoxels);
    if (cost <= bestCost * (1.0 + 1e-9)) bestCost = std::min(cost, bestCost), best = std::move(g);
  }
  return best;
}

}  // namespace cl
