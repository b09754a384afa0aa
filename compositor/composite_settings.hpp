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

struct CompositeSettings {
  Strategy strategy = Strategy::kAuto;
  std::vector<int> radixFactors;  // radix-k; empty: factors of N of at most 8 (IceT's k = 8)
  static constexpr Range kRadixFactorsRange{1, 1 << 20};
  bool compress = true;  // active-pixel run-length encoding on the wire
  // Brick mode: fragments in the node's shared memory, read in place by partners on the node
  // (compositor/frame_memory.hpp); off: every piece moves by MPI messages.
  bool sharedMemory = true;
};

}  // namespace cl::compositor
