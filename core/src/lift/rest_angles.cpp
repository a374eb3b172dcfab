#include "trueseams/lift/rest_angles.h"

#include <algorithm>
#include <cmath>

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
  return ironingRestAngles(triangles, folded.data(), unfolded.data(), folded.size(), threshold);
}

std::vector<RestAngle> ironingRestAngles(const std::vector<std::array<int, 3>>& triangles, const Vec3d* folded,
                                         const Vec3d* unfolded, size_t nodes, double threshold) {
  for (const auto& t : triangles)
    for (int k = 0; k < 3; ++k)
      TRUESEAMS_ASSERT(t[k] >= 0 && static_cast<size_t>(t[k]) < nodes, "triangle corners index the positions given");
  // Half-edges keyed by their undirected edge, sorted so that the two of an interior edge
  // are neighbours (faster than hashing millions of them); 16 bytes each, the ends read
  // back from the key: a garment's half-edges were most of its peak memory once lifted.
  struct HalfEdge {
    long long key;  // (min, max) node pair
    int third;      // the triangle's other corner
    int forward;    // 1 when the half-edge runs from min to max (min < max)
  };
  std::vector<HalfEdge> he;
  he.reserve(triangles.size() * 3);
  for (const auto& t : triangles)
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      const long long key = (static_cast<long long>(std::min(a, b)) << 32) | static_cast<unsigned>(std::max(a, b));
      he.push_back({key, t[(k + 2) % 3], a < b ? 1 : 0});
    }
  // In place (a radix sort's second array of them was the skirt's peak memory).
  std::sort(he.begin(), he.end(), [](const HalfEdge& x, const HalfEdge& y) { return x.key < y.key; });
  // Exactly two half-edges, opposite ways round: an interior, manifold edge (an edge from a
  // node to itself runs both ways).
  auto interior = [&](size_t i, size_t j) {
    if (j - i != 2) return false;
    const int lo = static_cast<int>(he[i].key >> 32), hi = static_cast<int>(he[i].key & 0xffffffffLL);
    return lo == hi || he[i].forward != he[i + 1].forward;
  };
  auto runEnd = [&](size_t i) {
    size_t j = i + 1;
    while (j < he.size() && he[j].key == he[i].key) ++j;
    return j;
  };
  size_t edges = 0;  // the most there can be: held once, at that size, not grown
  for (size_t i = 0; i < he.size();) {
    const size_t j = runEnd(i);
    edges += interior(i, j) ? 1 : 0;
    i = j;
  }
  std::vector<RestAngle> out;
  out.reserve(edges);
  for (size_t i = 0; i < he.size();) {
    const size_t j = runEnd(i);
    if (interior(i, j)) {
      const size_t x = he[i].forward ? i : i + 1;  // (a, b, c) with a < b
      const size_t y = he[i].forward ? i + 1 : i;  // (b, a, d)
      const int a = static_cast<int>(he[x].key >> 32), b = static_cast<int>(he[x].key & 0xffffffffLL);
      const int c = he[x].third, d = he[y].third;
      const double angle = signedDihedral(folded[a], folded[b], folded[c], folded[d]) -
                           signedDihedral(unfolded[a], unfolded[b], unfolded[c], unfolded[d]);
      if (std::abs(angle) > threshold) out.push_back({a, b, angle});
    }
    i = j;
  }
  std::sort(out.begin(), out.end(), [](const RestAngle& x, const RestAngle& y) {
    return x.a != y.a ? x.a < y.a : x.b < y.b;
  });
  return out;
}

}  // namespace lift
}  // namespace trueseams
