#include "compositor/run_length.hpp"

#include <cstdint>
#include <cstring>
#include <limits>

#include "mpi/errors.hpp"

namespace cl::compositor {

namespace {

void put(std::vector<std::byte>& out, std::uint32_t v) {
  const auto* p = reinterpret_cast<const std::byte*>(&v);
  out.insert(out.end(), p, p + 4);
}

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

void encodeActive(const PixelLayout& layout, const std::byte* pixels, std::size_t count,
                  std::vector<std::byte>& out) {
  const std::size_t stride = layout.pixelBytes();
  const std::byte* id = layout.identity().data();
  const std::size_t header = out.size();
  put(out, 0);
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
  std::vector<std::pair<std::uint32_t, std::uint32_t>> runs;
  std::size_t i = 0;
  while (i < count) {
    std::size_t skip = 0;
    while (i < count && inactive(pixels + i * stride)) ++skip, ++i;
    const std::size_t first = i;
    while (i < count && !inactive(pixels + i * stride)) ++i;
    runs.emplace_back(static_cast<std::uint32_t>(skip), static_cast<std::uint32_t>(i - first));
  }
  const auto n = static_cast<std::uint32_t>(runs.size());
  std::memcpy(out.data() + header, &n, 4);
  for (const auto& [skip, active] : runs) {
    put(out, skip);
    put(out, active);
  }
  std::size_t pixel = 0;
  for (const auto& [skip, active] : runs) {
    pixel += skip;
    out.insert(out.end(), pixels + pixel * stride, pixels + (pixel + active) * stride);
    pixel += active;
  }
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

}  // namespace cl::compositor
