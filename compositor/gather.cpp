#include "compositor/gather.hpp"

#include <cstdint>
#include <cstring>

#include "mpi/check.hpp"

namespace cl::compositor {

namespace {

// On the wire: x, y, width, height, then the region's floats.
struct Header {
  std::int32_t x, y, width, height;
};

}  // namespace

Image gatherRegions(const mpi::Communicator& comm, const Image& tile, const Region& region,
                    int width, int height, int root) {
  CL_CHECK_EQ(static_cast<std::size_t>(tile.width()) * tile.height(), region.area());
  const Header header{region.x, region.y, region.width, region.height};
  const auto pixels = std::as_bytes(tile.data());
  std::vector<std::byte> block(sizeof(Header) + pixels.size());
  std::memcpy(block.data(), &header, sizeof(Header));
  if (!pixels.empty()) std::memcpy(block.data() + sizeof(Header), pixels.data(), pixels.size());

  auto blocks = comm.gather(block, root);
  if (comm.rank() != root) return {};

  Image frame(width, height, tile.channels());
  std::size_t covered = 0;
  for (const auto& b : blocks) {
    CL_CHECK_GE(b.size(), sizeof(Header));
    Header h;
    std::memcpy(&h, b.data(), sizeof(Header));
    const Region r{h.x, h.y, h.width, h.height};
    if (r.empty()) continue;
    CL_CHECK(r.x >= 0 && r.y >= 0 && r.x + r.width <= width && r.y + r.height <= height);
    const std::size_t rowFloats = static_cast<std::size_t>(r.width) * tile.channelCount();
    CL_CHECK_EQ(b.size(), sizeof(Header) + r.area() * tile.channelCount() * sizeof(float));
    for (int y = 0; y < r.height; ++y) {
      std::memcpy(frame.row(r.y + y).data() + static_cast<std::size_t>(r.x) * tile.channelCount(),
                  b.data() + sizeof(Header) + y * rowFloats * sizeof(float),
                  rowFloats * sizeof(float));
    }
    covered += r.area();
  }
  CL_CHECK_EQ(covered, static_cast<std::size_t>(width) * height);
  return frame;
}

}  // namespace cl::compositor
