#include "compositor/fat_tree.hpp"

#include "core/check.hpp"

namespace cl::compositor {

long fatTreeHosts(const std::vector<int>& down) {
  long hosts = 1;
  for (int d : down) hosts *= d;
  return hosts;
}

long fatTreeLinks(const std::vector<int>& down) {
  return 2L * static_cast<long>(down.size()) * fatTreeHosts(down);
}

// A link's id: level l's up (or down) links are [2l·H, (2l + 1)·H) (or the next H); the link from
// a level-l node on the way to d is the node's subtree (s / P_l or d / P_l, P_l = D₁ ⋯ D_l hosts)
// and the parents chosen up to it (c₁ … c_l, mixed radix), below P_l: an id below H.
int fatTreeRoute(const std::vector<int>& down, int s, int d, FatTreeRoute& links) {
  const auto levels = static_cast<int>(down.size());
  CL_CHECK(levels >= 1 && levels <= kMaxFatTreeLevels);
  const long hosts = fatTreeHosts(down);
  CL_CHECK(s != d && s >= 0 && d >= 0 && s < hosts && d < hosts);
  // The top: the lowest level whose subtree holds both.
  long below = 1;  // P_{l−1}
  int top = 1;
  for (long size = down[0]; s / size != d / size; size *= down[static_cast<std::size_t>(top++)]) {
  }
  int n = 0;
  std::array<int, 2 * kMaxFatTreeLevels> downward{};
  int m = 0;
  links[static_cast<std::size_t>(n++)] = s;                               // host s up
  downward[static_cast<std::size_t>(m++)] = static_cast<int>(hosts + d);  // host d down
  long chosen = 0, radix = 1;  // c₁ … c_l, mixed radix
  for (int l = 1; l < top; ++l) {
    const long D = down[static_cast<std::size_t>(l - 1)];
    chosen += ((d / below) % D) * radix;
    radix *= D;
    const long size = below * D;  // P_l
    links[static_cast<std::size_t>(n++)] =
        static_cast<int>(2L * l * hosts + (s / size) * size + chosen);
    downward[static_cast<std::size_t>(m++)] =
        static_cast<int>((2L * l + 1) * hosts + (d / size) * size + chosen);
    below = size;
  }
  for (int k = m - 1; k >= 0; --k) links[static_cast<std::size_t>(n++)] = downward[k];
  return n;
}

}  // namespace cl::compositor
