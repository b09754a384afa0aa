#include "compositor/operators.hpp"

#include <cstdint>
#include <cstring>
#include <limits>

#include "mpi/check.hpp"

namespace cl::compositor {

namespace {

bool allFloat(const PixelLayout& layout) {
  for (const auto& c : layout.channels())
    if (c.type != ChannelType::kFloat32) return false;
  return true;
}

// Offsets of R, G, B, A in the pixel.
struct Rgba {
  int channel[4];
};

Rgba rgbaOf(const PixelLayout& layout) {
  return {{layout.index("R"), layout.index("G"), layout.index("B"), layout.index("A")}};
}

// Depth-nearest over `pixels`: take the contribution where it is nearer (behind: strictly; in
// front: ties too, except at +inf, where "nothing in front" must leave the accumulator alone —
// tests/fuzz/run_length_fuzz found the identity replacing a pixel at +inf with attributes). The
// pixel size is a template parameter for the common layouts, and the pixel is moved as 32-bit words
// selected without a branch: depths of neighbouring fragments often alternate unpredictably, and a
// mispredicted branch per pixel costs more than the select.
constexpr float kInf = std::numeric_limits<float>::infinity();

template <std::size_t Stride, bool ContributionInFront>
void depthKernel(std::size_t z, std::size_t, std::byte* acc, const std::byte* other,
                 std::size_t pixels) {
  static_assert(Stride % 4 == 0);
  constexpr std::size_t kWords = Stride / 4;
  for (std::size_t i = 0; i < pixels; ++i, acc += Stride, other += Stride) {
    float za, zo;
    std::memcpy(&za, acc + z, 4);
    std::memcpy(&zo, other + z, 4);
    const bool take = ContributionInFront ? zo < za || (zo == za && zo != kInf) : zo < za;
    const std::uint32_t mask = 0u - static_cast<std::uint32_t>(take);
    std::uint32_t a[kWords], o[kWords];
    std::memcpy(a, acc, Stride);
    std::memcpy(o, other, Stride);
    for (std::size_t k = 0; k < kWords; ++k) a[k] = (a[k] & ~mask) | (o[k] & mask);
    std::memcpy(acc, a, Stride);
  }
}

// Any other pixel size: a branch and a copy.
template <bool ContributionInFront>
void depthKernelAnyStride(std::size_t z, std::size_t stride, std::byte* acc, const std::byte* other,
                          std::size_t pixels) {
  for (std::size_t i = 0; i < pixels; ++i, acc += stride, other += stride) {
    float za, zo;
    std::memcpy(&za, acc + z, 4);
    std::memcpy(&zo, other + z, 4);
    const bool take = ContributionInFront ? zo < za || (zo == za && zo != kInf) : zo < za;
    if (take) std::memcpy(acc, other, stride);
  }
}

template <bool ContributionInFront>
void depthComposite(const PixelLayout& layout, std::byte* acc, const std::byte* other,
                    std::size_t pixels) {
  const std::size_t z = layout.offset(layout.depth()), stride = layout.pixelBytes();
  switch (stride) {
    case 12:
      return depthKernel<12, ContributionInFront>(z, stride, acc, other, pixels);
    case 16:
      return depthKernel<16, ContributionInFront>(z, stride, acc, other, pixels);
    case 20:
      return depthKernel<20, ContributionInFront>(z, stride, acc, other, pixels);
    case 24:
      return depthKernel<24, ContributionInFront>(z, stride, acc, other, pixels);
    case 28:
      return depthKernel<28, ContributionInFront>(z, stride, acc, other, pixels);
    default:
      return depthKernelAnyStride<ContributionInFront>(z, stride, acc, other, pixels);
  }
}

// Premultiplied over for any channel type (through get/set): acc becomes front + back·(1 −
// A_front), with acc as the front (accInFront) or as the back.
void overAnyType(const PixelLayout& layout, std::byte* acc, const std::byte* other,
                 std::size_t pixels, bool accInFront) {
  const Rgba c = rgbaOf(layout);
  const std::size_t stride = layout.pixelBytes();
  for (std::size_t i = 0; i < pixels; ++i, acc += stride, other += stride) {
    const std::byte* front = accInFront ? acc : other;
    const std::byte* back = accInFront ? other : acc;
    const float t = 1.0f - layout.get(front, c.channel[3]);
    float out[4];
    for (int k = 0; k < 4; ++k)
      out[k] = layout.get(front, c.channel[k]) + layout.get(back, c.channel[k]) * t;
    for (int k = 0; k < 4; ++k) layout.set(acc, c.channel[k], out[k]);
  }
}

}  // namespace

std::string operatorName(Operator op) {
  switch (op) {
    case Operator::kDepthNearest:
      return "depth";
    case Operator::kOver:
      return "over";
    case Operator::kSum:
      return "sum";
  }
  return "?";
}

void checkLayoutFor(Operator op, const PixelLayout& layout) {
  if (op == Operator::kDepthNearest && layout.depth() < 0)
    throw InternalError("depth compositing needs a Z channel");
  // An inactive pixel (the identity) has Z = +inf, which a sum would not leave alone (found by
  // tests/fuzz/run_length_fuzz): sums carry no depth.
  if (op == Operator::kSum && layout.depth() >= 0)
    throw InternalError("sum compositing carries no Z channel");
  if (op == Operator::kOver) {
    const Rgba c = rgbaOf(layout);
    for (int i = 0; i < 4; ++i)
      if (c.channel[i] < 0) throw InternalError("over compositing needs R, G, B and A channels");
    if (layout.count() != 4) throw InternalError("over compositing carries only R, G, B, A");
    for (int i = 1; i < 4; ++i)
      if (layout.channels()[c.channel[i]].type != layout.channels()[c.channel[0]].type)
        throw InternalError("over compositing needs R, G, B, A of one type");
  }
}

void compositeBehind(Operator op, const PixelLayout& layout, std::byte* acc, const std::byte* back,
                     std::size_t pixels) {
  const std::size_t stride = layout.pixelBytes();
  switch (op) {
    case Operator::kDepthNearest:
      depthComposite<false>(layout, acc, back, pixels);
      return;
    case Operator::kOver: {
      const Rgba c = rgbaOf(layout);
      if (allFloat(layout)) {
        std::size_t off[4];
        for (int k = 0; k < 4; ++k) off[k] = layout.offset(c.channel[k]);
        for (std::size_t i = 0; i < pixels; ++i, acc += stride, back += stride) {
          float a[4], b[4];
          for (int k = 0; k < 4; ++k) {
            std::memcpy(&a[k], acc + off[k], 4);
            std::memcpy(&b[k], back + off[k], 4);
          }
          const float t = 1.0f - a[3];
          for (int k = 0; k < 4; ++k) {
            const float v = a[k] + b[k] * t;
            std::memcpy(acc + off[k], &v, 4);
          }
        }
      } else {
        overAnyType(layout, acc, back, pixels, true);
      }
      return;
    }
    case Operator::kSum: {
      if (allFloat(layout)) {
        const std::size_t floats = pixels * layout.count();
        for (std::size_t i = 0; i < floats; ++i) {
          float a, b;
          std::memcpy(&a, acc + 4 * i, 4);
          std::memcpy(&b, back + 4 * i, 4);
          a += b;
          std::memcpy(acc + 4 * i, &a, 4);
        }
      } else {
        for (std::size_t i = 0; i < pixels; ++i, acc += stride, back += stride)
          for (int k = 0; k < layout.count(); ++k)
            layout.set(acc, k, layout.get(acc, k) + layout.get(back, k));
      }
      return;
    }
  }
}

void compositeInFront(Operator op, const PixelLayout& layout, std::byte* acc,
                      const std::byte* front, std::size_t pixels) {
  switch (op) {
    case Operator::kDepthNearest:
      depthComposite<true>(layout, acc, front, pixels);
      return;
    case Operator::kSum:
      compositeBehind(op, layout, acc, front, pixels);
      return;
    case Operator::kOver:
      overAnyType(layout, acc, front, pixels, false);
      return;
  }
}

void blendBackground(const PixelLayout& layout, std::byte* pixels, std::size_t count,
                     const float background[4]) {
  const Rgba c = rgbaOf(layout);
  for (int k = 0; k < 4; ++k) CL_CHECK_GE(c.channel[k], 0);
  for (std::size_t i = 0; i < count; ++i, pixels += layout.pixelBytes()) {
    const float t = 1.0f - layout.get(pixels, c.channel[3]);
    for (int k = 0; k < 4; ++k)
      layout.set(pixels, c.channel[k], layout.get(pixels, c.channel[k]) + background[k] * t);
  }
}

}  // namespace cl::compositor
