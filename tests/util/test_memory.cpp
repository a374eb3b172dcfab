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

#if defined(__GLIBC__)
TEST_CASE("with large blocks mapped, a freed array goes back to the system, not into the heap's free space",
          "[util]") {
  // Largest first: under glibc's own threshold, the 16 MiB block freed would raise it past
  // the smaller ones, which would then come from the heap and stay there when freed (one
  // stage's arrays after another's, leaving the heap full of holes).
  mapLargeBlocks();
  for (const size_t bytes : {size_t(16) << 20, size_t(4) << 20, size_t(1) << 20}) {
    CAPTURE(bytes);
    const size_t mappedBefore = mallinfo2().hblkhd, freeBefore = mallinfo2().fordblks;
    char* block = static_cast<char*>(std::malloc(bytes));
    REQUIRE(block);
    std::memset(block, 1, bytes);
    CHECK(mallinfo2().hblkhd >= mappedBefore + bytes);  // mapped on its own
    std::free(block);
    CHECK(mallinfo2().hblkhd == mappedBefore);  // unmapped
    CHECK(mallinfo2().fordblks < freeBefore + bytes);  // not kept as free heap
  }
  keepFreedMemoryForReuse();  // and the frames' setting still wins when asked for after it
  char* block = static_cast<char*>(std::malloc(size_t(4) << 20));
  REQUIRE(block);
  const size_t mapped = mallinfo2().hblkhd;
  std::free(block);
  CHECK(mallinfo2().hblkhd == mapped);  // it was in the heap, not mapped
}
#endif
