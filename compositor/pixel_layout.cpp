#include "compositor/pixel_layout.hpp"

#include <Imath/half.h>

#include <cstring>
#include <limits>

#include "core/check.hpp"

namespace cl::compositor {

PixelLayout::PixelLayout(std::vector<Channel> channels) : channels_(std::move(channels)) {
  for (const Channel& c : channels_) {
    offsets_.push_back(pixelBytes_);
    pixelBytes_ += c.type == ChannelType::kFloat32 ? 4 : 2;
  }
  depth_ = index("Z");
  alpha_ = index("A");
  if (depth_ >= 0) CL_CHECK(channels_[depth_].type == ChannelType::kFloat32);
  identity_.assign(pixelBytes_, std::byte{0});
  if (depth_ >= 0) set(identity_.data(), depth_, std::numeric_limits<float>::infinity());
}

PixelLayout PixelLayout::floats(const std::vector<std::string>& names) {
  std::vector<Channel> channels;
  for (const auto& n : names) channels.push_back({n, ChannelType::kFloat32});
  return PixelLayout(std::move(channels));
}

int PixelLayout::index(std::string_view name) const {
  for (std::size_t i = 0; i < channels_.size(); ++i)
    if (channels_[i].name == name) return static_cast<int>(i);
  return -1;
}

std::vector<std::string> PixelLayout::names() const {
  std::vector<std::string> out;
  for (const auto& c : channels_) out.push_back(c.name);
  return out;
}

float PixelLayout::get(const std::byte* pixel, int channel) const {
  const std::byte* p = pixel + offsets_[channel];
  if (channels_[channel].type == ChannelType::kFloat32) {
    float v;
    std::memcpy(&v, p, 4);
    return v;
  }
  Imath::half h;
  unsigned short bits;
  std::memcpy(&bits, p, 2);
  h.setBits(bits);
  return static_cast<float>(h);
}

void PixelLayout::set(std::byte* pixel, int channel, float value) const {
  std::byte* p = pixel + offsets_[channel];
  if (channels_[channel].type == ChannelType::kFloat32) {
    std::memcpy(p, &value, 4);
    return;
  }
  const unsigned short bits = Imath::half(value).bits();
  std::memcpy(p, &bits, 2);
}

}  // namespace cl::compositor
