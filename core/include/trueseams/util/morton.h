#pragma once
// Morton (Z-order) keys, to number a mesh so that what lies together in the plane lies
// together in memory (the fabric meshes, the seamed surface's triangles).
#include <cstdint>

namespace trueseams {

/// x's bits in the even bits of the result, y's in the odd: points sorted by the key of
/// their quantised coordinates follow a Z curve.
inline std::uint64_t mortonKey(std::uint32_t x, std::uint32_t y) {
  auto spread = [](std::uint64_t v) {  // the 32 bits of v to the even bits of the result
    v = (v | (v << 16)) & 0x0000ffff0000ffffULL;
    v = (v | (v << 8)) & 0x00ff00ff00ff00ffULL;
    v = (v | (v << 4)) & 0x0f0f0f0f0f0f0f0fULL;
    v = (v | (v << 2)) & 0x3333333333333333ULL;
    v = (v | (v << 1)) & 0x5555555555555555ULL;
    return v;
  };
  return spread(x) | spread(y) << 1;
}

}  // namespace trueseams
