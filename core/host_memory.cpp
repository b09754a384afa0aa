#include "core/host_memory.hpp"

// Under SimGrid's SMPI, smpicxx makes malloc and its kin macros (SMPI's shared allocations), which
// <malloc.h> cannot be declared under; this file calls none of them, so they go.
#ifdef CLUSTERLIGHT_SMPI
#undef malloc
#undef calloc
#undef realloc
#undef free
#endif
#include <malloc.h>

#include <algorithm>
#include <fstream>
#include <string>
#include <utility>

namespace cl {

void retainFreedMemory() {
  // Above 1 GiB a block still gets its own mapping; below, it comes from (and returns to) the heap,
  // and the heap keeps up to 1 GiB of free memory at its top instead of trimming it.
  mallopt(M_MMAP_THRESHOLD, 1 << 30);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  mallopt(M_TOP_PAD, 64 << 20);
}

namespace {

// The first number in a file ("max" or a missing file: -1).
std::int64_t readNumber(const std::string& path) {
  std::ifstream in(path);
  long long v = -1;
  if (!(in >> v)) return -1;
  return v;
}

// The memory limit and use of this process's cgroup: v2 ("0::/path": memory.max, .current) or
// v1 ("N:memory:/path": memory.limit_in_bytes, .usage_in_bytes). {-1, -1} without one.
std::pair<std::int64_t, std::int64_t> cgroupMemory() {
  std::ifstream in("/proc/self/cgroup");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("0::", 0) == 0) {
      const std::string dir = "/sys/fs/cgroup" + line.substr(3);
      const std::int64_t max = readNumber(dir + "/memory.max");
      if (max > 0) return {max, readNumber(dir + "/memory.current")};
    }
    const std::size_t at = line.find(":memory:");
    if (at != std::string::npos) {
      const std::string dir = "/sys/fs/cgroup/memory" + line.substr(at + 8);
      const std::int64_t max = readNumber(dir + "/memory.limit_in_bytes");
      if (max > 0) return {max, readNumber(dir + "/memory.usage_in_bytes")};
    }
  }
  return {-1, -1};
}

}  // namespace

std::int64_t availableHostMemory() {
  std::int64_t available = -1;
  std::ifstream meminfo("/proc/meminfo");
  std::string key;
  long long kib = 0;
  std::string unit;
  while (meminfo >> key >> kib >> unit)
    if (key == "MemAvailable:") {
      available = std::int64_t{kib} * 1024;
      break;
    }
  const auto [max, used] = cgroupMemory();
  if (max > 0 && used >= 0) {
    {
      const std::int64_t left = std::max<std::int64_t>(max - used, 0);
      available = available < 0 ? left : std::min(available, left);
    }
  }
  return available;
}

}  // namespace cl
