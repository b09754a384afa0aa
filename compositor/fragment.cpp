#include "compositor/fragment.hpp"

#include <algorithm>
#include <cstring>

#include "core/check.hpp"

namespace cl::compositor {

void fillIdentity(const PixelLayout& layout, std::byte* bytes, std::size_t count) {
  const auto& id = layout.identity();
  const std::size_t total = count * layout.pixelBytes();
  // Nothing to fill: an empty band's buffer may be null, which memset must not get (UBSan).
  if (total == 0) return;
  const bool zero =
      std::all_of(id.begin(), id.end(), [](std::byte b) { return b == std::byte{0}; });
  if (zero) {
    std::memset(bytes, 0, total);
    return;
  }
  // One pixel, then doubling copies: two, four, …
  std::memcpy(bytes, id.data(), id.size());
  for (std::size_t done = id.size(); done < total;) {
    const std::size_t n = std::min(done, total - done);
    std::memcpy(bytes + done, bytes, n);
    done += n;
  }
}

Fragment::Fragment(int width, int height, PixelLayout layout)
    : Fragment(width, height, std::move(layout), nullptr) {}

Fragment::Fragment(int width, int height, PixelLayout layout, BufferSource* source)
    : width_(width),
      height_(height),
      layout_(std::move(layout)),
      data_(DefaultInitAllocator<std::byte>(source)),
      active_{0, 0, width, height} {
  const std::size_t bytes = pixelCount() * layout_.pixelBytes();
  data_.resize(bytes);
  fillIdentity(layout_, data_.data(), pixelCount());
}

Fragment::Fragment(int width, int height, PixelLayout layout, ByteBuffer&& storage,
                   std::size_t offset)
    : width_(width),
      height_(height),
      layout_(std::move(layout)),
      data_(std::move(storage)),
      offset_(offset),
      active_{0, 0, width, height} {
  CL_CHECK_LE(offset_ + pixelCount() * layout_.pixelBytes(), data_.size());
}

std::pair<ByteBuffer, std::size_t> Fragment::takeStorage() && {
  std::pair<ByteBuffer, std::size_t> out{std::move(data_), offset_};
  data_ = {};
  offset_ = 0;
  width_ = height_ = 0;
  active_ = {};
  return out;
}

Fragment converted(const Fragment& from, const PixelLayout& to) {
  const PixelLayout& L = from.layout();
  CL_CHECK_EQ(L.count(), to.count());
  for (int c = 0; c < L.count(); ++c) CL_CHECK(L.channels()[c].name == to.channels()[c].name);
  ByteBuffer storage(from.pixelCount() * to.pixelBytes(),
                     DefaultInitAllocator<std::byte>(from.source()));
  const std::byte* src = from.bytes().data();
  std::byte* dst = storage.data();
  for (std::size_t i = 0; i < from.pixelCount(); ++i, src += L.pixelBytes(), dst += to.pixelBytes())
    for (int c = 0; c < L.count(); ++c) to.set(dst, c, L.get(src, c));
  Fragment out(from.width(), from.height(), to, std::move(storage));
  out.setActiveBounds(from.activeBounds());
  return out;
}

Fragment copiedInto(const Fragment& from, BufferSource* source) {
  ByteBuffer storage(from.bytes().size(), DefaultInitAllocator<std::byte>(source));
  if (!storage.empty()) std::memcpy(storage.data(), from.bytes().data(), storage.size());
  Fragment out(from.width(), from.height(), from.layout(), std::move(storage));
  out.setActiveBounds(from.activeBounds());
  return out;
}

void Fragment::fitActiveBoundsToNonZero() {
  const std::size_t bytes = layout_.pixelBytes();
  int x0 = width_, y0 = height_, x1 = -1, y1 = -1;
  for (int y = 0; y < height_; ++y) {
    const std::byte* px = pixel(0, y);
    for (int x = 0; x < width_; ++x, px += bytes)
      if (std::any_of(px, px + bytes, [](std::byte b) { return b != std::byte{0}; }))
        x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
  }
  setActiveBounds(x1 < 0 ? Region{} : Region{x0, y0, x1 - x0 + 1, y1 - y0 + 1});
}

void Fragment::setActiveBounds(const Region& r) {
  CL_CHECK(r.empty() ||
           (r.x >= 0 && r.y >= 0 && r.x + r.width <= width_ && r.y + r.height <= height_));
  active_ = r.empty() ? Region{0, 0, 0, 0} : r;
}

}  // namespace cl::compositor
