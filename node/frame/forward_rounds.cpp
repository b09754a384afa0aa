#include "node/frame/forward_rounds.hpp"

#include <algorithm>
#include <chrono>
#include <cstring>

#include "core/check.hpp"

namespace cl {

namespace {

double msSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
      .count();
}

}  // namespace

int forwardSamplesPerRound(int width, int height, int samples) {
  const long long pixels = std::max(1LL, static_cast<long long>(width) * height);
  // A row of the batch's items must fit the outgoing queue (ForwardPass::traceCamera).
  const long long row = static_cast<long long>(std::max(width, 1)) * ForwardPass::kOutputLimit;
  return static_cast<int>(std::clamp<long long>(
      std::min((1LL << 23) / pixels, ForwardPass::kCapacity / row), 1, samples));
}

compositor::Fragment forwardVolume(const mpi::Communicator& comm, Renderer& renderer,
                                   const decomp::KdTree& tree, std::span<const float> viewDepth,
                                   VolumeCounters& counters, ForwardStats& stats,
                                   const ForwardProgress& progress) {
  const int ranks = comm.size(), rank = comm.rank();
  CL_CHECK_EQ(tree.brickCount(), ranks);
  renderer.beginForwarding(tree, rank, viewDepth);
  const int total = renderer.volumeSamples();
  stats = {};
  stats.samplesPerRound =
      forwardSamplesPerRound(renderer.frameWidth(), renderer.frameHeight(), total);
  std::vector<ForwardedPath> inbox;
  PathsByRank out;
  int launched = 0;
  for (int round = 0;; ++round) {
    ForwardRound r;
    auto start = std::chrono::steady_clock::now();
    out.assign(static_cast<std::size_t>(ranks), {});
    renderer.forwardIncoming(inbox, out);
    if (launched < total) {
      r.cameraSamples = std::min(stats.samplesPerRound, total - launched);
      renderer.forwardCamera(launched, r.cameraSamples, out);
      launched += r.cameraSamples;
    }
    r.traceMs = msSince(start);

    start = std::chrono::steady_clock::now();
    std::vector<std::uint64_t> counts(static_cast<std::size_t>(ranks), 0);
    std::size_t outgoing = 0;
    for (int d = 0; d < ranks; ++d)
      if (d != rank) outgoing += out[d].size();
    std::vector<std::byte> send(outgoing * sizeof(ForwardedPath));
    std::size_t at = 0;
    for (int d = 0; d < ranks; ++d) {
      if (d == rank) continue;
      counts[d] = out[d].size();
      std::memcpy(send.data() + at, out[d].data(), out[d].size() * sizeof(ForwardedPath));
      at += out[d].size() * sizeof(ForwardedPath);
    }
    std::vector<std::uint64_t> received;
    const std::vector<std::byte> got = comm.exchange(send, counts, sizeof(ForwardedPath), received);
    // The paths that arrived, then those suspended here.
    inbox.resize(got.size() / sizeof(ForwardedPath) + out[rank].size());
    if (!got.empty()) std::memcpy(inbox.data(), got.data(), got.size());
    std::copy(out[rank].begin(), out[rank].end(),
              inbox.begin() + static_cast<std::ptrdiff_t>(got.size() / sizeof(ForwardedPath)));
    r.pathsSent = outgoing;
    r.bytesSent = send.size();
    r.pathsReceived = got.size() / sizeof(ForwardedPath);
    r.bytesReceived = got.size();
    r.pathsKept = out[rank].size();
    r.inFlight = comm.allreduce(static_cast<std::uint64_t>(inbox.size()), mpi::ReduceOp::kSum);
    r.exchangeMs = msSince(start);
    stats.rounds.push_back(r);
    if (progress) progress(round, launched, total, r.inFlight);
    if (r.inFlight == 0 && launched >= total) break;
  }
  stats.counters = renderer.forwardCounters();
  return renderer.forwardedFragment(counters);
}

}  // namespace cl
