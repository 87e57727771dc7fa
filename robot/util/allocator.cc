#include "robot/util/allocator.h"

#include <malloc.h>

namespace vtrb {

void RetainFreedMemory() {
  // No allocation of the main arena is served by mmap(), so none is unmapped on free; and the top
  // of its heap is never given back (-1 turns trimming off).
  mallopt(M_MMAP_MAX, 0);
  mallopt(M_TRIM_THRESHOLD, -1);
}

}  // namespace vtrb
