#pragma once
// One rank's contribution to a frame (or a region of it): width × height pixels of a layout.
#include <cstddef>
#include <span>
#include <utility>
#include <vector>

#include "compositor/byte_buffer.hpp"
#include "compositor/pixel_layout.hpp"
#include "core/region.hpp"

namespace cl::compositor {

// Fills `bytes` (whole pixels of the layout) with the layout's identity at memcpy speed.
void fillIdentity(const PixelLayout& layout, std::byte* bytes, std::size_t count);

class Fragment;

// The same pixels in another layout with the same channel names in the same order (half ↔ float):
// each value converted, the active bounds kept.
// In the memory of `from`'s source where it has room (else the heap).
[[nodiscard]] Fragment converted(const Fragment& from, const PixelLayout& to);
// The same pixels and active bounds in memory from `source` (the heap where it has no room).
[[nodiscard]] Fragment copiedInto(const Fragment& from, BufferSource* source);

class Fragment {
 public:
  Fragment() = default;
  // Every pixel starts as the layout's identity (transparent black, depth +inf).
  Fragment(int width, int height, PixelLayout layout);
  // The same, in memory from `source` where it has room (see compositor/frame_memory.hpp).
  Fragment(int width, int height, PixelLayout layout, BufferSource* source);
  // Takes `storage` as the pixels without copying: width × height pixels of the layout starting
  // `offset` bytes in (a band that sits inside a larger buffer).
  Fragment(int width, int height, PixelLayout layout, ByteBuffer&& storage, std::size_t offset = 0);
  // Gives up the storage (and the offset of the pixels in it), leaving an empty fragment.
  [[nodiscard]] std::pair<ByteBuffer, std::size_t> takeStorage() &&;

  // Where the pixels' memory came from (nullptr: the heap's allocator).
  [[nodiscard]] BufferSource* source() const { return data_.get_allocator().source; }

  [[nodiscard]] int width() const { return width_; }
  [[nodiscard]] int height() const { return height_; }
  [[nodiscard]] const PixelLayout& layout() const { return layout_; }
  [[nodiscard]] std::size_t pixelCount() const {
    return static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_);
  }
  [[nodiscard]] std::byte* pixel(int x, int y) {
    return data_.data() + offset_ +
           (static_cast<std::size_t>(y) * width_ + x) * layout_.pixelBytes();
  }
  [[nodiscard]] const std::byte* pixel(int x, int y) const {
    return data_.data() + offset_ +
           (static_cast<std::size_t>(y) * width_ + x) * layout_.pixelBytes();
  }
  [[nodiscard]] std::span<std::byte> bytes() {
    return {data_.data() + offset_, pixelCount() * layout_.pixelBytes()};
  }
  [[nodiscard]] std::span<const std::byte> bytes() const {
    return {data_.data() + offset_, pixelCount() * layout_.pixelBytes()};
  }
  [[nodiscard]] float get(int x, int y, int channel) const {
    return layout_.get(pixel(x, y), channel);
  }
  void set(int x, int y, int channel, float v) { layout_.set(pixel(x, y), channel, v); }

  // A rectangle outside which every pixel is the identity (what the rank left empty), as IceT's
  // bounds: compositing skips what lies outside without reading it. The whole fragment unless a
  // producer that knows better says so; an empty rectangle means nothing is active.
  [[nodiscard]] const Region& activeBounds() const { return active_; }
  void setActiveBounds(const Region& r);
  // The active bounds fitted to the pixels with a non-zero byte, for fragments whose identity is
  // zero (premultiplied colour under over, anything under sum).
  void fitActiveBoundsToNonZero();

 private:
  int width_ = 0;
  int height_ = 0;
  PixelLayout layout_;
  ByteBuffer data_;
  std::size_t offset_ = 0;
  Region active_;
};

}  // namespace cl::compositor
