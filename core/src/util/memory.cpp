#include "trueseams/util/memory.h"

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace trueseams {

void releaseFreedMemory() {
#if defined(__GLIBC__)
  malloc_trim(0);
#endif
}

}  // namespace trueseams
