#pragma once
// Sort-last compositing strategies, one signature for all (the operator is a separate argument):
//  - direct send: every rank owns 1/N of the frame and receives that piece from every other rank;
//  - binary swap: log2 rounds of pairwise half exchanges; for rank counts that are not powers of
//    two, r = N − 2^⌊log2 N⌋ ranks first fold their whole image into a neighbour (they end owning
//    nothing), then 2^⌊log2 N⌋ ranks swap;
//  - radix-k: rounds with factors k₁·k₂·…·k_m = N; in round i, groups of k_i ranks split their
//    current region k_i ways and exchange pieces within the group (k = N is direct send, all k = 2
//    is binary swap).
// Ranks are placed by their position in the front-to-back order, so every group merges a
// contiguous run of that order and 'over' stays correct. Regions are bands of whole rows; each
// rank ends owning one band (possibly empty), which later passes use or `gatherComposite` joins.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "compositor/composite_settings.hpp"
#include "compositor/fragment.hpp"
#include "compositor/operators.hpp"
#include "core/region.hpp"
#include "mpi/communicator.hpp"

namespace cl::compositor {

// What a strategy does at a rank count: fold r ranks away, then one round per factor.
struct Plan {
  Strategy strategy = Strategy::kDirectSend;
  int fold = 0;
  std::vector<int> factors;

  bool operator==(const Plan&) const = default;
};

// Rows [y0, y1) split k ways: part j (a round's pieces of a band).
[[nodiscard]] std::pair<int, int> partRows(int y0, int y1, int k, int j);

// The ranks a plan composites: its fold's backs and the product of its factors.
[[nodiscard]] int planRanks(const Plan& plan);

// A plan as the stats name it: "radix-k 4x2", "binary-swap fold 1 + 2x2".
[[nodiscard]] std::string describe(const Plan& p);

// The cost model behind kAuto, per rank, for an image of `bytes`: a message costs α (the model's
// latency) plus its time on the wire (CostModel::wireSeconds: its bytes over β, or over the
// small-message rate), and compositing a received byte γ (its compute). The set-up all-reduce,
// allReduceLatency(P); round i with factor k on the current b bytes: (k − 1)(wire(b/k) + (b/k)γ)
// + exchangeLatency(k); a fold adds α + wire(B) + Bγ. Where the model names a
// torus, the rounds are priced with link sharing on it (compositor/torus_cost.hpp). Given the
// image's `rows`, a round's parts are whole rows (partRows) and the slowest rank's path follows
// the largest, ⌈R/k⌉ of a band's R rows: past as many ranks as rows, direct send's receivers of a
// row take N − 1 rows in (4 Mpx at 4096 ranks: 1 row of 2 048 for half the ranks, twice the
// bytes of b/N); 0: bytes split evenly.
//
// How a plan of one round past one window of partners (direct send) is priced: its exchange
// through the transport's sliding windows (compositor/exchange_window.hpp: each of its N(N − 1)
// messages visited), or by its bytes alone (each rank's sends and receives at β) without them.
// Dense, the windows are simulated where the model names a fat tree (its uplinks' collisions,
// compositor/fat_tree.hpp); on a crossbar even loads make them the bytes alone plus latencies. For
// unequal loads (compositor/bounds_cost.hpp) they are simulated on either (volume footprints at
// 256 ranks: 3.15 ms by the bytes alone against 4.63 simulated; docs/scale.md, Session 25).
enum class Windows { kSimulated, kBytesAlone };
// Whether `plan` is one round past one window of partners: the plans Windows applies to.
[[nodiscard]] bool windowsSlide(const Plan& plan);
[[nodiscard]] double modelSeconds(const Plan& plan, std::size_t bytes, const CostModel& model,
                                  int rows = 0, Windows windows = Windows::kSimulated);

// The share of the composite's predicted time that `auto`'s planning may spend on pricing its
// candidates (the windows' simulation, a rehearsal's pieces, a torus's routes).
inline constexpr double kPlanningShare = 0.05;

// The latency a round's exchange in a group of k puts on a member's path: (k − 1)·α where the
// group's messages are posted all at once (k − 1 ≤ Transport::kExchangeWindow: the fits of
// radix-k's rounds rest on it), and ⌈(k − 1)/W⌉·α past it, where the pieces go through a sliding
// window of W = kExchangeWindow messages each way and W latencies overlap (docs/scale.md: simulated
// direct sends of 32–1024 ranks; one α a partner read +60 % to +139 % at 512 and 1024).
[[nodiscard]] double exchangeLatency(int k, const CostModel& model);

// The latency of an all-reduce of a few bytes over P ranks, ⌈log₂ P⌉·α — as every composite's
// set-up (two ints) takes.
[[nodiscard]] double allReduceLatency(int ranks, const CostModel& model);

// The plans kAuto chooses among for N ranks: binary swap (first: it wins ties), direct send,
// radix-k with factors ≤ 8, radix-k with factors of 4.
[[nodiscard]] std::vector<Plan> autoCandidates(int ranks);

// Messages a rank sends by a plan: one for a fold, k − 1 a round of k.
[[nodiscard]] int messagesPerRank(const Plan& plan);

// The relative difference in predicted time below which kAuto does not take the model's word: the
// model's errors on the simulated clusters differ between plans by more (docs/scale.md: on the EDR
// fat tree, dense, binary swap −3 %, radix-k's groups of 8 −15 %, direct send −7 % to +17 % with
// the tree's uplinks priced).
inline constexpr double kModelResolution = 0.02;

// Which of `plans`, priced `seconds` (the same order): among those within kModelResolution of the
// cheapest, the one with the fewest messages a rank (ties: the first). At equal bytes — every plan
// of a dense composite sends the same — the model tells plans apart by their latencies alone,
// microseconds against its errors' milliseconds, while the contention it does not see grows with
// the partners a rank has in flight (docs/scale.md, session 24).
[[nodiscard]] std::size_t cheapestIndex(const std::vector<Plan>& plans,
                                        const std::vector<double>& seconds);

// The plan for N ranks. kAuto: the cheapest (cheapestIndex) of autoCandidates by the model for
// dense images of `bytes` (compositor/bounds_cost.hpp's planForActiveBounds for images that are
// not), priced with the image's `rows` (modelSeconds; 0: bytes split evenly), on a fat tree direct
// send by its windows where their simulation fits kPlanningShare of the cheapest plan's time.
// Throws InputError if radix-k factors don't multiply to N, or a torus or fat tree holds fewer
// than N.
[[nodiscard]] Plan planComposite(int ranks, const CompositeSettings& settings, std::size_t bytes,
                                 int rows = 0);

struct CompositeStats {
  double milliseconds = 0.0;
  std::uint64_t bytesSent = 0;
  std::uint64_t bytesReadInPlace = 0;  // of node partners' memory (fragments in FrameMemory)
  std::uint64_t bytesReceived = 0;     // pieces taken in by message or read in place
  double exchangeMilliseconds = 0.0;   // in the rounds' exchanges: encoding, sending, waiting
  std::string plan;                    // e.g. "radix-k 4x2", "binary-swap fold 1 + 2x2"
};

struct Composited {
  Region owned;     // rows of the frame this rank holds the final composite of
  Fragment pixels;  // owned.width × owned.height
  CompositeStats stats;
};

// Collective. `mine` is this rank's full-frame fragment, taken over: compositing works in its
// storage (pass a copy to keep it); `order` the front-to-back order of ranks (order[0] frontmost;
// empty for rank order, which suits depth and sum). Over and sum on half channels are composited
// in float (wider pieces on the wire) and rounded to half once at the end: the result is then the
// exact composite within one rounding step of half, whatever grouping the strategy used.
[[nodiscard]] Composited composite(const mpi::Communicator& comm, Fragment mine, Operator op,
                                   const std::vector<int>& order,
                                   const CompositeSettings& settings);

// Collective: joins every rank's owned band into the full frame on `root` (empty elsewhere).
[[nodiscard]] Fragment gatherComposite(const mpi::Communicator& comm, const Composited& part,
                                       int width, int height, int root);

}  // namespace cl::compositor
