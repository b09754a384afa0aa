// libFuzzer target: the compositor's active-pixel run-length decoder, fed what a peer rank could
// send. Input: a layout selector byte, an 11-bit pixel count in two bytes, an operator byte, then
// the encoding.
// A malformed encoding must end in an InternalError. A well-formed one must decode, and then
//  - decode(encode(decoded)) gives the decoded pixels back, and
//  - compositing the encoding behind / in front of an accumulator (inactive runs skipped) gives
//    what compositing the decoded pixels does.
// Anything else (a crash, a sanitizer report, a broken property) is a finding.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <span>
#include <vector>

#include "compositor/byte_buffer.hpp"
#include "compositor/operators.hpp"
#include "compositor/pixel_layout.hpp"
#include "compositor/run_length.hpp"
#include "core/errors.hpp"

namespace {

using cl::compositor::Channel;
using cl::compositor::ChannelType;
using cl::compositor::Operator;
using cl::compositor::PixelLayout;

// The layouts the renderer sends, and a half-float colour: with the operators they carry
// (checkLayoutFor: a sum carries no depth, the fuzzer's second finding).
struct Case {
  PixelLayout layout;
  std::vector<Operator> ops;
};

const std::vector<Case>& cases() {
  static const std::vector<Case> kCases = {
      {PixelLayout::floats(
           {"Z", "normal.X", "normal.Y", "normal.Z", "albedo.R", "albedo.G", "albedo.B"}),
       {Operator::kDepthNearest}},
      {PixelLayout::floats({"R", "G", "B", "A"}), {Operator::kOver, Operator::kSum}},
      {PixelLayout({{"R", ChannelType::kFloat16},
                    {"G", ChannelType::kFloat16},
                    {"B", ChannelType::kFloat16},
                    {"A", ChannelType::kFloat16}}),
       {Operator::kOver, Operator::kSum}},
      {PixelLayout({{"R", ChannelType::kFloat16},
                    {"G", ChannelType::kFloat16},
                    {"B", ChannelType::kFloat16},
                    {"A", ChannelType::kFloat16},
                    {"Z", ChannelType::kFloat32}}),
       {Operator::kDepthNearest}},
      {PixelLayout::floats({"Z"}), {Operator::kDepthNearest}},
      {PixelLayout::floats({"R", "G", "B", "A", "ao"}), {Operator::kSum}}};
  return kCases;
}

// Channel by channel as floats: equal, or both NaN (−0 and +0 are equal; a sum turns one into
// the other, and the encoder compares pixels to the identity as floats).
bool samePixels(const PixelLayout& layout, const std::byte* a, const std::byte* b,
                std::size_t count) {
  for (std::size_t i = 0; i < count; ++i)
    for (int c = 0; c < layout.count(); ++c) {
      const float x = layout.get(a + i * layout.pixelBytes(), c);
      const float y = layout.get(b + i * layout.pixelBytes(), c);
      if (!(x == y || (std::isnan(x) && std::isnan(y)))) return false;
    }
  return true;
}

// The accumulator's colour within what a rank renders: finite. On such pixels the identity
// changes nothing; an infinite alpha would turn acc + 0·(1 − A) into NaN. (The first finding,
// a depth tie at +inf in front that let the identity replace an accumulator with attributes, was
// fixed in the operator, not here.)
void makeRenderable(const PixelLayout& layout, std::byte* pixels, std::size_t count) {
  for (std::size_t i = 0; i < count; ++i)
    for (int c = 0; c < layout.count(); ++c) {
      std::byte* px = pixels + i * layout.pixelBytes();
      if (c != layout.depth() && !std::isfinite(layout.get(px, c))) layout.set(px, c, 0.0f);
    }
}

void require(bool property, const char* what) {
  if (property) return;
  std::fprintf(stderr, "run_length_fuzz: broken property: %s\n", what);
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 4) return 0;
  const Case& c = cases()[data[0] % cases().size()];
  const std::size_t count = (data[1] | (static_cast<std::size_t>(data[2]) << 8)) & 0x7FF;
  const Operator op = c.ops[data[3] % c.ops.size()];
  cl::compositor::checkLayoutFor(op, c.layout);
  const std::span<const std::byte> encoded(reinterpret_cast<const std::byte*>(data + 4), size - 4);
  const PixelLayout& layout = c.layout;
  const std::size_t bytes = count * layout.pixelBytes();

  std::vector<std::byte> decoded(bytes);
  try {
    cl::compositor::decodeActive(layout, encoded, decoded.data(), count);
  } catch (const cl::InternalError&) {
    // Malformed: the compositing calls must refuse it too, and leave no partial work unchecked.
    std::vector<std::byte> acc(bytes);
    bool refused = false;
    try {
      cl::compositor::compositeEncodedBehind(op, layout, acc.data(), count, encoded);
    } catch (const cl::InternalError&) {
      refused = true;
    }
    require(refused, "compositeEncodedBehind accepts what decodeActive refuses");
    return 0;
  }

  // Round trip through the encoder.
  cl::compositor::ByteBuffer again;
  cl::compositor::encodeActive(layout, decoded.data(), count, again);
  std::vector<std::byte> twice(bytes);
  cl::compositor::decodeActive(layout, std::span<const std::byte>(again.data(), again.size()),
                               twice.data(), count);
  require(samePixels(layout, decoded.data(), twice.data(), count), "decode(encode(x)) == x");

  // Compositing the encoding equals compositing the decoded pixels. The accumulator: the decoded
  // pixels reversed (so that front and back differ), made renderable.
  std::vector<std::byte> acc(bytes);
  for (std::size_t i = 0; i < count; ++i)
    std::memcpy(acc.data() + i * layout.pixelBytes(),
                decoded.data() + (count - 1 - i) * layout.pixelBytes(), layout.pixelBytes());
  makeRenderable(layout, acc.data(), count);
  std::vector<std::byte> viaEncoded = acc, viaDecoded = acc;
  cl::compositor::compositeEncodedBehind(op, layout, viaEncoded.data(), count, encoded);
  cl::compositor::compositeBehind(op, layout, viaDecoded.data(), decoded.data(), count);
  require(samePixels(layout, viaEncoded.data(), viaDecoded.data(), count),
          "compositeEncodedBehind == compositeBehind of the decoded pixels");
  viaEncoded = acc, viaDecoded = acc;
  cl::compositor::compositeEncodedInFront(op, layout, viaEncoded.data(), count, encoded);
  cl::compositor::compositeInFront(op, layout, viaDecoded.data(), decoded.data(), count);
  require(samePixels(layout, viaEncoded.data(), viaDecoded.data(), count),
          "compositeEncodedInFront == compositeInFront of the decoded pixels");
  return 0;
}
