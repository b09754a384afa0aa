#include "node/scene/majorant_grid.hpp"

#include <glm/common.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "mpi/check.hpp"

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
  for (int k = 0; k < g.cells.z; ++k)
    for (int j = 0; j < g.cells.y; ++j)
      for (int i = 0; i < g.cells.x; ++i) {
        const glm::ivec3 c(i, j, k);
        const glm::ivec3 lo = glm::max(c * cellVoxels - 1, glm::ivec3(0));
        const glm::ivec3 hi = glm::min((c + 1) * cellVoxels, volume.size - 1);
        float m = 0.0f;
        for (int z = lo.z; z <= hi.z; ++z)
          for (int y = lo.y; y <= hi.y; ++y)
            for (int x = lo.x; x <= hi.x; ++x) m = std::max(m, volume.at(x, y, z));
        g.max[(static_cast<std::size_t>(k) * g.cells.y + j) * g.cells.x + i] = m;
      }
  return g;
}

namespace {

struct Chord {
  glm::vec3 origin, direction;  // stored (continuous index) coordinates, direction unit
  float length;
};

// Fixed random chords through the block: lines through two uniform points, clipped to the box of
// voxel centres.
std::vector<Chord> chords(const DenseVolume& volume, int count) {
  std::uint64_t state = 0x9e3779b97f4a7c15ull;
  auto uniform = [&] {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<float>(state >> 40) / 16777216.0f;
  };
  const glm::vec3 hi = glm::vec3(volume.size - 1);
  std::vector<Chord> out;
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

}  // namespace

MajorantCost majorantCost(const DenseVolume& volume, int cellVoxels, double opticalPerVoxel) {
  MajorantCost c;
  c.cellVoxels = cellVoxels;
  const int s =
      cellVoxels > 0 ? cellVoxels : std::max({volume.size.x, volume.size.y, volume.size.z});
  const MajorantGrid grid = buildMajorantGrid(volume, s);
  const std::vector<Chord> set = chords(volume, 256);
  constexpr float kStep = 0.25f;  // voxels
  for (const Chord& ch : set) {
    double tau = 0.0, lookups = 0.0;
    glm::ivec3 last(-1);
    int cells = 0;
    for (float t = 0.5f * kStep; t < ch.length && tau < 1.0; t += kStep) {
      const glm::vec3 u = ch.origin + t * ch.direction;
      tau += volume.trilinearStored(u) * kStep * opticalPerVoxel;
      const glm::ivec3 cell = grid.cellOf(u);
      lookups += grid.at(cell.x, cell.y, cell.z) * kStep * opticalPerVoxel;
      if (cell != last) ++cells, last = cell;
    }
    c.lookups += lookups, c.cells += cells, c.mediumDepth += tau;
  }
  const double n = static_cast<double>(set.size());
  c.lookups /= n, c.cells /= n, c.mediumDepth /= n;
  return c;
}

int chooseCellVoxels(const DenseVolume& volume, double opticalPerVoxel) {
  int best = 1;
  double bestCost = 1e300;
  const int largest = std::max({volume.size.x, volume.size.y, volume.size.z});
  for (int s = 1; s <= 64 && s <= largest; s *= 2) {
    const double cost = majorantCost(volume, s, opticalPerVoxel).cost(kDdaStepCost);
    if (cost < bestCost) bestCost = cost, best = s;
  }
  return best;
}

}  // namespace cl
