#include "node/frame/forward_rounds.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cstring>

#include "core/check.hpp"
#include "mpi/arrival.hpp"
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

// How long a rank that arrives tests the others' arrival before it launches another unit.
constexpr double kArrivalTestMs = 0.5;

}  // namespace

int forwardSamplesPerBatch(int width, int height, int samples) {
  const long long pixels = std::max(1LL, static_cast<long long>(width) * height);
  // A row of the batch's items must fit the outgoing queue (ForwardPass::cameraRows).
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
  stats.samplesPerBatch = forwardSamplesPerBatch(width, height, total);
  // The camera work in units of one job: each batch of samples over bands of rows.
  struct CameraUnit {
    int first, samples, y0, rows;
  };
  // A batch's bands are launched in bit-reversed order, spread over the frame: a unit's cost
  // depends on how much of the volume its rows see, and the running mean of the units' times is
  // the pacing's estimate of the next one's.
  std::vector<CameraUnit> units;
  for (int s = 0; s < total; s += stats.samplesPerBatch) {
    const int n = std::min(stats.samplesPerBatch, total - s);
    const int rows = renderer.forwardCameraRows(n);
    const int bands = (height + rows - 1) / rows;
    int bits = 0;
    while ((1 << bits) < bands) ++bits;
    for (int i = 0; i < (1 << bits); ++i) {
      int band = 0;
      for (int b = 0; b < bits; ++b) band |= ((i >> b) & 1) << (bits - 1 - b);
      if (band < bands) units.push_back({s, n, band * rows, std::min(rows, height - band * rows)});
    }
  }
  stats.cameraUnits = static_cast<int>(units.size());
  const double unitsPerBatch =
      static_cast<double>(units.size()) /
      static_cast<double>((total + stats.samplesPerBatch - 1) / stats.samplesPerBatch);
  std::size_t next = 0;
  // Measured on this rank: a camera unit's mean time, an incoming path's (the last round's).
  double unitMs = 0.0, pathMs = 0.0;
  int unitsTimed = 0;
  double budgetMs = 0.0;  // round 0: one unit each, nothing known yet
  std::vector<ForwardedPath> inbox;
  PathsByRank out;
  std::uint64_t launchedUnits = 0;
  for (int round = 0;; ++round) {
    ForwardRound r;
    r.budgetMs = budgetMs;
    const auto start = std::chrono::steady_clock::now();
    out.assign(static_cast<std::size_t>(ranks), {});
    if (!inbox.empty()) {
      renderer.forwardIncoming(inbox, out);
      r.incomingMs = msSince(start);
      pathMs = r.incomingMs / static_cast<double>(inbox.size());
    }
    const auto launchUnit = [&] {
      const CameraUnit& u = units[next++];
      const auto unitStart = std::chrono::steady_clock::now();
      renderer.forwardCamera(u.first, u.samples, u.y0, u.rows, out);
      unitMs += (msSince(unitStart) - unitMs) / ++unitsTimed;
      ++r.cameraUnits;
      r.cameraPixelSamples += static_cast<std::uint64_t>(u.rows) * width * u.samples;
    };
    // Camera units: one at least (while any is left), more while the budget has room for one;
    // then, until every rank is through its budget, one more at a time instead of waiting (the
    // round's busiest rank never waits for one that predicted less than it took).
    while (next < units.size() && (r.cameraUnits == 0 || msSince(start) + unitMs <= budgetMs))
      launchUnit();
    mpi::Arrival arrived(comm);
    // (The barrier completes as the ranks test it: a rank that arrives last sees it done within
    // a few tests, so it tests for a moment before it takes another unit.)
    const auto arrival = std::chrono::steady_clock::now();
    while (next < units.size() && !arrived.done())
      if (msSince(arrival) > kArrivalTestMs) launchUnit();
    r.traceMs = msSince(start);

    const auto exchangeStart = std::chrono::steady_clock::now();
    arrived.wait();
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
    // The next round's budget: the longest round a rank predicts for itself, or the share of the
    // camera work left that spreads it over the paced rounds — at most a batch's units, so that a
    // long render's rounds (and the paths a round sends) stay bounded — whichever is longer.
    const double left = static_cast<double>(units.size() - next) * unitMs;
    std::array<double, 2> longest = {
        static_cast<double>(inbox.size()) * pathMs + (next < units.size() ? unitMs : 0.0),
        std::min(left / std::max(1, kPacedRounds - 1 - round), unitsPerBatch * unitMs)};
    comm.allreduce(std::span<double>(longest), mpi::ReduceOp::kMax);
    budgetMs = std::max(longest[0], longest[1]);
    std::array<std::uint64_t, 2> counts = {inbox.size(), static_cast<std::uint64_t>(r.cameraUnits)};
    comm.allreduce(std::span<std::uint64_t>(counts), mpi::ReduceOp::kSum);
    r.inFlight = counts[0];
    launchedUnits += counts[1];
    r.exchangeMs = msSince(exchangeStart);
    stats.rounds.push_back(r);
    const std::uint64_t allUnits = static_cast<std::uint64_t>(units.size()) * ranks;
    if (progress) progress(round, launchedUnits, allUnits, r.inFlight);
    if (r.inFlight == 0 && launchedUnits == allUnits) break;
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
