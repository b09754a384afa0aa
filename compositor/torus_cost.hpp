#pragma once
// The α-β-γ model with link sharing on a torus (issue 20, docs/scale.md): the plain model prices
// each round's messages as if every rank had a link of its own; on a torus a node's ranks share
// its links and a round's routes share the links between. modelSeconds (strategy.hpp) uses it
// where the CostModel names a torus. Here every message of a round is
// routed as SimGrid's TorusZone routes it — dimension order, the first dimension first, towards
// the nearer side (ties to the right) — model.ranksPerNode ranks a node (rank r on node r / that),
// a node's messages to itself over its loopback (a FATPIPE link in SimGrid's clusters: every flow
// at its full bandwidth), and the round lasts while the busiest torus link carries its bytes: α per
// message a rank sends, + max(busiest link's bytes / β, a piece / loopback bandwidth), + γ per
// byte a rank receives. Rounds as compositor::Plan lays them out:
// round i with factor k groups ranks differing only in their i-th mixed-radix digit (stride the
// product of the earlier factors), each sending (k − 1) pieces of b/k; a fold sends whole images
// from the ranks past the largest power of two to their partners below it.
#include <cstddef>
#include <tuple>
#include <vector>

#include "compositor/composite_settings.hpp"
#include "compositor/strategy.hpp"

namespace cl::compositor {

// The directed links a message from node a to node b crosses on `torus`, each as (node,
// dimension, +1/−1).
[[nodiscard]] std::vector<std::tuple<int, int, int>> torusRoute(const std::vector<int>& torus,
                                                                int a, int b);

// The plan's time on model.torus for `ranks` ranks and an image of `bytes`.
[[nodiscard]] double torusModelSeconds(const Plan& plan, int ranks, std::size_t bytes,
                                       const CostModel& model);

}  // namespace cl::compositor
