#include "robot/allocator.h"

#include <malloc.h>

namespace vtrb {

void RetainFreedMemory() {
  // No allocation is served by mmap(), so none is unmapped on free; and the top of the heap is
  // never given back (the threshold is the largest value mallopt accepts).
  mallopt(M_MMAP_MAX, 0);
  mallopt(M_TRIM_THRESHOLD, 0x7fffffff);
}

}  // namespace vtrb
