#pragma once
// The time an exchange of every rank with every other takes through the transport's sliding
// windows (compositor/transport.hpp: the pairwise schedule — at step s = 1 … N − 1 rank r sends
// to r + s and receives from r − s, mod N — with at most kExchangeWindow receives and as many
// sends in flight a rank, each send held until its receiver has matched it), on a crossbar (every
// rank one link each way) or on the fat tree the model names (CostModel::fatTree: the links of
// each route, compositor/fat_tree.hpp). A rank posts its next send (receive) when one of its sends
// (receives) completes; a message moves once both its ends have posted it. Its bytes then go after
// the model's latency as a flow whose rate is its size's (CostModel::wireSeconds) but at most an
// equal share of each link on its way among the flows on it, rates recomputed whenever a flow
// starts or ends there; a message whose bytes take under an eighth of the latency takes the
// latency alone.
// Unequal loads are what this is for: a heavy receiver's receives, slow to come, hold its senders'
// windows, and their later partners wait for them (volume footprints at 256 simulated ranks: the
// slowest rank 4.30 ms against 4.37 here, every rank's exchange within −2 % to +6 %, where the
// bytes alone over β give 1.35 ms; docs/scale.md, Session 25).
// The simulation visits every message once and each flow's start and end: O(N² log N) time.
#include <functional>
#include <vector>

#include "compositor/composite_settings.hpp"

namespace cl::compositor {

// For N ranks whose windows open at `start` (a rank's seconds; N of them), with `bytes(i, j)` the
// bytes rank i sends rank j: when each rank's last message of the exchange completes (seconds).
[[nodiscard]] std::vector<double> windowedExchange(const std::vector<double>& start,
                                                   const std::function<double(int, int)>& bytes,
                                                   const CostModel& model);

// What windowedExchange takes for N ranks and this many flows among their N(N − 1) messages
// (messages past the latency alone): what a planner budgets it by (measured on the dev VM on
// 2026-12-22: 86–158 ns a message with one in 8 a flow at 64–2048 ranks, 540–850 ns with every
// message a flow on a crossbar, 640–1120 on the fat tree of bench/platforms/fat-tree-edr.xml).
[[nodiscard]] double windowedExchangeSeconds(int ranks, double flows);

}  // namespace cl::compositor
