#include "compositor/operators.hpp"

#include <cstring>

#include "compositor/depth_select.hpp"
#include "core/check.hpp"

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

void depthComposite(const PixelLayout& layout, std::byte* acc, const std::byte* other,
                    std::size_t pixels, bool otherInFront) {
  depthSelect(layout.pixelBytes(), layout.offset(layout.depth()), acc, other, pixels, otherInFront);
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
      depthComposite(layout, acc, back, pixels, false);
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
      depthComposite(layout, acc, front, pixels, true);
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
