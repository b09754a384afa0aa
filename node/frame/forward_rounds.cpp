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
  auto addRecords = [&](std::span<const DepositRecord> records) {
    for (const DepositRecord& d : records) {
      const int row = height - 1 - static_cast<int>(d.pixel / static_cast<std::uint32_t>(width));
      const int x = static_cast<int>(d.pixel % static_cast<std::uint32_t>(width));
      CL_CHECK(row >= owners->band.y && row < owners->band.y + owners->band.height);
      double* px = &band[(static_cast<std::size_t>(row - owners->band.y) * width + x) * 4];
      for (int c = 0; c < 4; ++c) px[c] += d.sum[c];
    }
  };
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
    if (owners) {
      // This round's deposit records to the owners of their rows (this rank's kept here).
      std::vector<std::vector<DepositRecord>> byOwner(static_cast<std::size_t>(ranks));
      for (const DepositRecord& d : renderer.takeForwardRecords()) {
        const int row = height - 1 - static_cast<int>(d.pixel / static_cast<std::uint32_t>(width));
        byOwner[static_cast<std::size_t>(owners->rowOwner[row])].push_back(d);
      }
      addRecords(byOwner[rank]);
      std::vector<std::uint64_t> recordCounts(static_cast<std::size_t>(ranks), 0);
      std::vector<std::byte> records;
      for (int d = 0; d < ranks; ++d) {
        if (d == rank) continue;
        recordCounts[d] = byOwner[d].size();
        const auto* bytes = reinterpret_cast<const std::byte*>(byOwner[d].data());
        records.insert(records.end(), bytes, bytes + byOwner[d].size() * sizeof(DepositRecord));
      }
      std::vector<std::uint64_t> from;
      const std::vector<std::byte> arrived =
          comm.exchange(records, recordCounts, sizeof(DepositRecord), from);
      std::vector<DepositRecord> theirs(arrived.size() / sizeof(DepositRecord));
      if (!arrived.empty()) std::memcpy(theirs.data(), arrived.data(), arrived.size());
      addRecords(theirs);
      r.recordBytesSent = records.size();
    }
    r.inFlight = comm.allreduce(static_cast<std::uint64_t>(inbox.size()), mpi::ReduceOp::kSum);
    r.exchangeMs = msSince(start);
    stats.rounds.push_back(r);
    if (progress) progress(round, launched, total, r.inFlight);
    if (r.inFlight == 0 && launched >= total) break;
  }
  stats.counters = renderer.forwardCounters();
  if (!owners) return renderer.forwardedFragment(counters);
  counters = renderer.volumeCounters();
  compositor::Fragment result(width, owners->band.height, volumeLayout());
  const double inv = 1.0 / total;
  int x0 = width, y0 = owners->band.height, x1 = -1, y1 = -1;
  for (int y = 0; y < owners->band.height; ++y) {
    auto* px = reinterpret_cast<float*>(result.pixel(0, y));
    for (int x = 0; x < width; ++x, px += 4) {
      const double* sum = &band[(static_cast<std::size_t>(y) * width + x) * 4];
      bool any = false;
      for (int c = 0; c < 4; ++c) {
        px[c] = static_cast<float>(sum[c] * inv);
        any = any || sum[c] != 0.0;
      }
      if (any)
        x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
    }
  }
  result.setActiveBounds(x1 < 0 ? Region{} : Region{x0, y0, x1 - x0 + 1, y1 - y0 + 1});
  return result;
}

}  // namespace cl
