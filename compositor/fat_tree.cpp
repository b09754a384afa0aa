#include "compositor/fat_tree.hpp"

#include "core/check.hpp"

namespace cl::compositor {

long fatTreeHosts(const std::vector<int>& down) {
  long hosts = 1;
  for (int d : down) hosts *= d;
  return hosts;
}

long fatTreeLinks(const std::vector<int>& down, int ranks) {
  return 4L * static_cast<long>(down.size()) * ranks;
}

// A link's id: level l's up (or down) links are the block [2l·M, (2l + 1)·M) (or the next), M =
// 2·ranks; within it, the link from a level-l node on the way to d is the node's subtree's first
// host (s or d rounded down to a multiple of P_l = D₁ ⋯ D_l) plus the parents chosen up to it
// (c₁ … c_l, mixed radix, below P_l). A level is on a route only where two hosts below `ranks`
// lie in different subtrees of it, so P_l < ranks there and the id stays in its block.
int fatTreeRoute(const std::vector<int>& down, int ranks, int s, int d, FatTreeRoute& links) {
  const auto levels = static_cast<int>(down.size());
  CL_CHECK(levels >= 1 && levels <= kMaxFatTreeLevels);
  CL_CHECK(s != d && s >= 0 && d >= 0 && s < ranks && d < ranks && ranks <= fatTreeHosts(down));
  const long block = 2L * ranks;
  // The top: the lowest level whose subtree holds both.
  int top = 1;
  for (long size = down[0]; s / size != d / size; size *= down[static_cast<std::size_t>(top++)]) {
  }
  int n = 0;
  std::array<int, 2 * kMaxFatTreeLevels> downward{};
  int m = 0;
  links[static_cast<std::size_t>(n++)] = s;                               // host s up
  downward[static_cast<std::size_t>(m++)] = static_cast<int>(block + d);  // host d down
  long below = 1, chosen = 0;  // P_{l−1}; c₁ … c_l, mixed radix
  for (int l = 1; l < top; ++l) {
    const long D = down[static_cast<std::size_t>(l - 1)];
    chosen += ((d / below) % D) * below;
    const long size = below * D;  // P_l
    links[static_cast<std::size_t>(n++)] =
        static_cast<int>(2L * l * block + (s / size) * size + chosen);
    downward[static_cast<std::size_t>(m++)] =
        static_cast<int>((2L * l + 1) * block + (d / size) * size + chosen);
    below = size;
  }
  for (int k = m - 1; k >= 0; --k) links[static_cast<std::size_t>(n++)] = downward[k];
  return n;
}

}  // namespace cl::compositor
