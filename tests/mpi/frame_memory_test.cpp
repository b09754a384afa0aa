// The node's shared memory: what a rank stores in its segment, every rank of its node reads in
// place (and no rank of another node); FrameMemory hands out its segment first fit, falls back to
// the heap when full, and takes every buffer back.
#include <gtest/gtest.h>

#include <cstring>
#include <utility>

#include "compositor/fragment.hpp"
#include "compositor/frame_memory.hpp"
#include "mpi/shared_window.hpp"
#include "tests/mpi/mpi_environment.hpp"

namespace cl {
namespace {

TEST(SharedWindow, NodePartnersReadEachOthersSegmentsInPlace) {
  const mpi::Communicator comm = mpi::Communicator::world();
  const int P = comm.size(), me = comm.rank();
  for (int colour : {-1, 0, 1}) {
    // colour 1: "nodes" of two ranks (me / 2); otherwise the one node.
    mpi::SharedWindow window(comm, 1000 + 8 * static_cast<std::size_t>(me),
                             colour == 1 ? me / 2 : colour);
    const std::span<std::byte> mine = window.mine();
    ASSERT_EQ(mine.size(), 1000 + 8 * static_cast<std::size_t>(me));
    for (std::size_t i = 0; i < mine.size(); ++i)
      mine[i] = static_cast<std::byte>((i * 7 + static_cast<std::size_t>(me) * 31) & 0xff);
    window.sync();
    comm.barrier();
    window.sync();
    for (int r = 0; r < P; ++r) {
      const bool sameNode = colour != 1 || r / 2 == me / 2;
      const std::span<const std::byte> theirs = window.of(r);
      EXPECT_EQ(window.nodeOf(r), colour == 1 ? (r / 2) * 2 : 0) << "rank " << r;
      if (!sameNode) {
        EXPECT_TRUE(theirs.empty()) << "rank " << r << " is on another node";
        continue;
      }
      ASSERT_EQ(theirs.size(), 1000 + 8 * static_cast<std::size_t>(r));
      std::size_t wrong = 0;
      for (std::size_t i = 0; i < theirs.size(); ++i)
        wrong +=
            theirs[i] != static_cast<std::byte>((i * 7 + static_cast<std::size_t>(r) * 31) & 0xff);
      EXPECT_EQ(wrong, 0u) << "rank " << r << "'s segment as read by rank " << me;
    }
    comm.barrier();  // nobody frees the window while another still reads
  }
}

TEST(FrameMemory, HandsOutItsSegmentFirstFitAndFallsBackToTheHeap) {
  const mpi::Communicator comm = mpi::Communicator::world();
  compositor::FrameMemory memory(comm, 1024);
  const std::byte* base = memory.window().mine().data();
  using compositor::ByteBuffer;
  using compositor::DefaultInitAllocator;
  const DefaultInitAllocator<std::byte> from(&memory);
  {
    ByteBuffer a(300, from), b(300, from);
    EXPECT_EQ(memory.offsetOf(a.data(), a.size()), std::optional<std::size_t>(0));
    EXPECT_EQ(memory.offsetOf(b.data(), b.size()), std::optional<std::size_t>(320));  // 64-aligned
    ByteBuffer c(500, from);  // 640 + 500 > 1024: the heap
    EXPECT_FALSE(memory.offsetOf(c.data(), c.size()).has_value());
    EXPECT_EQ(memory.inUse(), 600u);
    a = ByteBuffer();  // gives [0, 300) back
    ByteBuffer d(256, from);
    EXPECT_EQ(d.data(), base);  // first fit: the freed gap
    // A copy is on the heap; a move keeps the memory where it is.
    const ByteBuffer copy = d;
    EXPECT_FALSE(memory.offsetOf(copy.data(), copy.size()).has_value());
    const ByteBuffer moved = std::move(d);
    EXPECT_EQ(moved.data(), base);
    EXPECT_EQ(moved.get_allocator().source, &memory);
  }
  EXPECT_EQ(memory.inUse(), 0u);
  // A fragment made there, and its conversion, land in the segment while it has room.
  {
    const compositor::PixelLayout layout(
        {{"R", compositor::ChannelType::kFloat16}, {"Z", compositor::ChannelType::kFloat32}});
    compositor::Fragment f(10, 10, layout, &memory);  // 600 bytes
    EXPECT_TRUE(memory.offsetOf(f.bytes().data(), f.bytes().size()).has_value());
    EXPECT_EQ(f.get(3, 4, 1), layout.get(layout.identity().data(), 1));
    const compositor::Fragment wide = converted(f, compositor::PixelLayout::floats({"R", "Z"}));
    EXPECT_FALSE(memory.offsetOf(wide.bytes().data(), wide.bytes().size()).has_value())
        << "800 more bytes do not fit beside 600 in 1024";
    const compositor::Fragment small = compositor::copiedInto(compositor::Fragment(5, 5, layout),
                                                              &memory);  // 150 bytes fit after 640
    EXPECT_EQ(memory.offsetOf(small.bytes().data(), small.bytes().size()),
              std::optional<std::size_t>(640));
  }
  EXPECT_EQ(memory.inUse(), 0u);
}

}  // namespace
}  // namespace cl
