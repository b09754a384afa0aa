#include "compositor/redistribute.hpp"

#include <algorithm>
#include <cstring>
#include <vector>

#include "compositor/tags.hpp"
#include "core/check.hpp"
#include "mpi/requests.hpp"

namespace cl::compositor {

namespace {

// Calls f(k, piece) for every block k of `source` that meets `region`, in increasing k, with
// piece = the block ∩ region — the order in which both ends of a message pack and unpack.
template <class F>
void forEachPiece(const decomp::BlockInterleave& plan, const Region& region, int source, F&& f) {
  const Region r = region.intersected({0, 0, plan.width(), plan.height()});
  if (r.empty()) return;
  const int s = plan.size(), n = plan.ranks(), columns = plan.columns();
  for (int by = r.y / s; by <= (r.y + r.height - 1) / s; ++by) {
    const int bx0 = r.x / s, bx1 = (r.x + r.width - 1) / s;
    // The first column at or after bx0 whose block index is ≡ source (mod n).
    const int residue = ((source - (by * columns + bx0)) % n + n) % n;
    for (int bx = bx0 + residue; bx <= bx1; bx += n) {
      const int k = by * columns + bx;
      f(k, plan.block(k).intersected(r));
    }
  }
}

std::size_t pieceBytes(const decomp::BlockInterleave& plan, const Region& region, int source,
                       std::size_t pixelBytes) {
  std::size_t bytes = 0;
  forEachPiece(plan, region, source,
               [&](int, const Region& piece) { bytes += piece.area() * pixelBytes; });
  return bytes;
}

// Copies the rows of block k's `piece` out of the compact image to `to`, rows `stride` bytes
// apart.
void copyPiece(const decomp::BlockInterleave& plan, int k, const Region& piece,
               const Fragment& compact, std::byte* to, std::size_t stride) {
  const Region b = plan.block(k);
  const int cx = plan.compactX(k) + piece.x - b.x, cy = plan.compactY(k) + piece.y - b.y;
  const std::size_t rowBytes = piece.width * compact.layout().pixelBytes();
  for (int y = 0; y < piece.height; ++y, to += stride)
    std::memcpy(to, compact.pixel(cx, cy + y), rowBytes);
}

}  // namespace

Fragment redistribute(const mpi::Communicator& comm, const decomp::BlockInterleave& plan,
                      const Fragment& compact, std::span<const Region> regions) {
  CL_CHECK_EQ(plan.ranks(), comm.size());
  std::vector<int> owners(static_cast<std::size_t>(plan.ranks()));
  for (int c = 0; c < plan.ranks(); ++c) owners[c] = c;
  return redistribute(comm, plan, owners, std::span(&compact, 1), compact.layout(), regions);
}

Fragment redistribute(const mpi::Communicator& given, const decomp::BlockInterleave& plan,
                      std::span<const int> owners, std::span<const Fragment> chunks,
                      const PixelLayout& layout, std::span<const Region> regions) {
  const mpi::Communicator& comm = given.isolated();
  const int P = comm.size(), me = comm.rank(), C = plan.ranks();
  CL_CHECK_EQ(static_cast<int>(owners.size()), C);
  CL_CHECK_EQ(static_cast<int>(regions.size()), P);
  // Every rank's chunks, in increasing order; this rank's images in that order.
  std::vector<std::vector<int>> chunksOf(P);
  for (int c = 0; c < C; ++c) {
    CL_CHECK(owners[c] >= 0 && owners[c] < P);
    chunksOf[owners[c]].push_back(c);
  }
  const std::vector<int>& mineChunks = chunksOf[me];
  CL_CHECK_EQ(mineChunks.size(), chunks.size());
  for (std::size_t i = 0; i < chunks.size(); ++i) {
    CL_CHECK_EQ(chunks[i].width(), plan.compactWidth());
    CL_CHECK_EQ(chunks[i].height(), plan.compactHeight(mineChunks[i]));
    CL_CHECK(chunks[i].layout() == layout);
  }
  const std::size_t pixelBytes = layout.pixelBytes();
  const Region& mine = regions[me];
  Fragment out(mine.width, mine.height, layout);
  const std::size_t outStride = mine.width * pixelBytes;
  // Bytes of the pieces of `source`'s chunks inside `region`, in its chunks' order.
  auto bytesFrom = [&](int source, const Region& region) {
    std::size_t bytes = 0;
    for (int c : chunksOf[source]) bytes += pieceBytes(plan, region, c, pixelBytes);
    return bytes;
  };
  auto unpack = [&](int source, const std::byte* from) {
    for (int c : chunksOf[source])
      forEachPiece(plan, mine, c, [&](int, const Region& piece) {
        const std::size_t rowBytes = piece.width * pixelBytes;
        for (int y = 0; y < piece.height; ++y, from += rowBytes)
          std::memcpy(out.pixel(piece.x - mine.x, piece.y - mine.y + y), from, rowBytes);
      });
  };

  std::vector<std::vector<std::byte>> outgoing(P), incoming(P);
  mpi::RequestSet messages(comm);
  for (int r = 0; r < P; ++r) {
    if (r == me) continue;
    incoming[r].resize(bytesFrom(r, mine));
    if (!incoming[r].empty()) messages.recv(incoming[r], r, tags::kRedistribute);
    std::vector<std::byte>& send = outgoing[r];
    send.resize(bytesFrom(me, regions[r]));
    if (send.empty()) continue;
    std::byte* to = send.data();
    for (std::size_t i = 0; i < mineChunks.size(); ++i)
      forEachPiece(plan, regions[r], mineChunks[i], [&](int k, const Region& piece) {
        copyPiece(plan, k, piece, chunks[i], to, piece.width * pixelBytes);
        to += piece.area() * pixelBytes;
      });
    messages.send(send, r, tags::kRedistribute);
  }
  // This rank's own chunks in its region while the messages move.
  for (std::size_t i = 0; i < mineChunks.size(); ++i)
    forEachPiece(plan, mine, mineChunks[i], [&](int k, const Region& piece) {
      copyPiece(plan, k, piece, chunks[i], out.pixel(piece.x - mine.x, piece.y - mine.y),
                outStride);
    });
  messages.waitAll();
  for (int r = 0; r < P; ++r)
    if (r != me && !incoming[r].empty()) unpack(r, incoming[r].data());
  return out;
}

}  // namespace cl::compositor
