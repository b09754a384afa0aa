#pragma once
// Active-pixel run-length encoding for the wire. A pixel is inactive when it equals the layout's
// identity (depth +inf, every other channel 0 — what a rank writes where it rendered nothing);
// compositing an inactive pixel changes nothing, so only active pixels are sent.
// Format: u32 run count n, then n pairs (u32 inactive, u32 active), then the active pixels' bytes.
#include <cstddef>
#include <span>
#include <vector>

#include "compositor/active_mask.hpp"
#include "compositor/byte_buffer.hpp"
#include "compositor/operators.hpp"
#include "compositor/pixel_layout.hpp"
#include "core/region.hpp"

namespace cl::compositor {

// Appends the encoding of `count` pixels to `out`.
void encodeActive(const PixelLayout& layout, const std::byte* pixels, std::size_t count,
                  ByteBuffer& out);

// The same for a block of whole rows (`width` pixels each) of which only `active` (in the block's
// own coordinates) may hold active pixels: the rest is encoded as inactive without being read.
void encodeActiveRows(const PixelLayout& layout, const std::byte* rows, int width, int height,
                      const Region& active, ByteBuffer& out);

// The same, unless the encoding would take more than `limit` bytes: then nothing is appended and
// false is returned. The runs are found before any pixel is copied, and the scan stops at the
// first row past the limit. `scanned`, if given: the pixels read.
[[nodiscard]] bool encodeActiveRowsWithin(const PixelLayout& layout, const std::byte* rows,
                                          int width, int height, const Region& active,
                                          std::size_t limit, ByteBuffer& out,
                                          std::size_t* scanned = nullptr);

// What encodeActiveRowsWithin gives for rows of which exactly `mask` (the block's pixels, inside
// `active`) is active, without reading a pixel: the same runs, the same stop past the limit and the
// same `scanned`; the active pixels' bytes are left as `out` holds them. For a simulation whose
// pixels hold nothing (compositor/active_mask.hpp).
[[nodiscard]] bool encodeMaskWithin(const PixelLayout& layout, const ActiveMask& mask, int width,
                                    int height, const Region& active, std::size_t limit,
                                    ByteBuffer& out, std::size_t* scanned = nullptr);

// The active pixels an encoding of `count` pixels holds (the sum of its active runs; only its run
// table is read). Same checks as decode.
[[nodiscard]] std::size_t activePixels(const PixelLayout& layout,
                                       std::span<const std::byte> encoded, std::size_t count);

// Writes the `count` decoded pixels to dst (inactive ones as the identity). Throws InternalError
// for an encoding that does not describe exactly `count` pixels.
void decodeActive(const PixelLayout& layout, std::span<const std::byte> encoded, std::byte* dst,
                  std::size_t count);

// Composites the encoded pixels behind acc; inactive runs are skipped. Same checks as decode.
void compositeEncodedBehind(Operator op, const PixelLayout& layout, std::byte* acc,
                            std::size_t count, std::span<const std::byte> encoded);

// Composites the encoded pixels in front of acc (acc = piece ⊕ acc); inactive runs are skipped.
void compositeEncodedInFront(Operator op, const PixelLayout& layout, std::byte* acc,
                             std::size_t count, std::span<const std::byte> encoded);

}  // namespace cl::compositor
