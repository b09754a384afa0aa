#include "decomp/block_interleave.hpp"

#include <algorithm>

#include "core/check.hpp"

namespace cl::decomp {

BlockInterleave::BlockInterleave(int width, int height, int ranks, int size)
    : width_(width), height_(height), ranks_(ranks), size_(size) {
  CL_CHECK_GE(width, 0);
  CL_CHECK_GE(height, 0);
  CL_CHECK_GE(ranks, 1);
  CL_CHECK_GE(size, 1);
  columns_ = (width + size - 1) / size;
  rows_ = (height + size - 1) / size;
}

int BlockInterleave::count(int rank) const {
  CL_CHECK(rank >= 0 && rank < ranks_);
  return blockCount() > rank ? (blockCount() - rank + ranks_ - 1) / ranks_ : 0;
}

Region BlockInterleave::block(int k) const {
  const int x = k % columns_ * size_, y = k / columns_ * size_;
  return {x, y, std::min(size_, width_ - x), std::min(size_, height_ - y)};
}

int BlockInterleave::compactHeight(int rank) const {
  return columns_ == 0 ? 0 : (count(rank) + columns_ - 1) / columns_ * size_;
}

}  // namespace cl::decomp
