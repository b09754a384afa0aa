#pragma once
// The α-β-γ model of compositor/strategy.hpp for images that are not dense: every rank's active
// rectangle followed through a plan's fold and rounds as the compositor follows it (a band's
// active rectangle is the bounding box of its contributions' within its rows; without compression
// a piece is whole rows and its band becomes all active), with the number of active pixels in it:
// a rank's rectangle is all active; after a round, the union of the band's own and its pieces'
// pixels, estimated as if each were spread at random over the band (the compositor's masks hold
// the exact union: a box that bounds two squares is not all active). A piece costs what the
// transport sends: compressed, the run-length encoding of its share of the band's active pixels,
// taken as spread evenly over the box (4 bytes, 8 a run — a run a row, or one for rectangles as
// wide as the frame — and the pixels), or its raw rows where the encoding would pass 2/3 of them
// (compositor/transport.cpp); received pieces cost γ a byte composited (an encoded piece's active
// pixels, a raw one's box), and a rank's encoding model.encode a byte of the box scanned (γ where
// that is 0) — up to where the output passes 2/3 of the rows' bytes where the encoding does not
// fit (the encoder stops there).
// On a crossbar (every rank its own link each way, at β) each rank keeps a clock through the
// rounds: its pieces are ready once it has encoded them; its round ends once every member of its
// group has sent all its pieces (the latest ready + bytes sent / β) and its own link has received
// its pieces, which starts when the group's last member is ready (its receives are posted after
// its encoding too) — then its exchange's latencies (exchangeLatency: (k − 1)·α up to the
// transport's window, ⌈(k − 1)/8⌉·α past it) and its compositing. The plan's time is the latest
// clock, after the set-up all-reduce (allReduceLatency).
// A rank waits for its own partners only, so unequal images cost what their chains of partners
// cost, not each round's slowest rank; and a band that receives more than it sends pays for it.
// Where the model names a torus, a round lasts exchangeLatency(k) + the busiest rank's compositing
// and encoding + the busiest torus link's bytes at β (routed as compositor/torus_cost.hpp routes
// them) or the largest piece over a node's loopback.
#include <cstddef>
#include <span>
#include <vector>

#include "compositor/composite_settings.hpp"
#include "compositor/strategy.hpp"
#include "core/region.hpp"
#include "mpi/communicator.hpp"

namespace cl::compositor {

// Seconds for `plan` on `width` × `height` frames of `pixelBytes` a pixel, the ranks' active
// rectangles given in the front-to-back order (one a rank of the plan); a plan of one round past
// one window priced as `windows` says (strategy.hpp).
[[nodiscard]] double boundsModelSeconds(const Plan& plan, int width, int height,
                                        std::size_t pixelBytes, std::span<const Region> active,
                                        bool compress, const CostModel& model,
                                        Windows windows = Windows::kSimulated);

// planComposite for images with these active rectangles (front-to-back order): kAuto takes the
// cheapest by boundsModelSeconds of rehearsalCandidates on a crossbar (planByRehearsal's pick,
// priced whole here, with its Windows), and on a torus of autoCandidates whose evaluation here fits
// 5 % of the dense model's time for the composite, the dense model's pick first, the others
// cheapest to evaluate first (on small frames the dense pick stands alone); other strategies are
// planComposite's.
[[nodiscard]] Plan planForActiveBounds(int ranks, const CompositeSettings& settings, int width,
                                       int height, std::size_t pixelBytes,
                                       std::span<const Region> active);

// The same model for this rank alone, by a rehearsal of the plan on rectangles (a crossbar): the
// rank at place `v` of the front-to-back order (`rankAt`: place → rank; `active`: every place's
// rectangle, all-gathered) follows its own band and clock through the fold and the rounds. In the
// first round it knows its partners' bands and times from the rectangles (where the round is one
// group of every rank, the group's latest times by an all-reduce); in later rounds it hears them,
// 40 bytes each way a partner (tag `tag`). A plan of one round past one window with
// Windows::kSimulated: every rank simulates the whole exchange (it has every rectangle). Collective
// over comm. Returns when this rank is done: the maximum over the ranks is boundsModelSeconds.
[[nodiscard]] double boundsModelClock(const mpi::Communicator& comm, const Plan& plan, int v,
                                      const std::vector<int>& rankAt, int width, int height,
                                      std::size_t pixelBytes, std::span<const Region> active,
                                      bool compress, const CostModel& model, int tag,
                                      Windows windows = Windows::kSimulated);

// The plans a plan by rehearsal weighs, the dense model's pick first: the others of
// autoCandidates, cheapest to rehearse first, while every rank's rehearsal of them (its pieces and
// messages) and the all-reduce fit kPlanningShare of the dense model's time for the composite;
// and what of that share is left (seconds), for the windows' simulation (rehearsalWindows).
struct Rehearsal {
  std::vector<Plan> plans;
  double left = 0.0;
};
[[nodiscard]] Rehearsal rehearsalCandidates(int ranks, const CompositeSettings& settings,
                                            std::size_t bytes, int rows);

// How a rehearsal prices its plans of one round past one window: by their windows where the
// simulation of them for these rectangles (front-to-back order; its messages and flows, the
// pieces that are not empty, counted from the rows they reach) fits what is left of the share,
// else by their bytes alone.
[[nodiscard]] Windows rehearsalWindows(const Rehearsal& rehearsal, int width, int height,
                                       std::span<const Region> active, bool compress);

// planForActiveBounds on a crossbar by rehearsal (collective over comm): a rank prices its own
// pieces of each candidate — about 2(k − 1) a round, and its first round's partners' sends, not
// the whole plan's — and one all-reduce of the clocks picks the plan, so that the candidates fit
// the planning budget at thousands of ranks.
[[nodiscard]] Plan planByRehearsal(const mpi::Communicator& comm, const CompositeSettings& settings,
                                   int v, const std::vector<int>& rankAt, int width, int height,
                                   std::size_t pixelBytes, std::span<const Region> active, int tag);

}  // namespace cl::compositor
