#include "trueseams/lift/rest_angles.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "trueseams/util/error.h"

namespace trueseams {
namespace lift {

double signedDihedral(const Vec3d& a, const Vec3d& b, const Vec3d& c, const Vec3d& d) {
  const Vec3d e = b - a;
  const Vec3d n1 = OpenMesh::cross(e, c - a);  // triangle (a, b, c)
  const Vec3d n2 = OpenMesh::cross(a - b, d - b);  // triangle (b, a, d)
  const double el = e.norm();
  if (!(el > 0) || !(n1.norm() > 0) || !(n2.norm() > 0)) return 0;
  // Positive when the second face rises towards n1, i.e. the two turn towards their normals.
  return std::atan2(OpenMesh::dot(OpenMesh::cross(n2, n1), e) / el, OpenMesh::dot(n1, n2));
}

std::vector<RestAngle> ironingRestAngles(const std::vector<std::array<int, 3>>& triangles,
                                         const std::vector<Vec3d>& folded, const std::vector<Vec3d>& unfolded,
                                         double threshold) {
  TRUESEAMS_ASSERT(folded.size() == unfolded.size(), "folded and unfolded positions index the same nodes");
  // Half-edge (a, b) -> the third corner of the triangle that has it.
  std::unordered_map<long long, int> third;
  third.reserve(triangles.size() * 3);
  auto key = [](int a, int b) { return (static_cast<long long>(a) << 32) | static_cast<unsigned>(b); };
  for (const auto& t : triangles)
    for (int k = 0; k < 3; ++k) {
      auto [it, fresh] = third.emplace(key(t[k], t[(k + 1) % 3]), t[(k + 2) % 3]);
      if (!fresh) it->second = -1;  // non-manifold: skipped
    }
  std::vector<RestAngle> out;
  for (const auto& [k, c] : third) {
    const int a = static_cast<int>(k >> 32), b = static_cast<int>(k & 0xffffffff);
    if (a > b || c < 0) continue;  // each edge once, from its lower-index side
    auto it = third.find(key(b, a));
    if (it == third.end() || it->second < 0) continue;
    const int d = it->second;
    const double angle = signedDihedral(folded[a], folded[b], folded[c], folded[d]) -
                         signedDihedral(unfolded[a], unfolded[b], unfolded[c], unfolded[d]);
    if (std::abs(angle) > threshold) out.push_back({a, b, angle});
  }
  std::sort(out.begin(), out.end(), [](const RestAngle& x, const RestAngle& y) {
    return x.a != y.a ? x.a < y.a : x.b < y.b;
  });
  return out;
}

}  // namespace lift
}  // namespace trueseams
