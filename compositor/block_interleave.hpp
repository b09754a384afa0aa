#pragma once
// Work dealt to ranks in square blocks of pixels, round-robin: block k of the frame (row-major,
// `size` × `size` pixels, clipped at the right and bottom edges) goes to rank k mod N. A pass
// whose cost gathers in part of the frame (a cloud in one tile) is then shared by every rank in
// proportion to its blocks, wherever that part lies. Each rank keeps its blocks in a compact image:
// its j-th block (block k = j·N + rank) at block column j mod columns, block row j / columns,
// where columns is the frame's — so the compact image is never wider than the frame's blocks.
// redistribute() then moves every traced pixel to the rank whose region holds it.
#include <span>

#include "compositor/fragment.hpp"
#include "mpi/communicator.hpp"
#include "mpi/region.hpp"

namespace cl::compositor {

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

// Collective. `compact`: this rank's blocks of a pass's output, compactWidth() ×
// compactHeight(rank) pixels of one layout. `regions`: every rank's region, the same on all ranks
// (they need not tile the frame). Returns this rank's region, each pixel from the rank that traced
// it; exactly the bytes traced, no arithmetic.
[[nodiscard]] Fragment redistribute(const mpi::Communicator& comm, const BlockInterleave& plan,
                                    const Fragment& compact, std::span<const Region> regions);

// The same for a pass traced in chunks that ranks took as they became free (mpi/work_counter):
// `plan` has one "rank" per chunk — chunk c is the blocks k ≡ c (mod plan.ranks()) — and chunk c
// was traced by rank owners[c] (the same list on every rank). `chunks`: this rank's compact
// images in increasing chunk order, chunk c's compactWidth() × compactHeight(c), of `layout`.
[[nodiscard]] Fragment redistribute(const mpi::Communicator& comm, const BlockInterleave& plan,
                                    std::span<const int> owners, std::span<const Fragment> chunks,
                                    const PixelLayout& layout, std::span<const Region> regions);

}  // namespace cl::compositor
