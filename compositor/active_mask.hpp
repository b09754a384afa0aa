#pragma once
// Which pixels of a block of whole rows are active (not the identity), as a list of runs — what a
// simulation that approximates has to be told, since its pixels are shared by every simulated rank
// and hold nothing (mpi/simulation.hpp). The compositor keeps one for a band only there: a rank's
// image counts as active over its whole active rectangle, each piece it sends carries its runs
// (the run table of its encoding, compositor/run_length.hpp), and a composited band is active where
// any contribution was, so the encoder's output and the compositing charged follow the images as a
// real run's pixels would (docs/scale.md).
#include <cstddef>
#include <span>
#include <vector>

#include "core/region.hpp"

namespace cl::compositor {

class ActiveMask {
 public:
  // Active pixels [first, first + count) in the block's row-major order.
  struct Run {
    std::size_t first = 0, count = 0;
  };

  ActiveMask() = default;
  // Every pixel of `active` (the block's coordinates) in a block `width` pixels wide.
  [[nodiscard]] static ActiveMask ofRegion(const Region& active, int width);
  // The active runs of a run table (u32 n, then n pairs of u32 inactive, active) over `count`
  // pixels, read from the start of `table`; InternalError where it is not one.
  [[nodiscard]] static ActiveMask ofRunTable(std::span<const std::byte> table, std::size_t count);
  // The runs of every mask, each shifted by its offset, united.
  [[nodiscard]] static ActiveMask united(
      const std::vector<std::pair<ActiveMask, std::size_t>>& parts);

  // Pixels [first, first + count) of this block, as a block of their own.
  [[nodiscard]] ActiveMask slice(std::size_t first, std::size_t count) const;
  // The run table of this mask over `count` pixels, as the encoder writes it.
  [[nodiscard]] std::vector<std::byte> runTable(std::size_t count) const;

  // Sorted, disjoint and never adjacent.
  [[nodiscard]] const std::vector<Run>& runs() const { return runs_; }
  [[nodiscard]] std::size_t pixels() const;

 private:
  std::vector<Run> runs_;
};

}  // namespace cl::compositor
