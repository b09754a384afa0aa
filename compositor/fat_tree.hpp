#pragma once
// A fat tree of full bisection (`CostModel::fatTree`: D₁, …, D_L — a level-1 switch's hosts, a
// level-l switch's children, a switch below the top as many parents as children), rank r on host
// r, routed as SimGrid's FatTreeZone routes its FAT_TREE clusters and InfiniBand's ftree routing
// routes such a fabric: up to the lowest switch that holds both ends, at each level l the parent
// by the destination d (D-mod-K: (d / (D₁ ⋯ D_{l−1})) mod D_l), then down the one way there is.
// On such a tree the pairwise schedule's wrapped destinations can load one uplink with up to 16
// flows where a host link carries 8 (docs/scale.md, Session 24) — what the windows' simulation
// (compositor/exchange_window.hpp) prices when the model names the tree.
#include <array>
#include <vector>

namespace cl::compositor {

// The links of a route: a host's uplink, each level's up and down links, the other host's
// downlink — at most two a level.
constexpr int kMaxFatTreeLevels = 4;
using FatTreeRoute = std::array<int, 2 * kMaxFatTreeLevels>;

// Hosts the tree holds (D₁ ⋯ D_L).
[[nodiscard]] long fatTreeHosts(const std::vector<int>& down);

// The ids of the links among the first `ranks` hosts are below this (each level's up and down
// links, 2·ranks ids each: 4 L·ranks).
[[nodiscard]] long fatTreeLinks(const std::vector<int>& down, int ranks);

// The links from host s to host d (s ≠ d, both below `ranks`, at most fatTreeHosts) into
// `links`: how many.
int fatTreeRoute(const std::vector<int>& down, int ranks, int s, int d, FatTreeRoute& links);

}  // namespace cl::compositor
