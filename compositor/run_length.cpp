#include "compositor/run_length.hpp"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <limits>

#include "core/check.hpp"
#include "core/errors.hpp"
#include "core/region.hpp"

namespace cl::compositor {

namespace {

std::uint32_t take(std::span<const std::byte> in, std::size_t at) {
  std::uint32_t v;
  std::memcpy(&v, in.data() + at, 4);
  return v;
}

// Walks an encoding, calling run(first pixel, active pixel count, their bytes) per active run.
template <class F>
void walk(const PixelLayout& layout, std::span<const std::byte> in, std::size_t count, F&& run,
          std::size_t* inactiveOut = nullptr) {
  if (in.size() < 4) throw InternalError("run-length data: truncated header");
  const std::uint32_t runs = take(in, 0);
  const std::size_t table = 4 + 8 * static_cast<std::size_t>(runs);
  if (runs > count + 1 || in.size() < table)
    throw InternalError("run-length data: truncated run table");
  std::size_t pixel = 0, data = table;
  for (std::uint32_t r = 0; r < runs; ++r) {
    const std::size_t skip = take(in, 4 + 8 * r), active = take(in, 8 + 8 * r);
    if (skip > count - pixel || active > count - pixel - skip)
      throw InternalError("run-length data: runs exceed the pixel count");
    pixel += skip;
    if (inactiveOut) *inactiveOut += skip;
    const std::size_t bytes = active * layout.pixelBytes();
    if (bytes > in.size() - data) throw InternalError("run-length data: truncated pixels");
    if (active > 0) run(pixel, active, in.data() + data);
    pixel += active;
    data += bytes;
  }
  if (pixel != count || data != in.size())
    throw InternalError("run-length data: describes " + std::to_string(pixel) + " pixels and " +
                        std::to_string(in.size() - data) + " spare bytes; expected " +
                        std::to_string(count) + " pixels");
}

}  // namespace

namespace {

// Run building shared by the encoders, in two passes: the runs are found first (pixels visited in
// order), then the output is sized once and the active pixels copied straight into it — one copy
// of the pixels and no zero fill.
class RunWriter {
 public:
  void skip(std::size_t n) {
    if (n == 0) return;
    activeOpen_ = false;
    pendingSkip_ += n;
  }
  // `n` active pixels at `first`. A run may continue across calls whose pixels are not adjacent
  // in memory (the rows of an active rectangle), so the pieces are kept apart from the runs.
  // `first` nullptr: a writer of the run table alone (see finish).
  void active(const std::byte* first, std::size_t n) {
    if (n == 0) return;
    if (!activeOpen_) {
      runs_.push_back({static_cast<std::uint32_t>(pendingSkip_), 0});
      pendingSkip_ = 0;
      activeOpen_ = true;
    }
    runs_.back().second += static_cast<std::uint32_t>(n);
    activePixels_ += n;
    if (first == nullptr) return;
    if (!pieces_.empty() && pieces_.back().first + pieces_.back().second * stride_ == first)
      pieces_.back().second += n;
    else
      pieces_.emplace_back(first, n);
  }
  explicit RunWriter(const PixelLayout& layout) : stride_(layout.pixelBytes()) {}
  // The encoding's size so far (the pending inactive run included).
  [[nodiscard]] std::size_t bytes() const {
    return 4 + 8 * (runs_.size() + (pendingSkip_ > 0 ? 1 : 0)) + activePixels_ * stride_;
  }
  // Appends the encoding to `out`: its run table and the active pixels' bytes, which are left as
  // the buffer holds them where the runs were given without pixels.
  void finish(ByteBuffer& out) {
    if (pendingSkip_ > 0) runs_.emplace_back(static_cast<std::uint32_t>(pendingSkip_), 0);
    const std::size_t start = out.size();
    out.resize(start + 4 + 8 * runs_.size() + activePixels_ * stride_);
    std::byte* at = out.data() + start;
    const auto n = static_cast<std::uint32_t>(runs_.size());
    std::memcpy(at, &n, 4);
    at += 4;
    for (const auto& [skip, active] : runs_) {
      std::memcpy(at, &skip, 4);
      std::memcpy(at + 4, &active, 4);
      at += 8;
    }
    for (const auto& [from, count] : pieces_) {
      std::memcpy(at, from, count * stride_);
      at += count * stride_;
    }
  }

 private:
  std::size_t stride_;
  std::size_t pendingSkip_ = 0, activePixels_ = 0;
  bool activeOpen_ = false;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> runs_;
  std::vector<std::pair<const std::byte*, std::size_t>> pieces_;
};

// Encodes `count` consecutive pixels by inspecting each.
void scan(const PixelLayout& layout, const std::byte* pixels, std::size_t count, RunWriter& w) {
  const std::size_t stride = layout.pixelBytes();
  const std::byte* id = layout.identity().data();
  // A finite depth makes a pixel active without comparing the rest.
  const std::ptrdiff_t z =
      layout.depth() >= 0 ? static_cast<std::ptrdiff_t>(layout.offset(layout.depth())) : -1;
  auto inactive = [&](const std::byte* p) {
    if (z >= 0) {
      float depth;
      std::memcpy(&depth, p + z, 4);
      if (depth < std::numeric_limits<float>::infinity()) return false;
    }
    return std::memcmp(p, id, stride) == 0;
  };
  // Eight pixels with finite depths are all active: tested without a branch per pixel, which is
  // what an image that is mostly covered needs.
  auto eightFinite = [&](const std::byte* p) {
    bool all = true;
    for (int k = 0; k < 8; ++k) {
      float depth;
      std::memcpy(&depth, p + k * stride + z, 4);
      all &= depth < std::numeric_limits<float>::infinity();
    }
    return all;
  };
  std::size_t i = 0;
  while (i < count) {
    std::size_t first = i;
    while (i < count && inactive(pixels + i * stride)) ++i;
    w.skip(i - first);
    first = i;
    for (;;) {
      if (z >= 0)
        while (i + 8 <= count && eightFinite(pixels + i * stride)) i += 8;
      if (i == count || inactive(pixels + i * stride)) break;
      ++i;
    }
    w.active(pixels + first * stride, i - first);
  }
}

}  // namespace

void encodeActive(const PixelLayout& layout, const std::byte* pixels, std::size_t count,
                  ByteBuffer& out) {
  RunWriter w(layout);
  scan(layout, pixels, count, w);
  w.finish(out);
}

void encodeActiveRows(const PixelLayout& layout, const std::byte* rows, int width, int height,
                      const Region& active, ByteBuffer& out) {
  const bool encoded = encodeActiveRowsWithin(layout, rows, width, height, active,
                                              std::numeric_limits<std::size_t>::max(), out);
  CL_CHECK(encoded);
}

namespace {

// The encoder's walk over a block of rows: `row(y, writer)` gives the writer row y's pixels within
// the active rectangle's columns.
template <class Row>
bool encodeRowsWithin(const PixelLayout& layout, int width, int height, const Region& active,
                      std::size_t limit, ByteBuffer& out, std::size_t* scanned, Row&& row) {
  RunWriter w(layout);
  if (scanned != nullptr) *scanned = 0;
  for (int y = 0; y < height; ++y) {
    if (active.empty() || y < active.y || y >= active.y + active.height) {
      w.skip(static_cast<std::size_t>(width));
      continue;
    }
    w.skip(static_cast<std::size_t>(active.x));
    row(y, w);
    if (scanned != nullptr) *scanned += static_cast<std::size_t>(active.width);
    w.skip(static_cast<std::size_t>(width - active.x - active.width));
    if (w.bytes() > limit) return false;  // not worth it: stop before the rest is read
  }
  if (w.bytes() > limit) return false;
  w.finish(out);
  return true;
}

}  // namespace

bool encodeActiveRowsWithin(const PixelLayout& layout, const std::byte* rows, int width, int height,
                            const Region& active, std::size_t limit, ByteBuffer& out,
                            std::size_t* scanned) {
  const std::size_t rowBytes = static_cast<std::size_t>(width) * layout.pixelBytes();
  return encodeRowsWithin(layout, width, height, active, limit, out, scanned,
                          [&](int y, RunWriter& w) {
                            scan(layout, rows + y * rowBytes + active.x * layout.pixelBytes(),
                                 static_cast<std::size_t>(active.width), w);
                          });
}

bool encodeMaskWithin(const PixelLayout& layout, const ActiveMask& mask, int width, int height,
                      const Region& active, std::size_t limit, ByteBuffer& out,
                      std::size_t* scanned) {
  const std::vector<ActiveMask::Run>& runs = mask.runs();
  std::size_t next = 0;  // the first run that may reach into the row
  return encodeRowsWithin(
      layout, width, height, active, limit, out, scanned, [&](int y, RunWriter& w) {
        const std::size_t from =
            static_cast<std::size_t>(y) * width + static_cast<std::size_t>(active.x);
        const std::size_t to = from + static_cast<std::size_t>(active.width);
        while (next < runs.size() && runs[next].first + runs[next].count <= from) ++next;
        std::size_t at = from;
        for (std::size_t r = next; r < runs.size() && runs[r].first < to; ++r) {
          const std::size_t a = std::max(runs[r].first, from);
          const std::size_t b = std::min(runs[r].first + runs[r].count, to);
          w.skip(a - at);
          w.active(nullptr, b - a);
          at = b;
        }
        w.skip(to - at);
      });
}

std::size_t activePixels(const PixelLayout& layout, std::span<const std::byte> encoded,
                         std::size_t count) {
  std::size_t active = 0;
  walk(layout, encoded, count, [&](std::size_t, std::size_t n, const std::byte*) { active += n; });
  return active;
}

void decodeActive(const PixelLayout& layout, std::span<const std::byte> encoded, std::byte* dst,
                  std::size_t count) {
  const std::size_t stride = layout.pixelBytes();
  const std::byte* id = layout.identity().data();
  std::size_t next = 0;  // first pixel not yet written
  walk(layout, encoded, count, [&](std::size_t first, std::size_t active, const std::byte* data) {
    for (; next < first; ++next) std::memcpy(dst + next * stride, id, stride);
    std::memcpy(dst + first * stride, data, active * stride);
    next = first + active;
  });
  for (; next < count; ++next) std::memcpy(dst + next * stride, id, stride);
}

void compositeEncodedBehind(Operator op, const PixelLayout& layout, std::byte* acc,
                            std::size_t count, std::span<const std::byte> encoded) {
  const std::size_t stride = layout.pixelBytes();
  walk(layout, encoded, count, [&](std::size_t first, std::size_t active, const std::byte* data) {
    compositeBehind(op, layout, acc + first * stride, data, active);
  });
}

void compositeEncodedInFront(Operator op, const PixelLayout& layout, std::byte* acc,
                             std::size_t count, std::span<const std::byte> encoded) {
  const std::size_t stride = layout.pixelBytes();
  walk(layout, encoded, count, [&](std::size_t first, std::size_t active, const std::byte* data) {
    compositeInFront(op, layout, acc + first * stride, data, active);
  });
}

}  // namespace cl::compositor
