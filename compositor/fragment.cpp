#include "compositor/fragment.hpp"

#include <algorithm>
#include <cstring>

namespace cl::compositor {

Fragment::Fragment(int width, int height, PixelLayout layout)
    : width_(width), height_(height), layout_(std::move(layout)) {
  const std::size_t bytes = pixelCount() * layout_.pixelBytes();
  data_.resize(bytes);
  const auto& id = layout_.identity();
  const bool zero = std::all_of(id.begin(), id.end(), [](std::byte b) { return b == std::byte{0}; });
  if (zero) {
    std::memset(data_.data(), 0, bytes);
  } else {
    for (std::size_t i = 0; i < pixelCount(); ++i)
      std::memcpy(data_.data() + i * layout_.pixelBytes(), id.data(), id.size());
  }
}

}  // namespace cl::compositor
