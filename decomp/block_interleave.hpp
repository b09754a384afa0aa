#pragma once
// Work dealt to ranks in square blocks of pixels, round-robin: block k of the frame (row-major,
// `size` × `size` pixels, clipped at the right and bottom edges) goes to rank k mod N. A pass
// whose cost gathers in part of the frame (a cloud in one tile) is then shared by every rank in
// proportion to its blocks, wherever that part lies. Each rank keeps its blocks in a compact image:
// its j-th block (block k = j·N + rank) at block column j mod columns, block row j / columns,
// where columns is the frame's — so the compact image is never wider than the frame's blocks.
// compositor/redistribute.hpp then moves every traced pixel to the rank whose region holds it.
#include "core/region.hpp"

namespace cl::decomp {

class BlockInterleave {
 public:
  BlockInterleave(int width, int height, int ranks, int size = 8);

  [[nodiscard]] int width() const { return width_; }
  [[nodiscard]] int height() const { return height_; }
  [[nodiscard]] int ranks() const { return ranks_; }
  [[nodiscard]] int size() const { return size_; }
  [[nodiscard]] int columns() const { return columns_; }
  [[nodiscard]] int rows() const { return rows_; }
  [[nodiscard]] int blockCount() const { return columns_ * rows_; }
  [[nodiscard]] int owner(int block) const { return block % ranks_; }
  // Blocks dealt to `rank` (those k with k mod N = rank).
  [[nodiscard]] int count(int rank) const;
  // Block k's pixels in the frame (image coordinates, rows from the top), clipped to it.
  [[nodiscard]] Region block(int k) const;
  // Where block k's top-left pixel lies in its owner's compact image.
  [[nodiscard]] int compactX(int k) const { return (k / ranks_) % columns_ * size_; }
  [[nodiscard]] int compactY(int k) const { return (k / ranks_) / columns_ * size_; }
  // `rank`'s compact image: columns·size wide, as many block rows as its blocks fill.
  [[nodiscard]] int compactWidth() const { return columns_ * size_; }
  [[nodiscard]] int compactHeight(int rank) const;

 private:
  int width_, height_, ranks_, size_, columns_, rows_;
};

}  // namespace cl::decomp
