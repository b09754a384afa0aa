#pragma once
// The compositing operators. Each folds a contribution that lies *behind* into an accumulator that
// lies in front, pixel by pixel, in place:
//  - depth-nearest: keep every channel of the pixel with the smaller "Z"; a tie keeps the front
//    one, except at Z = +inf (nothing there), where it keeps the accumulator;
//  - over (premultiplied RGBA): acc = acc + back·(1 − acc.A), computed in float, stored in the
//    channel's type;
//  - sum: acc = acc + back in every channel (Monte Carlo contributions).
// Folding contributions in front-to-back order gives the serial composite.
#include <cstddef>
#include <string>

#include "compositor/pixel_layout.hpp"

namespace cl::compositor {

enum class Operator { kDepthNearest, kOver, kSum };

[[nodiscard]] std::string operatorName(Operator op);

// Throws InternalError if the layout cannot carry the operator (depth needs "Z"; over needs
// R, G, B, A of one type and nothing else; sum no "Z").
void checkLayoutFor(Operator op, const PixelLayout& layout);

void compositeBehind(Operator op, const PixelLayout& layout, std::byte* acc, const std::byte* back,
                     std::size_t pixels);

// The same with the contribution in front: acc = front ⊕ acc (a depth tie keeps `front`).
void compositeInFront(Operator op, const PixelLayout& layout, std::byte* acc,
                      const std::byte* front, std::size_t pixels);

// Blends a background colour under premultiplied colour once, at the end: c + bg·(1 − A).
void blendBackground(const PixelLayout& layout, std::byte* pixels, std::size_t count,
                     const float background[4]);

}  // namespace cl::compositor
