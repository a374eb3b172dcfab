#include <catch2/catch.hpp>

#include <cstdlib>
#include <cstring>

#include "trueseams/util/memory.h"

#if defined(__GLIBC__)
#include <malloc.h>
#endif

using namespace trueseams;

#if defined(__GLIBC__)
TEST_CASE("freed blocks stay in the heap for reuse, and go back to the system when asked", "[util]") {
  keepFreedMemoryForReuse();
  constexpr size_t kBlock = 16 << 20;  // a frame's fabric positions are ~20 MB
  char* block = static_cast<char*>(std::malloc(kBlock));
  REQUIRE(block);
  std::memset(block, 1, kBlock);  // its pages faulted in
  const size_t before = mallinfo2().fordblks;
  std::free(block);
  // Mapped blocks are unmapped when freed and never counted free: kept, it is.
  CHECK(mallinfo2().fordblks >= before + kBlock);
  CHECK(releaseFreedMemory());
}
#endif
