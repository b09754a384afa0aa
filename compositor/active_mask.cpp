#include "compositor/active_mask.hpp"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <string>

#include "core/errors.hpp"

namespace cl::compositor {

namespace {

// Sorts `runs` and merges those that overlap or touch.
std::vector<ActiveMask::Run> normalised(std::vector<ActiveMask::Run> runs) {
  std::sort(runs.begin(), runs.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<ActiveMask::Run> out;
  for (const ActiveMask::Run& r : runs) {
    if (r.count == 0) continue;
    if (!out.empty() && r.first <= out.back().first + out.back().count)
      out.back().count =
          std::max(out.back().first + out.back().count, r.first + r.count) - out.back().first;
    else
      out.push_back(r);
  }
  return out;
}

}  // namespace

ActiveMask ActiveMask::ofRegion(const Region& active, int width) {
  ActiveMask m;
  if (active.empty()) return m;
  const auto w = static_cast<std::size_t>(width);
  if (active.x == 0 && active.width == width) {
    m.runs_.push_back({static_cast<std::size_t>(active.y) * w, active.area()});
    return m;
  }
  for (int y = active.y; y < active.y + active.height; ++y)
    m.runs_.push_back({static_cast<std::size_t>(y) * w + static_cast<std::size_t>(active.x),
                       static_cast<std::size_t>(active.width)});
  return m;
}

ActiveMask ActiveMask::ofRunTable(std::span<const std::byte> table, std::size_t count) {
  auto take = [&](std::size_t at) {
    std::uint32_t v;
    std::memcpy(&v, table.data() + at, 4);
    return static_cast<std::size_t>(v);
  };
  if (table.size() < 4) throw InternalError("active mask: truncated run table");
  const std::size_t n = take(0);
  if (n > count + 1 || table.size() < 4 + 8 * n)
    throw InternalError("active mask: a run table of " + std::to_string(n) + " runs in " +
                        std::to_string(table.size()) + " bytes");
  ActiveMask m;
  std::size_t pixel = 0;
  for (std::size_t r = 0; r < n; ++r) {
    const std::size_t skip = take(4 + 8 * r), active = take(8 + 8 * r);
    if (skip > count - pixel || active > count - pixel - skip)
      throw InternalError("active mask: runs exceed the " + std::to_string(count) + " pixels");
    pixel += skip;
    if (active > 0) {
      if (!m.runs_.empty() && m.runs_.back().first + m.runs_.back().count == pixel)
        m.runs_.back().count += active;
      else
        m.runs_.push_back({pixel, active});
    }
    pixel += active;
  }
  if (pixel != count)
    throw InternalError("active mask: a run table of " + std::to_string(pixel) + " pixels for " +
                        std::to_string(count));
  return m;
}

ActiveMask ActiveMask::united(const std::vector<std::pair<ActiveMask, std::size_t>>& parts) {
  std::vector<Run> all;
  for (const auto& [mask, at] : parts)
    for (const Run& r : mask.runs_) all.push_back({r.first + at, r.count});
  ActiveMask m;
  m.runs_ = normalised(std::move(all));
  return m;
}

ActiveMask ActiveMask::slice(std::size_t first, std::size_t count) const {
  ActiveMask m;
  const std::size_t end = first + count;
  auto it = std::lower_bound(runs_.begin(), runs_.end(), first,
                             [](const Run& r, std::size_t p) { return r.first + r.count <= p; });
  for (; it != runs_.end() && it->first < end; ++it) {
    const std::size_t a = std::max(it->first, first), b = std::min(it->first + it->count, end);
    if (b > a) m.runs_.push_back({a - first, b - a});
  }
  return m;
}

std::vector<std::byte> ActiveMask::runTable(std::size_t count) const {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
  std::size_t pixel = 0;
  for (const Run& r : runs_) {
    pairs.emplace_back(static_cast<std::uint32_t>(r.first - pixel),
                       static_cast<std::uint32_t>(r.count));
    pixel = r.first + r.count;
  }
  if (pixel < count) pairs.emplace_back(static_cast<std::uint32_t>(count - pixel), 0);
  std::vector<std::byte> out(4 + 8 * pairs.size());
  const auto n = static_cast<std::uint32_t>(pairs.size());
  std::memcpy(out.data(), &n, 4);
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    std::memcpy(out.data() + 4 + 8 * i, &pairs[i].first, 4);
    std::memcpy(out.data() + 8 + 8 * i, &pairs[i].second, 4);
  }
  return out;
}

std::size_t ActiveMask::pixels() const {
  std::size_t n = 0;
  for (const Run& r : runs_) n += r.count;
  return n;
}

}  // namespace cl::compositor
