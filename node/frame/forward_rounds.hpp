#pragma once
// Brick mode's multiple scattering (docs/exactness.md): every rank traces the paths it holds
// through its brick until each ends or leaves it (node/passes/forward_pass.hpp), then the paths
// that left are exchanged — one all-to-all of counts, one of paths — and again, until an
// all-reduce says none is in flight. Camera paths are launched a batch of samples a round, so
// the first batch's crossings travel while the next is traced; the rounds after the last batch
// carry the tail (paths scattered back and forth across faces). Contributions are summed on the
// rank that computes them into a frame-sized accumulation, returned as a fragment whose sum over
// the ranks is the frame's volume (the compositor's sum operator joins them).
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "compositor/fragment.hpp"
#include "decomp/kd_tree.hpp"
#include "mpi/communicator.hpp"
#include "node/passes/forward_pass.hpp"
#include "node/render/renderer.hpp"

namespace cl {

struct ForwardRound {
  int cameraSamples = 0;  // samples per pixel launched this round
  std::uint64_t pathsSent = 0, pathsReceived = 0, bytesSent = 0, bytesReceived = 0;
  std::uint64_t pathsKept = 0;        // suspended here for the next round
  std::uint64_t inFlight = 0;         // over all ranks after the exchange
  std::uint64_t recordBytesSent = 0;  // deposit records to other ranks (brick_deposits = owner)
  double traceMs = 0.0, exchangeMs = 0.0;
};

struct ForwardStats {
  std::vector<ForwardRound> rounds;
  ForwardCounters counters;  // this rank's launches, ends, deposits
  int samplesPerRound = 0;
};

// Camera samples launched per round: about 2²³ camera paths a round (the same on every rank).
// Many samples a pixel a round are cheaper: on llvmpipe 16 samples in one round traced the default
// cloud's camera segments in 2.7 s, in four rounds of 5 (2²¹ a round) in 5.4 s.
[[nodiscard]] int forwardSamplesPerRound(int width, int height, int samples);

// Called on rank 0 after each round: the round, samples launched so far, the total, and the paths
// in flight.
using ForwardProgress =
    std::function<void(int round, int launched, int total, std::uint64_t inFlight)>;

// Deposits sent to their pixel's owner (volume.brick_deposits = "owner"): the rank that owns each
// image row (rows from the top) and this rank's band.
struct DepositOwners {
  std::vector<int> rowOwner;
  Region band;
};

// All ranks call it together, after the composited depth is known everywhere (`viewDepth`: the
// whole frame's, rows from the top, +inf where nothing was hit). Returns this rank's frame-sized
// accumulation (to be joined with sum); with `owners`, the band's sums of the records it received
// instead (premultiplied means, its rows only).
[[nodiscard]] compositor::Fragment forwardVolume(const mpi::Communicator& comm, Renderer& renderer,
                                                 const decomp::KdTree& tree,
                                                 std::span<const float> viewDepth,
                                                 VolumeCounters& counters, ForwardStats& stats,
                                                 const ForwardProgress& progress = {},
                                                 const DepositOwners* owners = nullptr);

}  // namespace cl
