#include "compositor/gather.hpp"

#include <cstdint>
#include <cstring>

#include "mpi/check.hpp"

namespace cl::compositor {

namespace {

constexpr int kTileTag = 4101;

struct Header {
  std::int32_t x, y, width, height;
};

}  // namespace

Image gatherRegions(const mpi::Communicator& comm, const Image& tile, const Region& region,
                    int width, int height, int root) {
  CL_CHECK_EQ(static_cast<std::size_t>(tile.width()) * tile.height(), region.area());
  // Every rank's region to the root (16 bytes each), then each tile goes straight into its place
  // in the root's frame: one copy per byte, no staging buffer.
  const Header header{region.x, region.y, region.width, region.height};
  const auto headers = comm.gather(std::as_bytes(std::span(&header, 1)), root);
  if (comm.rank() != root) {
    if (!region.empty()) comm.send(tile.data(), root, kTileTag);
    return {};
  }

  Image frame(width, height, tile.channels());
  const std::size_t pixelBytes = tile.channels().size() * sizeof(float);
  std::size_t covered = 0;
  for (int r = 0; r < comm.size(); ++r) {
    CL_CHECK_EQ(headers[r].size(), sizeof(Header));
    Header h;
    std::memcpy(&h, headers[r].data(), sizeof(Header));
    const Region rr{h.x, h.y, h.width, h.height};
    if (rr.empty()) continue;
    CL_CHECK(rr.x >= 0 && rr.y >= 0 && rr.x + rr.width <= width && rr.y + rr.height <= height);
    covered += rr.area();
    if (r == root) {
      frame.paste(tile, rr.x, rr.y);
      continue;
    }
    auto* first = reinterpret_cast<std::byte*>(frame.row(rr.y).data()) + rr.x * pixelBytes;
    comm.recvRows(first, rr.height, rr.width * pixelBytes, width * pixelBytes, r, kTileTag);
  }
  CL_CHECK_EQ(covered, static_cast<std::size_t>(width) * height);
  return frame;
}

}  // namespace cl::compositor
