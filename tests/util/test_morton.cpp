#include <catch2/catch.hpp>

#include <cstdint>
#include <random>

#include "trueseams/util/morton.h"

using namespace trueseams;

TEST_CASE("Morton keys interleave x into the even bits and y into the odd, all 32 of each", "[util]") {
  CHECK(mortonKey(0, 0) == 0);
  CHECK(mortonKey(1, 0) == 1);
  CHECK(mortonKey(0, 1) == 2);
  CHECK(mortonKey(3, 0) == 5);
  CHECK(mortonKey(0xffffffffu, 0) == 0x5555555555555555ULL);
  CHECK(mortonKey(0, 0xffffffffu) == 0xaaaaaaaaaaaaaaaaULL);
  // Against the bit-by-bit definition.
  std::mt19937 rng(3);
  for (int i = 0; i < 1000; ++i) {
    const std::uint32_t x = rng(), y = rng();
    std::uint64_t expect = 0;
    for (int b = 0; b < 32; ++b) expect |= (std::uint64_t(x >> b & 1) << (2 * b)) | (std::uint64_t(y >> b & 1) << (2 * b + 1));
    CHECK(mortonKey(x, y) == expect);
  }
  // Z order: the four quadrants of a square come in turn.
  CHECK(mortonKey(1, 1) < mortonKey(2, 0));
  CHECK(mortonKey(3, 3) < mortonKey(0, 4));
}
