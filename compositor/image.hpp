#pragma once
// An image of named float channels, pixel-interleaved, rows from the top. Knows no GL: the node
// reads its textures back into these, and the compositor moves and merges them.
#include <cstddef>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/region.hpp"

namespace cl::compositor {

class Image {
 public:
  Image() = default;
  Image(int width, int height, std::vector<std::string> channels, float fill = 0.0f);

  [[nodiscard]] int width() const { return width_; }
  [[nodiscard]] int height() const { return height_; }
  [[nodiscard]] bool empty() const { return width_ <= 0 || height_ <= 0; }
  [[nodiscard]] int channelCount() const { return static_cast<int>(channels_.size()); }
  [[nodiscard]] const std::vector<std::string>& channels() const { return channels_; }
  // Index of the named channel, or -1.
  [[nodiscard]] int channelIndex(std::string_view name) const;

  [[nodiscard]] float& at(int x, int y, int channel) { return data_[offset(x, y) + channel]; }
  [[nodiscard]] float at(int x, int y, int channel) const { return data_[offset(x, y) + channel]; }
  [[nodiscard]] std::span<float> row(int y) {
    return {data_.data() + offset(0, y), static_cast<std::size_t>(width_) * channels_.size()};
  }
  [[nodiscard]] std::span<const float> row(int y) const {
    return {data_.data() + offset(0, y), static_cast<std::size_t>(width_) * channels_.size()};
  }
  [[nodiscard]] std::span<float> data() { return data_; }
  [[nodiscard]] std::span<const float> data() const { return data_; }

  [[nodiscard]] Image crop(const Region& region) const;

 private:
  [[nodiscard]] std::size_t offset(int x, int y) const {
    return (static_cast<std::size_t>(y) * width_ + x) * channels_.size();
  }
  int width_ = 0;
  int height_ = 0;
  std::vector<std::string> channels_;
  std::vector<float> data_;
};

}  // namespace cl::compositor
