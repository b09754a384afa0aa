#pragma once
// A rectangle of image pixels: [x, x + width) × [y, y + height), y counted from the top row.
// The same type carries GL's texel rectangles (y counted from the bottom row); the code names those
// `glRegion` everywhere, and converts at one place (the renderer's toGl).
#include <cstddef>

namespace cl {

struct Region {
  int x = 0;
  int y = 0;
  int width = 0;
  int height = 0;

  [[nodiscard]] std::size_t area() const {
    return static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  }
  [[nodiscard]] bool empty() const { return width <= 0 || height <= 0; }
  [[nodiscard]] bool contains(int px, int py) const {
    return px >= x && px < x + width && py >= y && py < y + height;
  }
  // Grown by `by` pixels on every side, clipped to [0, width) × [0, height) (a region and its
  // halo).
  [[nodiscard]] Region grownWithin(int by, int imageWidth, int imageHeight) const {
    const int x0 = x - by < 0 ? 0 : x - by, y0 = y - by < 0 ? 0 : y - by;
    const int x1 = x + width + by > imageWidth ? imageWidth : x + width + by;
    const int y1 = y + height + by > imageHeight ? imageHeight : y + height + by;
    return {x0, y0, x1 - x0, y1 - y0};
  }
  // The pixels in both (empty, at the nearer corner, if they do not meet).
  [[nodiscard]] Region intersected(const Region& o) const {
    const int x0 = x > o.x ? x : o.x, y0 = y > o.y ? y : o.y;
    const int x1 = x + width < o.x + o.width ? x + width : o.x + o.width;
    const int y1 = y + height < o.y + o.height ? y + height : o.y + o.height;
    return {x0, y0, x1 > x0 ? x1 - x0 : 0, y1 > y0 ? y1 - y0 : 0};
  }
  // The bounding box of both (an empty one counts for nothing).
  [[nodiscard]] Region joined(const Region& o) const {
    if (empty()) return o.empty() ? Region{0, 0, 0, 0} : o;
    if (o.empty()) return *this;
    const int x0 = x < o.x ? x : o.x, y0 = y < o.y ? y : o.y;
    const int x1 = x + width > o.x + o.width ? x + width : o.x + o.width;
    const int y1 = y + height > o.y + o.height ? y + height : o.y + o.height;
    return {x0, y0, x1 - x0, y1 - y0};
  }
  friend bool operator==(const Region&, const Region&) = default;
};

}  // namespace cl
