#pragma once
// Brick mode's multiple scattering (docs/exactness.md): every rank traces the paths it holds
// through its brick until each ends or leaves it (node/passes/forward_pass.hpp), then the paths
// that left are exchanged — one all-to-all of counts, one of paths — and again, until an
// all-reduce says none is in flight. A round traces what arrived first, then camera work: units
// of one job each (a batch of samples over a band of rows), paced so that the ranks' rounds last
// about as long — a rank launches camera units until the round's budget, the longest round any
// rank predicts for itself (what it received at its measured cost a path, plus a unit), or a
// share of the camera work left (spread over kPacedRounds rounds, at most a batch), is spent. A
// rank that receives little launches more while another traces what it sent: the bulk-synchronous
// rounds wait less. The rounds after the last unit carry the tail (paths scattered back and forth
// across faces). Contributions are summed on the rank that computes them into a frame-sized
// accumulation, returned as a fragment whose sum over the ranks is the frame's volume (the
// compositor's sum operator joins them). Paths' random streams are their own and the sums exact, so
// the image does not depend on the pacing.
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
  int cameraUnits = 0;  // camera jobs launched this round
  // Pixels × samples those jobs covered (every pixel of their rows, not only this brick's).
  std::uint64_t cameraPixelSamples = 0;
  std::uint64_t pathsSent = 0, pathsReceived = 0, bytesSent = 0, bytesReceived = 0;
  std::uint64_t pathsKept = 0;        // suspended here for the next round
  std::uint64_t inFlight = 0;         // over all ranks after the exchange
  std::uint64_t recordBytesSent = 0;  // deposit records to other ranks (brick_deposits = owner)
  double budgetMs = 0.0;              // the round's pacing budget (0: one camera unit)
  double incomingMs = 0.0, traceMs = 0.0, exchangeMs = 0.0;  // trace: incoming + camera
};

struct ForwardStats {
  std::vector<ForwardRound> rounds;
  ForwardCounters counters;  // this rank's launches, ends, deposits
  int samplesPerBatch = 0;
  int cameraUnits = 0;  // this rank's camera jobs (the same on every rank)
};

// Camera samples a batch: about 2²³ camera paths (the same on every rank). Many samples a pixel
// a job are cheaper: on llvmpipe 16 samples in one round traced the default cloud's camera
// segments in 2.7 s, in four rounds of 5 (2²¹ a round) in 5.4 s.
[[nodiscard]] int forwardSamplesPerBatch(int width, int height, int samples);

// The budget's floor launches the camera work of the rank with the most left within about this
// many rounds (while a batch's jobs a round allow it).
inline constexpr int kPacedRounds = 8;

// Called on rank 0 after each round: the round, the camera units launched so far over all ranks,
// their total, and the paths in flight.
using ForwardProgress = std::function<void(int round, std::uint64_t launched, std::uint64_t total,
                                           std::uint64_t inFlight)>;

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
