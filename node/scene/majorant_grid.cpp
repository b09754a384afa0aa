#include "node/scene/majorant_grid.hpp"

#include <glm/common.hpp>
#include <glm/vector_relational.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <tuple>

#include "core/check.hpp"

namespace cl {

glm::ivec3 MajorantGrid::cellOf(const glm::vec3& u) const {
  // Cells start half a voxel below their first voxel centre: cell c covers [c·s − ½, (c+1)·s − ½).
  const glm::ivec3 c(glm::floor((u + 0.5f) / static_cast<float>(cellVoxels)));
  return glm::clamp(c, glm::ivec3(0), cells - 1);
}

MajorantGrid buildMajorantGrid(const DenseVolume& volume, int cellVoxels) {
  CL_CHECK_GE(cellVoxels, 1);
  MajorantGrid g;
  g.cellVoxels = cellVoxels;
  g.cells = (volume.size + cellVoxels - 1) / cellVoxels;
  g.max.assign(static_cast<std::size_t>(g.cells.x) * g.cells.y * g.cells.z, 0.0f);
  g.min.assign(g.max.size(), 0.0f);
  for (int k = 0; k < g.cells.z; ++k)
    for (int j = 0; j < g.cells.y; ++j)
      for (int i = 0; i < g.cells.x; ++i) {
        const glm::ivec3 c(i, j, k);
        const glm::ivec3 lo = glm::max(c * cellVoxels - 1, glm::ivec3(0));
        const glm::ivec3 hi = glm::min((c + 1) * cellVoxels, volume.size - 1);
        float m = 0.0f, n = 1e30f;
        for (int z = lo.z; z <= hi.z; ++z)
          for (int y = lo.y; y <= hi.y; ++y)
            for (int x = lo.x; x <= hi.x; ++x) {
              const float v = volume.at(x, y, z);
              m = std::max(m, v), n = std::min(n, v);
            }
        const std::size_t at = (static_cast<std::size_t>(k) * g.cells.y + j) * g.cells.x + i;
        g.max[at] = m;
        g.min[at] = n;
      }
  return g;
}

namespace {

// One radius-1 min or max dilation of `v` (a grid of n cells) along each axis in turn, clipped.
// The innermost loop runs along x in every pass, so it vectorises.
template <class Op>
void dilate(std::vector<float>& v, glm::ivec3 n, Op op) {
  std::vector<float> tmp(v.size());
  const std::size_t nx = static_cast<std::size_t>(n.x), plane = nx * n.y;
  // Along x: neighbours in the same row.
  for (std::size_t row = 0; row < v.size(); row += nx) {
    const float* in = v.data() + row;
    float* out = tmp.data() + row;
    for (std::size_t i = 0; i < nx; ++i) {
      float x = in[i];
      if (i > 0) x = op(x, in[i - 1]);
      if (i + 1 < nx) x = op(x, in[i + 1]);
      out[i] = x;
    }
  }
  v.swap(tmp);
  // Along y and z: the rows `stride` before and after, whole rows at a time.
  for (const auto& [stride, len, outer] : {std::tuple{nx, n.y, n.z}, std::tuple{plane, n.z, 1}}) {
    const std::size_t block = stride * len;  // one y-z plane (y pass) or the whole grid (z pass)
    for (int o = 0; o < outer; ++o)
      for (int j = 0; j < len; ++j) {
        const std::size_t at = o * block + j * stride;
        const float* in = v.data() + at;
        float* out = tmp.data() + at;
        const float* before = j > 0 ? in - stride : in;
        const float* after = j + 1 < len ? in + stride : in;
        for (std::size_t i = 0; i < stride; ++i) out[i] = op(in[i], op(before[i], after[i]));
      }
    v.swap(tmp);
  }
}

}  // namespace

MajorantRuns majorantRuns(const MajorantGrid& grid, int limit, float maxExcess, RunSpread spread) {
  CL_CHECK_GE(limit, 1);
  CL_CHECK_GE(maxExcess, 0.0f);
  const std::size_t n = grid.max.size();
  MajorantRuns runs{grid.max, std::vector<float>(n, 1.0f), grid.min};
  // The cube's smallest majorant (for the spread of majorants), largest majorant, smallest
  // lower bound.
  std::vector<float> lowMax = spread == RunSpread::kMajorants ? grid.max : std::vector<float>(),
                     hi = grid.max, lowMin = grid.min;
  const std::vector<float>& lo = spread == RunSpread::kMajorants ? lowMax : lowMin;
  std::vector<char> growing(n, 1);
  auto minOp = [](float a, float b) { return std::min(a, b); };
  auto maxOp = [](float a, float b) { return std::max(a, b); };
  for (int radius = 1; radius < limit; ++radius) {
    if (!lowMax.empty()) dilate(lowMax, grid.cells, minOp);
    dilate(hi, grid.cells, maxOp);
    dilate(lowMin, grid.cells, minOp);
    bool any = false;
    for (std::size_t c = 0; c < n; ++c) {
      if (!growing[c]) continue;
      if (hi[c] - lo[c] <= maxExcess) {
        runs.majorant[c] = hi[c];
        runs.minimum[c] = lowMin[c];
        runs.reach[c] = static_cast<float>(radius + 1);
        any = true;
      } else {
        growing[c] = 0;
      }
    }
    if (!any) break;
  }
  return runs;
}

MajorantRuns rendererRuns(const MajorantGrid& grid, double opticalPerVoxel) {
  const double opticalPerCell = opticalPerVoxel * grid.cellVoxels;
  const float maxExcess =
      opticalPerCell > 0.0 ? static_cast<float>(kRunExcess / opticalPerCell) : 0.0f;
  return majorantRuns(grid, reachLimit(grid.max.size()), maxExcess);
}

int reachLimit(std::size_t cells) {
  // Each radius: 9 passes over the grid.
  const double radii = 4e8 / (9.0 * static_cast<double>(std::max<std::size_t>(cells, 1)));
  return static_cast<int>(std::clamp(1.0 + radii, 1.0, 16.0));
}

std::vector<ModelChord> modelChords(const DenseVolume& volume, int count) {
  if (glm::all(glm::lessThanEqual(volume.size, glm::ivec3(1)))) return {};
  std::uint64_t state = 0x9e3779b97f4a7c15ull;
  auto uniform = [&] {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<float>(state >> 40) / 16777216.0f;
  };
  const glm::vec3 hi = glm::vec3(volume.size - 1);
  std::vector<ModelChord> out;
  while (static_cast<int>(out.size()) < count) {
    const glm::vec3 a(uniform() * hi.x, uniform() * hi.y, uniform() * hi.z);
    const glm::vec3 b(uniform() * hi.x, uniform() * hi.y, uniform() * hi.z);
    const glm::vec3 d = b - a;
    const float len = std::sqrt(d.x * d.x + d.y * d.y + d.z * d.z);
    if (len < 1e-3f) continue;
    const glm::vec3 dir = d / len;
    float t0 = -1e30f, t1 = 1e30f;
    for (int k = 0; k < 3; ++k) {
      if (std::abs(dir[k]) < 1e-8f) continue;
      float ta = (0.0f - a[k]) / dir[k], tb = (hi[k] - a[k]) / dir[k];
      if (ta > tb) std::swap(ta, tb);
      t0 = std::max(t0, ta), t1 = std::min(t1, tb);
    }
    if (t1 > t0) out.push_back({a + t0 * dir, dir, t1 - t0});
  }
  return out;
}

double MajorantCost::cost() const {
  return cost(runs ? kRunStepCost : kDdaStepCost);
}

namespace {

// The walk over plain cells: each cell a run of its own.
MajorantRuns plainWalk(const MajorantGrid& grid) {
  return {grid.max, std::vector<float>(grid.max.size(), 1.0f), grid.min};
}

// The model's figures for walking `grid` by `walk` (majorantCost).
MajorantCost walkCost(const DenseVolume& volume, const MajorantGrid& grid, const MajorantRuns& walk,
                      double opticalPerVoxel) {
  MajorantCost c;
  const std::vector<ModelChord> set = modelChords(volume, 256);
  if (set.empty()) return c;      // nothing to cross: every choice costs nothing
  constexpr float kStep = 0.25f;  // voxels
  for (const ModelChord& ch : set) {
    double tau = 0.0, lookups = 0.0;
    // The run the walk is in: the cube [lo, hi] of cells and its majorant.
    glm::ivec3 lo(1), hi(0);
    float m = 0.0f;
    int steps = 0;
    for (float t = 0.5f * kStep; t < ch.length && tau < 1.0; t += kStep) {
      const glm::vec3 u = ch.origin + t * ch.direction;
      tau += volume.trilinearStored(u) * kStep * opticalPerVoxel;
      const glm::ivec3 cell = grid.cellOf(u);
      if (glm::any(glm::lessThan(cell, lo)) || glm::any(glm::greaterThan(cell, hi))) {
        const std::size_t at =
            (static_cast<std::size_t>(cell.z) * grid.cells.y + cell.y) * grid.cells.x + cell.x;
        const int r = static_cast<int>(walk.reach[at]) - 1;
        lo = cell - r, hi = cell + r, m = walk.majorant[at];
        ++steps;
      }
      lookups += m * kStep * opticalPerVoxel;
    }
    c.lookups += lookups, c.cells += steps, c.mediumDepth += tau;
  }
  const double n = static_cast<double>(set.size());
  c.lookups /= n, c.cells /= n, c.mediumDepth /= n;
  return c;
}

}  // namespace

MajorantCost majorantCost(const DenseVolume& volume, int cellVoxels, double opticalPerVoxel,
                          bool runs) {
  const int s =
      cellVoxels > 0 ? cellVoxels : std::max({volume.size.x, volume.size.y, volume.size.z});
  const MajorantGrid grid = buildMajorantGrid(volume, s);
  runs = runs && cellVoxels > 0;
  MajorantCost c = walkCost(
      volume, grid, runs ? rendererRuns(grid, opticalPerVoxel) : plainWalk(grid), opticalPerVoxel);
  c.cellVoxels = cellVoxels;
  c.runs = runs;
  return c;
}

std::vector<int> candidateCells(const DenseVolume& volume, int cellVoxels) {
  if (cellVoxels > 0) return {cellVoxels};
  std::vector<int> cells;
  const int largest = std::max({volume.size.x, volume.size.y, volume.size.z});
  for (int s = 1; s <= 64 && s <= largest; s *= 2) cells.push_back(s);
  return cells;
}

MajorantChoice chooseMajorant(const DenseVolume& volume, double opticalPerVoxel, int cellVoxels,
                              MajorantRunMode mode) {
  const std::vector<int> cells = candidateCells(volume, cellVoxels);
  std::vector<bool> walks;
  if (mode != MajorantRunMode::kOn) walks.push_back(false);
  if (mode != MajorantRunMode::kOff) walks.push_back(true);
  const bool model = cells.size() * walks.size() > 1;  // a fixed cell and walk needs no model
  MajorantChoice best;
  double bestCost = 1e300;
  for (int cell : cells) {
    const MajorantGrid grid = buildMajorantGrid(volume, cell);
    for (bool runs : walks) {
      MajorantRuns walk = runs ? rendererRuns(grid, opticalPerVoxel) : plainWalk(grid);
      MajorantCost c;
      if (model) c = walkCost(volume, grid, walk, opticalPerVoxel);
      c.runs = runs;
      const double cost = c.cost();
      // Ties go to plain cells (they step faster), then to the larger cell (less memory; a
      // uniform medium costs the same at any cell size).
      const bool tieWins = !runs || best.runs;
      const bool better =
          tieWins ? cost <= bestCost * (1.0 + 1e-9) : cost < bestCost * (1.0 - 1e-9);
      if (better) bestCost = std::min(cost, bestCost), best = {cell, runs, grid, std::move(walk)};
    }
  }
  return best;
}

}  // namespace cl
