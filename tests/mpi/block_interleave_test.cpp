// Redistributing blocks dealt round-robin: for every sub-communicator size, odd image sizes and
// region sets (the tile grid, full-width bands, regions that overlap or leave pixels out), every
// rank's region equals the frame the blocks were cut from, bit for bit, and a rank sends exactly
// the pixels of its blocks that lie in other ranks' regions.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <random>
#include <vector>

#include <chrono>
#include <thread>

#include "compositor/redistribute.hpp"
#include "decomp/tile_grid.hpp"
#include "mpi/work_counter.hpp"
#include "tests/mpi/mpi_environment.hpp"

namespace cl {
namespace {

const compositor::PixelLayout& layout() {
  static const compositor::PixelLayout kLayout =
      compositor::PixelLayout::floats({"R", "G", "B", "A"});
  return kLayout;
}

compositor::Fragment randomFrame(int w, int h, unsigned seed) {
  compositor::Fragment frame(w, h, layout());
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-1e3f, 1e3f);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 4; ++c) frame.set(x, y, c, u(rng));
  return frame;
}

// What a rank traced: its blocks of `frame`, at their places in its compact image.
compositor::Fragment compactOf(const compositor::Fragment& frame,
                               const decomp::BlockInterleave& plan, int rank) {
  compositor::Fragment compact(plan.compactWidth(), plan.compactHeight(rank), layout());
  for (int k = rank; k < plan.blockCount(); k += plan.ranks()) {
    const Region b = plan.block(k);
    for (int y = 0; y < b.height; ++y)
      for (int x = 0; x < b.width; ++x)
        std::memcpy(compact.pixel(plan.compactX(k) + x, plan.compactY(k) + y),
                    frame.pixel(b.x + x, b.y + y), layout().pixelBytes());
  }
  return compact;
}

// Rows of `got` (a rank's region) that differ from the frame under `region`.
std::size_t differingRows(const compositor::Fragment& got, const compositor::Fragment& frame,
                          const Region& region) {
  std::size_t differing = 0;
  for (int y = 0; y < region.height; ++y)
    differing += std::memcmp(got.pixel(0, y), frame.pixel(region.x, region.y + y),
                             region.width * layout().pixelBytes()) != 0;
  return differing;
}

std::vector<std::vector<Region>> regionSets(int n, int w, int h) {
  std::vector<std::vector<Region>> sets{decomp::tileRegions(n, w, h)};
  std::vector<Region> bands, odd;
  for (int r = 0; r < n; ++r) {
    bands.push_back({0, r * h / n, w, (r + 1) * h / n - r * h / n});
    // Overlapping, leaving pixels out, some empty: regions need not tile the frame.
    const int y = (2 * r) % h;
    odd.push_back(r % 3 == 2 ? Region{}
                             : Region{r % w, y, w - r % w, std::min((h + 1) / 2, h - y)});
  }
  sets.push_back(bands);
  sets.push_back(odd);
  return sets;
}

TEST(BlockInterleave, RegionsReassembleExactly) {
  const mpi::Communicator world = mpi::Communicator::world();
  for (int n = 1; n <= world.size(); ++n) {
    const mpi::Communicator comm = testing::firstRanks(world, n);
    if (!comm.valid()) continue;
    for (auto [w, h] : {std::pair{1, 1}, {257, 129}, {31, 2}, {803, 450}})
      for (int size : {8, 5}) {
        const decomp::BlockInterleave plan(w, h, n, size);
        const compositor::Fragment frame = randomFrame(w, h, static_cast<unsigned>(w * 7 + h));
        int set = 0;
        for (const std::vector<Region>& regions : regionSets(n, w, h)) {
          const Region& mine = regions[comm.rank()];
          const std::uint64_t before = comm.bytesSent();
          const compositor::Fragment got =
              compositor::redistribute(comm, plan, compactOf(frame, plan, comm.rank()), regions);
          const std::uint64_t sent = comm.bytesSent() - before;
          ASSERT_EQ(got.width(), mine.width);
          ASSERT_EQ(got.height(), mine.height);
          EXPECT_EQ(differingRows(got, frame, mine), 0u)
              << n << " ranks, " << w << "x" << h << ", set " << set;
          // Sent: every pixel of this rank's blocks in each other rank's region, once per region.
          std::uint64_t expected = 0;
          for (int r = 0; r < n; ++r) {
            if (r == comm.rank()) continue;
            for (int k = comm.rank(); k < plan.blockCount(); k += n) {
              const Region b = plan.block(k);
              for (int y = b.y; y < b.y + b.height; ++y)
                for (int x = b.x; x < b.x + b.width; ++x)
                  expected += regions[r].contains(x, y) ? layout().pixelBytes() : 0;
            }
          }
          EXPECT_EQ(sent, expected) << n << " ranks, " << w << "x" << h << ", set " << set;
          ++set;
        }
      }
  }
}

// Chunks taken as ranks become free: a plan of C chunks (C not a multiple of the rank count), each
// traced by an arbitrary owner — some ranks own none, some several — reassembles bit for bit.
TEST(BlockInterleave, ChunksOfAnyOwnersReassembleExactly) {
  const mpi::Communicator world = mpi::Communicator::world();
  for (int n = 1; n <= world.size(); ++n) {
    const mpi::Communicator comm = testing::firstRanks(world, n);
    if (!comm.valid()) continue;
    for (auto [w, h] : {std::pair{1, 1}, {257, 129}, {803, 450}}) {
      const int C = 3 * n + 1;
      const decomp::BlockInterleave plan(w, h, C);
      const compositor::Fragment frame = randomFrame(w, h, static_cast<unsigned>(w + h * 3));
      std::mt19937 rng(static_cast<unsigned>(n * 1000 + w));  // the same owners on every rank
      std::vector<int> owners(C);
      for (int& o : owners) o = static_cast<int>(rng() % static_cast<unsigned>(n));
      if (n > 1) owners[0] = owners[1] = n - 1;  // one rank with several chunks in a row
      std::vector<compositor::Fragment> mine;
      for (int c = 0; c < C; ++c)
        if (owners[c] == comm.rank()) mine.push_back(compactOf(frame, plan, c));
      for (const std::vector<Region>& regions : regionSets(n, w, h)) {
        const Region& region = regions[comm.rank()];
        const compositor::Fragment got =
            compositor::redistribute(comm, plan, owners, mine, layout(), regions);
        ASSERT_EQ(got.width(), region.width);
        ASSERT_EQ(got.height(), region.height);
        EXPECT_EQ(differingRows(got, frame, region), 0u)
            << n << " ranks, " << w << "x" << h << ", " << C << " chunks";
      }
    }
  }
}

// The shared counter: over several frames (the two counters alternating, ranks drawing at
// different speeds and a fast rank starting the next frame while others are in this one), every
// piece of a frame is drawn by exactly one rank, and each rank's draws come in increasing order.
TEST(WorkCounter, EveryPieceIsDrawnOnceAFrame) {
  const mpi::Communicator world = mpi::Communicator::world();
  for (int n = 1; n <= world.size(); ++n) {
    const mpi::Communicator comm = testing::firstRanks(world, n);
    if (!comm.valid()) continue;
    mpi::WorkCounter counter(comm);
    std::mt19937 rng(static_cast<unsigned>(17 + comm.rank()));
    for (int frame = 0; frame < 5; ++frame) {
      const int pieces = 3 * n + frame;
      std::vector<std::int32_t> drawn(static_cast<std::size_t>(pieces), 0);
      int last = -1;
      for (int p = counter.next(pieces); p >= 0; p = counter.next(pieces)) {
        ASSERT_LT(p, pieces);
        EXPECT_GT(p, last);
        last = p;
        ++drawn[p];
        // Rank 0 slowest: the others take more.
        std::this_thread::sleep_for(
            std::chrono::microseconds(comm.rank() == 0 ? 3000 : rng() % 500));
      }
      comm.allreduce(std::span<std::int32_t>(drawn), mpi::ReduceOp::kSum);
      for (int p = 0; p < pieces; ++p)
        EXPECT_EQ(drawn[p], 1) << "piece " << p << " of frame " << frame;
      comm.barrier();
      counter.frameDone();
    }
  }
}

}  // namespace
}  // namespace cl
