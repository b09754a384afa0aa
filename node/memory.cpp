#include "node/memory.hpp"

#include <malloc.h>

namespace cl {

void retainFreedMemory() {
  // Above 1 GiB a block still gets its own mapping; below, it comes from (and returns to) the heap,
  // and the heap keeps up to 1 GiB of free memory at its top instead of trimming it.
  mallopt(M_MMAP_THRESHOLD, 1 << 30);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  mallopt(M_TOP_PAD, 64 << 20);
}

}  // namespace cl
