#include "compositor/gather.hpp"

#include <cstdint>
#include <cstring>

#include "compositor/tags.hpp"
#include "core/check.hpp"

namespace cl::compositor {

namespace {

struct Header {
  std::int32_t x, y, width, height;
};

}  // namespace

void gatherRows(const mpi::Communicator& given, const std::byte* region, const Region& where,
                std::size_t pixelBytes, std::byte* frame, int width, int height, int root) {
  const mpi::Communicator& comm = given.isolated();
  // Every rank's region to the root (16 bytes each), then each region goes straight into its
  // place in the root's frame: one copy per byte, no staging buffer.
  const Header header{where.x, where.y, where.width, where.height};
  const auto headers = comm.gather(std::as_bytes(std::span(&header, 1)), root);
  const std::size_t regionRow = static_cast<std::size_t>(where.width) * pixelBytes;
  if (comm.rank() != root) {
    if (!where.empty())
      comm.send(std::span(region, where.area() * pixelBytes), root, tags::kGather);
    return;
  }
  const std::size_t frameRow = static_cast<std::size_t>(width) * pixelBytes;
  std::size_t covered = 0;
  for (int r = 0; r < comm.size(); ++r) {
    CL_CHECK_EQ(headers[r].size(), sizeof(Header));
    Header h;
    std::memcpy(&h, headers[r].data(), sizeof(Header));
    const Region rr{h.x, h.y, h.width, h.height};
    if (rr.empty()) continue;
    CL_CHECK(rr.x >= 0 && rr.y >= 0 && rr.x + rr.width <= width && rr.y + rr.height <= height);
    covered += rr.area();
    std::byte* first = frame + rr.y * frameRow + rr.x * pixelBytes;
    if (r == root) {
      for (int y = 0; y < rr.height; ++y)
        std::memcpy(first + y * frameRow, region + y * regionRow, regionRow);
      continue;
    }
    comm.recvRows(first, rr.height, rr.width * pixelBytes, frameRow, r, tags::kGather);
  }
  CL_CHECK_EQ(covered, static_cast<std::size_t>(width) * height);
}

Image gatherRegions(const mpi::Communicator& comm, const Image& tile, const Region& region,
                    int width, int height, int root) {
  CL_CHECK_EQ(static_cast<std::size_t>(tile.width()) * tile.height(), region.area());
  Image frame = comm.rank() == root ? Image(width, height, tile.channels()) : Image();
  gatherRows(comm, reinterpret_cast<const std::byte*>(tile.data().data()), region,
             tile.channels().size() * sizeof(float),
             comm.rank() == root ? reinterpret_cast<std::byte*>(frame.data().data()) : nullptr,
             width, height, root);
  return frame;
}

}  // namespace cl::compositor
