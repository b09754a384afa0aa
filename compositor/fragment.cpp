#include "compositor/fragment.hpp"

#include <algorithm>
#include <cstring>

#include "mpi/check.hpp"

namespace cl::compositor {

Fragment::Fragment(int width, int height, PixelLayout layout)
    : width_(width), height_(height), layout_(std::move(layout)) {
  const std::size_t bytes = pixelCount() * layout_.pixelBytes();
  data_.resize(bytes);
  const auto& id = layout_.identity();
  const bool zero =
      std::all_of(id.begin(), id.end(), [](std::byte b) { return b == std::byte{0}; });
  if (zero || bytes == 0) {
    std::memset(data_.data(), 0, bytes);
    return;
  }
  // Fill by doubling copies: one pixel, two, four, … (memcpy speed, not a per-pixel loop).
  std::memcpy(data_.data(), id.data(), id.size());
  for (std::size_t done = id.size(); done < bytes;) {
    const std::size_t n = std::min(done, bytes - done);
    std::memcpy(data_.data() + done, data_.data(), n);
    done += n;
  }
}

Fragment::Fragment(int width, int height, PixelLayout layout, ByteBuffer&& data)
    : width_(width), height_(height), layout_(std::move(layout)), data_(std::move(data)) {
  CL_CHECK_EQ(data_.size(), pixelCount() * layout_.pixelBytes());
}

}  // namespace cl::compositor
