#include "trueseams/util/memory.h"

#include <cstdlib>  // defines __GLIBC__ on glibc, which the test below needs: without it both were empty

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace trueseams {

bool releaseFreedMemory() {
#if defined(__GLIBC__)
  return malloc_trim(0) != 0;
#else
  return false;
#endif
}

void mapLargeBlocks() {
#if defined(__GLIBC__)
  mallopt(M_MMAP_THRESHOLD, 1 << 20);  // set, it no longer rises
#endif
}

void keepFreedMemoryForReuse() {
#if defined(__GLIBC__)
  mallopt(M_MMAP_THRESHOLD, 32 << 20);  // glibc's largest: blocks above it are mapped whatever is set
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  mallopt(M_TOP_PAD, 64 << 20);
#endif
}

}  // namespace trueseams
