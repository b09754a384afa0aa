#pragma once
// Host memory: how much a process may still allocate, and the allocator's policy for frames.
#include <cstdint>

namespace cl {

// Frames allocate large buffers (images of tens to hundreds of MB). glibc serves blocks above its
// mmap threshold (at most 32 MiB) with fresh mappings and unmaps them on free, so every frame
// would fault every page in again, which costs more than the frame's rendering at 1080p on the
// machines measured (bench/README.md). Calling this once at start keeps freed memory in the heap
// for reuse.
void retainFreedMemory();

// Bytes this process may still allocate on its node: the kernel's MemAvailable, or less where the
// process's cgroup (a batch scheduler's job) has a lower limit left. -1 if neither can be read.
[[nodiscard]] std::int64_t availableHostMemory();

}  // namespace cl
