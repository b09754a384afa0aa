#include "compositor/image.hpp"

#include <algorithm>

#include "core/check.hpp"

namespace cl::compositor {

Image::Image(int width, int height, std::vector<std::string> channels, float fill)
    : width_(width), height_(height), channels_(std::move(channels)) {
  CL_CHECK_GE(width, 0);
  CL_CHECK_GE(height, 0);
  data_.assign(static_cast<std::size_t>(width) * height * channels_.size(), fill);
}

int Image::channelIndex(std::string_view name) const {
  for (std::size_t i = 0; i < channels_.size(); ++i)
    if (channels_[i] == name) return static_cast<int>(i);
  return -1;
}

Image Image::crop(const Region& region) const {
  CL_CHECK(region.x >= 0 && region.y >= 0 && region.x + region.width <= width_ &&
           region.y + region.height <= height_);
  Image out(region.width, region.height, channels_);
  const std::size_t rowFloats = static_cast<std::size_t>(region.width) * channels_.size();
  for (int y = 0; y < region.height; ++y) {
    const float* from = data_.data() + offset(region.x, region.y + y);
    std::copy(from, from + rowFloats, out.row(y).begin());
  }
  return out;
}

}  // namespace cl::compositor
