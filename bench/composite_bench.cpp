// bench/composite_bench: sort-last compositing of RGBA16F + depth fragments (12 bytes a pixel) with
// the depth operator, for every strategy with and without active-pixel compression, on dense
// images and on images where each rank covers 10 % of the frame. Beside each time: the bytes a
// rank sent against the model A·(1 − 1/N) (A = the image's bytes), and the bound that the same run
// measures — A·(1 − 1/N) over the MPI point-to-point bandwidth between ranks 0 and 1 — and, as a
// second reference, the same bytes over the rate at which ranks 0 and 1 swap messages both ways at
// once (what a binary-swap round asks of the machine; on shared memory each receiver does its
// own copy, so the two directions share the memory system).
// Every case runs twice: fragments on the heap (pieces move by MPI messages) and fragments in the
// node's shared memory (compositor/frame_memory.hpp: partners on the node read each other's rows in
// place; only headers go by message) — the bytes then move by the reader's loads, so the bound on
// messages is no longer a bound, and the table says so by the memory column.
//   mpirun -n N build/bench/composite_bench [repetitions] [megapixels...]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <vector>

#include "bench/measure.hpp"
#include "compositor/frame_memory.hpp"
#include "compositor/strategy.hpp"
#include "core/host_memory.hpp"
#include "mpi/communicator.hpp"
#include "mpi/environment.hpp"

namespace {

using namespace cl;
using compositor::ChannelType;

using bench::median;

// Bytes per second from rank 1 to rank 0 for a message of `bytes`.
double bandwidth(const mpi::Communicator& world, std::size_t bytes) {
  return static_cast<double>(bytes) / bench::pointToPointSeconds(world, bytes);
}

compositor::Fragment makeFragment(int w, int h, bool sparse, int rank) {
  const compositor::PixelLayout layout({{"R", ChannelType::kFloat16},
                                        {"G", ChannelType::kFloat16},
                                        {"B", ChannelType::kFloat16},
                                        {"A", ChannelType::kFloat16},
                                        {"Z", ChannelType::kFloat32}});
  compositor::Fragment f(w, h, layout);
  std::mt19937 rng(1234 + rank);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  // Sparse: a square of 10 % of the frame at a place of the rank's own.
  const int side = static_cast<int>(std::sqrt(0.1 * w * h));
  const int x0 = static_cast<int>(u(rng) * (w - side)), y0 = static_cast<int>(u(rng) * (h - side));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      if (sparse && (x < x0 || x >= x0 + side || y < y0 || y >= y0 + side)) continue;
      std::byte* p = f.pixel(x, y);
      for (int c = 0; c < 3; ++c) layout.set(p, c, u(rng));
      layout.set(p, 3, 1.0f);
      layout.set(p, 4, 1.0f + 100.0f * u(rng));
    }
  // The producer knows what it drew (a renderer knows its projected bounds).
  if (sparse) f.setActiveBounds({x0, y0, side, side});
  return f;
}

}  // namespace

int main(int argc, char** argv) {
  retainFreedMemory();
  mpi::Environment environment(argc, argv);
  const mpi::Communicator world = mpi::Communicator::world();
  const int repetitions = argc > 1 ? std::max(1, std::atoi(argv[1])) : 3;
  std::vector<double> megapixels;
  for (int i = 2; i < argc; ++i) megapixels.push_back(std::atof(argv[i]));
  if (megapixels.empty()) megapixels = {1, 4, 16};
  const int N = world.size();
  if (world.rank() == 0) {
    std::printf(
        "composite_bench: %d ranks, depth operator, RGBA16F + Z (12 B/pixel), median of %d\n\n", N,
        repetitions);
    std::printf(
        "| MP | ranks | coverage | memory | strategy | compress | ms | MB sent/rank | MB read in "
        "place/rank | model MB A(1-1/N) | achieved GB/s | p2p GB/s | time / bound | swap GB/s | "
        "time / swap bound |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  }
  for (double mp : megapixels) {
    const int w = static_cast<int>(std::lround(std::sqrt(mp * 1e6 * 16.0 / 9.0)));
    const int h = static_cast<int>(std::lround(mp * 1e6 / w));
    const double imageBytes = 12.0 * w * h;
    const double beta = N > 1 ? bandwidth(world, static_cast<std::size_t>(imageBytes / 2)) : 0.0;
    const double swapBeta =
        N > 1 ? imageBytes / 2 /
                    bench::exchangeSeconds(world, static_cast<std::size_t>(imageBytes / 2))
              : 0.0;
    const double modelBytes = imageBytes * (1.0 - 1.0 / N);
    // Room for one fragment a rank (the result stays in it).
    compositor::FrameMemory memory(world, static_cast<std::size_t>(imageBytes) + 64);
    for (bool sparse : {false, true})
      for (bool shared : {false, true}) {
        const compositor::Fragment mine = makeFragment(w, h, sparse, world.rank());
        for (auto strategy : {compositor::Strategy::kDirectSend, compositor::Strategy::kBinarySwap,
                              compositor::Strategy::kRadixK})
          for (bool compress : {false, true}) {
            const compositor::CompositeSettings settings{strategy, {}, compress};
            std::vector<double> ms;
            std::uint64_t sent = 0, read = 0;
            std::string plan;
            for (int r = 0; r < repetitions; ++r) {
              world.barrier();
              // composite() takes its fragment over: the copy of `mine` is made before its clock
              // starts, as a renderer hands over a fresh fragment every frame.
              compositor::Fragment given =
                  shared ? compositor::copiedInto(mine, &memory) : compositor::Fragment(mine);
              world.barrier();
              const auto result = compositor::composite(
                  world, std::move(given), compositor::Operator::kDepthNearest, {}, settings);
              ms.push_back(world.allreduce(result.stats.milliseconds, mpi::ReduceOp::kMax));
              sent = world.allreduce(result.stats.bytesSent, mpi::ReduceOp::kMax);
              read = world.allreduce(result.stats.bytesReadInPlace, mpi::ReduceOp::kMax);
              plan = result.stats.plan;
            }
            if (world.rank() != 0) continue;
            const double t = median(ms);
            const double bound = beta > 0 ? modelBytes / beta * 1e3 : 0.0;
            const double swapBound = swapBeta > 0 ? modelBytes / swapBeta * 1e3 : 0.0;
            std::printf(
                "| %g | %d | %s | %s | %s | %s | %.1f | %.1f | %.1f | %.1f | %.2f | %.2f | %.2f | "
                "%.2f "
                "| %.2f |\n",
                mp, N, sparse ? "10 %" : "dense", shared ? "shared" : "heap", plan.c_str(),
                compress ? "on" : "off", t, sent / 1e6, read / 1e6, modelBytes / 1e6,
                t > 0 ? (sent + read) / (t * 1e6) : 0.0, beta / 1e9, bound > 0 ? t / bound : 0.0,
                swapBeta / 1e9, swapBound > 0 ? t / swapBound : 0.0);
            std::fflush(stdout);
          }
      }
  }
  return 0;
}
