#pragma once
// Frames allocate large buffers (images of tens to hundreds of MB). glibc serves blocks above its
// mmap threshold (at most 32 MiB) with fresh mappings and unmaps them on free, so every frame
// would fault every page in again — on the VMs we measured, ~10 µs a page, more than the frame's
// rendering at 1080p. Calling this once at start keeps freed memory in the heap for reuse.
namespace cl {

void retainFreedMemory();

}  // namespace cl
