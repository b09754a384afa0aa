#pragma once
// How a sort-last composite is done: the strategy (compositor/strategy.hpp) and its options, the
// config's [compositor] table. No communicator here, so the settings can be read and named by code
// that never composites.
#include <vector>

#include "core/enum_table.hpp"
#include "core/range.hpp"

namespace cl::compositor {

enum class Strategy { kAuto, kDirectSend, kBinarySwap, kRadixK };

inline constexpr EnumTable<Strategy, 4> kStrategies{"compositing strategy",
                                                    {{{Strategy::kAuto, "auto"},
                                                      {Strategy::kDirectSend, "direct-send"},
                                                      {Strategy::kBinarySwap, "binary-swap"},
                                                      {Strategy::kRadixK, "radix-k"}}}};

// The α-β-γ cost model by which kAuto picks a plan (compositor/strategy.hpp): a message costs
// `latency` seconds plus its bytes over `bandwidth` (bytes a second), compositing a received byte
// `compute` seconds. The defaults are this project's development machine (shared-memory Open MPI,
// bench/README.md); bench/platforms/ gives them for the simulated clusters (docs/scale.md).
// The config's compositor.latency, .bandwidth, .compute, .small_bandwidth, .small_message, .torus,
// .ranks_per_node and .loopback_bandwidth set them (configs/README.md).
struct CostModel {
  double latency = 50e-6;
  static constexpr Range kLatencyRange{0, 1};
  double bandwidth = 5e9;
  static constexpr Range kBandwidthRange{0, 1e15, true};
  double compute = 0.5e-9;
  static constexpr Range kComputeRange{0, 1e-3};
  // A torus (compositor/torus_cost.hpp): nodes along each dimension, the first varying fastest;
  // empty: every rank a link of its own. Ranks a node (rank r on node r / ranksPerNode) and the
  // bandwidth of a node's messages to itself. The torus's nodes × ranksPerNode must hold the
  // ranks (planComposite says so otherwise).
  std::vector<int> torus;
  static constexpr Range kTorusRange{1, 1 << 16};
  int ranksPerNode = 1;
  static constexpr Range kRanksPerNodeRange{1, 1 << 16};
  double loopbackBandwidth = 1e9;
  static constexpr Range kLoopbackBandwidthRange{0, 1e15, true};
  // A fat tree of full bisection (compositor/fat_tree.hpp): a level-1 switch's hosts, then each
  // level's children a switch; rank r on host r. Empty: a crossbar. Only direct send's exchange
  // is priced on it (through its windows, compositor/exchange_window.hpp); it must hold the ranks.
  std::vector<int> fatTree;
  static constexpr Range kFatTreeRange{2, 1 << 12};
  // Seconds a byte the run-length encoder scans (compositor/bounds_cost.hpp); 0: `compute`.
  double encode = 0.0;
  // Messages under `smallMessage` bytes go at `smallBandwidth` where that is set: transports whose
  // rate depends on a message's size (SMPI's bandwidth factor, which the dev VM's calibration sets
  // to 0.65 past 4 MiB: bench/platforms/dev-vm.xml). 0: every message at `bandwidth`. Not on a
  // torus, whose links carry many messages at once (one β there).
  double smallBandwidth = 0.0;
  static constexpr Range kSmallBandwidthRange{0, 1e15};
  double smallMessage = 0.0;  // bytes
  static constexpr Range kSmallMessageRange{0, 1e15};

  // Seconds on the wire for one message of `bytes`.
  [[nodiscard]] double wireSeconds(double bytes) const {
    return bytes / (smallBandwidth > 0.0 && bytes < smallMessage ? smallBandwidth : bandwidth);
  }
};

struct CompositeSettings {
  Strategy strategy = Strategy::kAuto;
  std::vector<int> radixFactors;  // radix-k; empty: factors of N of at most 8 (IceT's k = 8)
  static constexpr Range kRadixFactorsRange{1, 1 << 20};
  bool compress = true;  // active-pixel run-length encoding on the wire
  // Brick mode: fragments in the node's shared memory, read in place by partners on the node
  // (compositor/frame_memory.hpp); off: every piece moves by MPI messages.
  bool sharedMemory = true;
  CostModel model;
};

}  // namespace cl::compositor
