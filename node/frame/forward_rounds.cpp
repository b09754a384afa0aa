#include "node/frame/forward_rounds.hpp"

#include <algorithm>
#include <chrono>
#include <cstring>

#include "core/check.hpp"
#include "node/render/channels.hpp"

namespace cl {

namespace {

double msSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
      .count();
}

// Every rank's elements for the others (byRank[d] for rank d; this rank's own entry stays) in one
// exchange; returns what the others sent this rank, and sets `bytesSent`.
template <class T>
std::vector<T> exchangeByRank(const mpi::Communicator& comm,
                              const std::vector<std::vector<T>>& byRank, std::uint64_t& bytesSent) {
  const int ranks = comm.size(), rank = comm.rank();
  std::vector<std::uint64_t> counts(static_cast<std::size_t>(ranks), 0);
  std::vector<std::byte> send;
  for (int d = 0; d < ranks; ++d) {
    if (d == rank) continue;
    counts[d] = byRank[d].size();
    const auto* bytes = reinterpret_cast<const std::byte*>(byRank[d].data());
    send.insert(send.end(), bytes, bytes + byRank[d].size() * sizeof(T));
  }
  std::vector<std::uint64_t> from;
  const std::vector<std::byte> got = comm.exchange(send, counts, sizeof(T), from);
  bytesSent = send.size();
  std::vector<T> out(got.size() / sizeof(T));
  if (!got.empty()) std::memcpy(out.data(), got.data(), got.size());
  return out;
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
                                   const ForwardProgress& progress, const DepositOwners* owners) {
  const int ranks = comm.size(), rank = comm.rank();
  CL_CHECK_EQ(tree.brickCount(), ranks);
  renderer.beginForwarding(tree, rank, viewDepth, owners != nullptr);
  const int width = renderer.frameWidth(), height = renderer.frameHeight();
  // Owner mode: the band's sums, in double (records arrive in any order).
  std::vector<double> band;
  if (owners) {
    CL_CHECK_EQ(owners->rowOwner.size(), static_cast<std::size_t>(height));
    band.assign(static_cast<std::size_t>(owners->band.height) * width * 4, 0.0);
  }
  // A record's image row (rows from the top; its pixel counts GL rows).
  const auto rowOf = [&](const DepositRecord& d) {
    return height - 1 - static_cast<int>(d.pixel / static_cast<std::uint32_t>(width));
  };
  auto addRecords = [&](std::span<const DepositRecord> records) {
    for (const DepositRecord& d : records) {
      const int row = rowOf(d);
      const int x = static_cast<int>(d.pixel % static_cast<std::uint32_t>(width));
      CL_CHECK(row >= owners->band.y && row < owners->band.y + owners->band.height);
      double* px = &band[(static_cast<std::size_t>(row - owners->band.y) * width + x) * 4];
      for (int c = 0; c < 4; ++c) px[c] += d.sum[c];
    }
  };
  const int total = renderer.volumeSamples();
  stats = {};
  stats.samplesPerRound = forwardSamplesPerRound(width, height, total);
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
    // The paths that arrived, then those suspended here.
    inbox = exchangeByRank(comm, out, r.bytesSent);
    r.pathsReceived = inbox.size();
    r.bytesReceived = inbox.size() * sizeof(ForwardedPath);
    r.pathsSent = r.bytesSent / sizeof(ForwardedPath);
    r.pathsKept = out[rank].size();
    inbox.insert(inbox.end(), out[rank].begin(), out[rank].end());
    if (owners) {
      // This round's deposit records to the owners of their rows (this rank's kept here).
      std::vector<std::vector<DepositRecord>> byOwner(static_cast<std::size_t>(ranks));
      for (const DepositRecord& d : renderer.takeForwardRecords())
        byOwner[static_cast<std::size_t>(owners->rowOwner[rowOf(d)])].push_back(d);
      addRecords(byOwner[rank]);
      addRecords(exchangeByRank(comm, byOwner, r.recordBytesSent));
    }
    r.inFlight = comm.allreduce(static_cast<std::uint64_t>(inbox.size()), mpi::ReduceOp::kSum);
    r.exchangeMs = msSince(start);
    stats.rounds.push_back(r);
    if (progress) progress(round, launched, total, r.inFlight);
    if (r.inFlight == 0 && launched >= total) break;
  }
  stats.counters = renderer.forwardCounters();
  counters = renderer.volumeCounters();
  if (!owners) return renderer.forwardedFragment();
  compositor::Fragment result(width, owners->band.height, volumeLayout());
  const double inv = 1.0 / total;
  for (int y = 0; y < owners->band.height; ++y) {
    auto* px = reinterpret_cast<float*>(result.pixel(0, y));
    const double* sum = &band[static_cast<std::size_t>(y) * width * 4];
    for (int i = 0; i < 4 * width; ++i) px[i] = static_cast<float>(sum[i] * inv);
  }
  result.fitActiveBoundsToNonZero();
  return result;
}

}  // namespace cl
