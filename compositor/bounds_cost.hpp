#pragma once
// The α-β-γ model of compositor/strategy.hpp for images that are not dense: every rank's active
// rectangle followed through a plan's fold and rounds as the compositor follows it (a band's
// active rectangle is the bounding box of its contributions' within its rows; without compression
// a piece is whole rows and its band becomes all active). A piece costs what the transport sends:
// compressed, the run-length encoding of its active rectangle, taken as fully active (4 bytes, 8 a
// run — a run a row, or one for rectangles as wide as the frame — and the pixels), or its raw rows
// where the encoding would pass 2/3 of them (compositor/transport.cpp); received pieces cost γ a
// byte composited inside their active rectangles, and a rank's encoding model.encode a byte scanned
// (γ where that is 0) — up to 2/3 of the rows' bytes where the encoding does not fit (the encoder
// stops where its output passes them). A round lasts (k − 1)·α + the busiest rank's compositing and
// encoding, + the time its messages take on the links: each rank's bytes sent over its own link at
// β, or, where the model names a torus, the busiest torus link's bytes at β (routed as
// compositor/torus_cost.hpp routes them) or the largest piece over a node's loopback.
#include <cstddef>
#include <span>
#include <vector>

#include "compositor/composite_settings.hpp"
#include "compositor/strategy.hpp"
#include "core/region.hpp"
#include "mpi/communicator.hpp"

namespace cl::compositor {

// Seconds for `plan` on `width` × `height` frames of `pixelBytes` a pixel, the ranks' active
// rectangles given in the front-to-back order (one a rank of the plan). A plan of one round on a
// crossbar is priced without visiting its empty pieces (direct send's N² at thousands of ranks).
[[nodiscard]] double boundsModelSeconds(const Plan& plan, int width, int height,
                                        std::size_t pixelBytes, std::span<const Region> active,
                                        bool compress, const CostModel& model);

// planComposite for images with these active rectangles (front-to-back order): kAuto takes the
// cheapest by boundsModelSeconds of rehearsalCandidates on a crossbar (planByRehearsal's pick,
// priced whole here), and on a torus of autoCandidates whose evaluation here fits 5 % of the dense
// model's time for the composite, the dense model's pick first (on small frames it stands alone);
// other strategies are planComposite's.
[[nodiscard]] Plan planForActiveBounds(int ranks, const CompositeSettings& settings, int width,
                                       int height, std::size_t pixelBytes,
                                       std::span<const Region> active);

// The same model's terms for this rank alone, by a rehearsal of the plan on rectangles: the rank
// at place `v` of the front-to-back order (`rankAt`: place → rank; `active`: every place's
// rectangle, all-gathered) follows its own band through the fold and the rounds, learning its
// partners' bands by 16 bytes each way a round past the first (tag `tag`; collective over comm).
// Returns, for the fold if any and every round, this rank's seconds of latency, compositing and
// encoding, and its bytes sent: with each the maximum over the ranks, secondsFromTerms is
// boundsModelSeconds on a crossbar (no torus: link sharing needs every message of a round).
[[nodiscard]] std::vector<double> boundsModelTerms(const mpi::Communicator& comm, const Plan& plan,
                                                   int v, const std::vector<int>& rankAt, int width,
                                                   int height, std::size_t pixelBytes,
                                                   std::span<const Region> active, bool compress,
                                                   const CostModel& model, int tag);
[[nodiscard]] double secondsFromTerms(std::span<const double> maxima, const CostModel& model);

// The plans a plan by rehearsal weighs, the dense model's pick first: the others of
// autoCandidates while every rank's rehearsal of them (its pieces and messages) and the all-reduce
// fit 5 % of the dense model's time for the composite.
[[nodiscard]] std::vector<Plan> rehearsalCandidates(int ranks, const CompositeSettings& settings,
                                                    std::size_t bytes);

// planForActiveBounds on a crossbar by rehearsal (collective over comm): a rank prices its own
// pieces of each candidate — about 2(k − 1) a round, not the whole plan's — and one all-reduce of
// the terms picks the plan, so that the candidates fit the planning budget at thousands of ranks.
[[nodiscard]] Plan planByRehearsal(const mpi::Communicator& comm, const CompositeSettings& settings,
                                   int v, const std::vector<int>& rankAt, int width, int height,
                                   std::size_t pixelBytes, std::span<const Region> active, int tag);

}  // namespace cl::compositor
