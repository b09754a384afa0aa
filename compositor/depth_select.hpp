#pragma once
// The depth-nearest operator's kernel: for each pixel, keep the accumulator's bytes or take the
// other fragment's, by their Z. Behind: take where the other is strictly nearer. In front: take on
// ties too, except at Z = +inf (nothing in front must leave the accumulator alone —
// tests/fuzz/run_length_fuzz found the identity replacing a pixel at +inf with attributes).
// NaN never compares nearer.
//
// Two implementations, the same results bit for bit: a portable one that moves the pixel as
// 32-bit words selected without a branch, and on x86-64 CPUs with AVX2 (checked at run time) one
// that handles 8 pixels at a time — their Z gathered by permutes, the select by a byte blend. It
// applies where the pixel size and Z's offset are multiples of 4 bytes and the pixel is at most 64
// bytes; otherwise the portable kernel runs.
#include <cstddef>

namespace cl::compositor {

enum class DepthKernel { kPortable, kAvx2 };

// The best kernel this CPU runs.
[[nodiscard]] DepthKernel fastestDepthKernel();

// `zOffset`: the byte offset of the float Z in a pixel of `stride` bytes.
void depthSelect(std::size_t stride, std::size_t zOffset, std::byte* acc, const std::byte* other,
                 std::size_t pixels, bool otherInFront, DepthKernel kernel = fastestDepthKernel());

}  // namespace cl::compositor
