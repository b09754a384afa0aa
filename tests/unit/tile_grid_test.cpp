// Sort-first tiles: for any rank count and image size they cover the image exactly once.
#include <gtest/gtest.h>

#include <vector>

#include "decomp/tile_grid.hpp"

namespace cl::decomp {
namespace {

TEST(TileGrid, CoversEveryPixelExactlyOnce) {
  for (int ranks : {1, 2, 3, 4, 5, 6, 7, 8, 12, 16, 31}) {
    for (auto [w, h] : {std::pair{1, 1}, {203, 157}, {257, 129}, {800, 450}, {3, 1000}}) {
      std::vector<int> hits(static_cast<std::size_t>(w) * h, 0);
      const auto tiles = tileRegions(ranks, w, h);
      ASSERT_EQ(static_cast<int>(tiles.size()), ranks);
      for (const Region& t : tiles)
        for (int y = t.y; y < t.y + t.height; ++y)
          for (int x = t.x; x < t.x + t.width; ++x) ++hits[static_cast<std::size_t>(y) * w + x];
      for (int v : hits) ASSERT_EQ(v, 1) << ranks << " ranks, " << w << "x" << h;
    }
  }
}

TEST(TileGrid, PrefersSquareTiles) {
  EXPECT_EQ(chooseTileGrid(4, 800, 800).columns, 2);
  EXPECT_EQ(chooseTileGrid(4, 1600, 400).columns, 4);
  EXPECT_EQ(chooseTileGrid(6, 900, 600).columns, 3);
  EXPECT_EQ(chooseTileGrid(7, 800, 450).columns, 7);  // a prime: strips
}

TEST(TileGrid, TilesDifferByAtMostOnePixel) {
  const auto tiles = tileRegions(3, 203, 157);
  int lo = 1 << 30, hi = 0;
  for (const Region& t : tiles) {
    lo = std::min(lo, t.width);
    hi = std::max(hi, t.width);
  }
  EXPECT_LE(hi - lo, 1);
}

}  // namespace
}  // namespace cl::decomp
