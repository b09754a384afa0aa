#pragma once
// How a fragment's pixel is laid out: typed channels, interleaved. Colour is "R", "G", "B", "A"
// (premultiplied, all of one type: half or float); depth is "Z" (float); any other channel is an
// attribute carried along (normals, albedo, …).
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace cl::compositor {

enum class ChannelType : std::uint8_t { kFloat32, kFloat16 };

struct Channel {
  std::string name;
  ChannelType type = ChannelType::kFloat32;
};

class PixelLayout {
 public:
  PixelLayout() = default;
  explicit PixelLayout(std::vector<Channel> channels);
  // Every channel float32.
  [[nodiscard]] static PixelLayout floats(const std::vector<std::string>& names);

  [[nodiscard]] const std::vector<Channel>& channels() const { return channels_; }
  [[nodiscard]] int count() const { return static_cast<int>(channels_.size()); }
  [[nodiscard]] std::size_t pixelBytes() const { return pixelBytes_; }
  [[nodiscard]] std::size_t offset(int channel) const { return offsets_[channel]; }
  [[nodiscard]] int index(std::string_view name) const;  // -1 if absent
  [[nodiscard]] int depth() const { return depth_; }     // "Z", or -1
  [[nodiscard]] int alpha() const { return alpha_; }     // "A", or -1

  [[nodiscard]] float get(const std::byte* pixel, int channel) const;
  void set(std::byte* pixel, int channel, float value) const;
  // The pixel that stands for "nothing here": depth +inf, every other channel 0. Compositing it
  // with any pixel leaves that pixel unchanged, so it need not be sent (active-pixel encoding).
  [[nodiscard]] const std::vector<std::byte>& identity() const { return identity_; }

  friend bool operator==(const PixelLayout& a, const PixelLayout& b) {
    return a.pixelBytes_ == b.pixelBytes_ && a.offsets_ == b.offsets_ && a.names() == b.names();
  }

 private:
  [[nodiscard]] std::vector<std::string> names() const;
  std::vector<Channel> channels_;
  std::vector<std::size_t> offsets_;
  std::size_t pixelBytes_ = 0;
  int depth_ = -1;
  int alpha_ = -1;
  std::vector<std::byte> identity_;
};

}  // namespace cl::compositor
