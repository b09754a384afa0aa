#include "decomp/tile_grid.hpp"

#include <algorithm>
#include <cstdint>
#include <limits>

#include "core/check.hpp"

namespace cl::decomp {

TileGrid chooseTileGrid(int ranks, int width, int height) {
  CL_CHECK_GE(ranks, 1);
  TileGrid best{ranks, 1};
  double bestScore = std::numeric_limits<double>::infinity();
  for (int columns = 1; columns <= ranks; ++columns) {
    if (ranks % columns != 0) continue;
    const int rows = ranks / columns;
    const double tw = std::max(1.0, static_cast<double>(width) / columns);
    const double th = std::max(1.0, static_cast<double>(height) / rows);
    const double score = std::max(tw / th, th / tw);  // 1 for square tiles
    if (score < bestScore) {
      bestScore = score;
      best = {columns, rows};
    }
  }
  return best;
}

Region tileRegion(const TileGrid& grid, int index, int width, int height) {
  CL_CHECK_LT(index, grid.columns * grid.rows);
  const int column = index % grid.columns;
  const int row = index / grid.columns;
  auto cut = [](int i, int n, int extent) {
    return static_cast<int>(static_cast<std::int64_t>(i) * extent / n);
  };
  const int x0 = cut(column, grid.columns, width), x1 = cut(column + 1, grid.columns, width);
  const int y0 = cut(row, grid.rows, height), y1 = cut(row + 1, grid.rows, height);
  return {x0, y0, x1 - x0, y1 - y0};
}

std::vector<Region> tileRegions(int ranks, int width, int height) {
  const TileGrid grid = chooseTileGrid(ranks, width, height);
  std::vector<Region> out;
  out.reserve(ranks);
  for (int i = 0; i < ranks; ++i) out.push_back(tileRegion(grid, i, width, height));
  return out;
}

}  // namespace cl::decomp
