#pragma once
// Sort-first decomposition: the image cut into a grid of tiles, one per rank.
#include <vector>

#include "core/region.hpp"

namespace cl::decomp {

struct TileGrid {
  int columns = 1;
  int rows = 1;
};

// The factorisation columns × rows = ranks whose tiles are closest to square for this image.
[[nodiscard]] TileGrid chooseTileGrid(int ranks, int width, int height);

// Tile `index` (row-major) of the grid; borders at floor(i·W/columns), so tiles differ by at most
// one pixel and cover the image exactly. Tiles may be empty when ranks outnumber pixels.
[[nodiscard]] Region tileRegion(const TileGrid& grid, int index, int width, int height);

[[nodiscard]] std::vector<Region> tileRegions(int ranks, int width, int height);

}  // namespace cl::decomp
