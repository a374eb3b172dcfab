#include "trueseams/validate/cross_section.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>

namespace trueseams::validate {
namespace {
using V3 = std::array<double, 3>;
V3 sub(const V3& a, const V3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
V3 add(const V3& a, const V3& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
V3 mul(const V3& a, double s) { return {a[0] * s, a[1] * s, a[2] * s}; }
double dot(const V3& a, const V3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
V3 cross(const V3& a, const V3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double norm(const V3& a) { return std::sqrt(dot(a, a)); }
V3 unit(const V3& a) {
  const double n = norm(a);
  return n > 0 ? mul(a, 1.0 / n) : V3{0, 0, 0};
}
V3 anyPerpendicular(const V3& n) {
  const V3 t = std::abs(n[0]) < 0.9 ? V3{1, 0, 0} : V3{0, 1, 0};
  return unit(cross(n, t));
}
std::uint64_t edgeKey(std::uint32_t a, std::uint32_t b) {
  if (a > b) std::swap(a, b);
  return (static_cast<std::uint64_t>(a) << 32) | b;
}
}  // namespace

CrossSection computeCrossSection(const TriangleSoup& mesh, const SectionPlane& plane, double radius) {
  CrossSection cs;
  cs.plane = plane;
  cs.radius = radius;
  const V3 n = unit(plane.normal);
  const auto& P = mesh.points;
  struct Cut {
    std::uint64_t e[2];
    V3 p[2];
    std::uint32_t face;
  };
  std::vector<Cut> cuts;
  V3 meanNormal{0, 0, 0};
  for (std::uint32_t f = 0; f < mesh.faces.size(); ++f) {
    const auto& t = mesh.faces[f];
    double d[3];
    for (int k = 0; k < 3; ++k) d[k] = dot(sub(P[t[k]], plane.point), n);
    // A vertex exactly on the plane counts as above it, so every crossing is on an edge.
    Cut c{};
    int m = 0;
    for (int k = 0; k < 3 && m < 2; ++k) {
      const int j = (k + 1) % 3;
      const bool sk = d[k] >= 0, sj = d[j] >= 0;
      if (sk == sj) continue;
      const double a = d[k] / (d[k] - d[j]);
      c.p[m] = add(P[t[k]], mul(sub(P[t[j]], P[t[k]]), a));
      c.e[m] = edgeKey(t[k], t[j]);
      ++m;
    }
    if (m != 2) continue;
    if (norm(sub(c.p[0], plane.point)) > radius && norm(sub(c.p[1], plane.point)) > radius) continue;
    c.face = f;
    cuts.push_back(c);
    const V3 fn = unit(cross(sub(P[t[1]], P[t[0]]), sub(P[t[2]], P[t[0]])));
    meanNormal = add(meanNormal, fn);
  }
  cs.segments = cuts.size();
  V3 v = sub(meanNormal, mul(n, dot(meanNormal, n)));
  cs.vAxis = norm(v) > 1e-12 ? unit(v) : anyPerpendicular(n);
  cs.uAxis = unit(cross(cs.vAxis, n));
  // Chain cuts through shared mesh edges.
  std::unordered_multimap<std::uint64_t, std::uint32_t> byEdge;
  for (std::uint32_t i = 0; i < cuts.size(); ++i)
    for (int k = 0; k < 2; ++k) byEdge.emplace(cuts[i].e[k], i);
  std::vector<std::uint8_t> used(cuts.size(), 0);
  auto toUV = [&](const V3& p) {
    const V3 r = sub(p, plane.point);
    return std::array<double, 2>{dot(r, cs.uAxis), dot(r, cs.vAxis)};
  };
  auto nextCut = [&](std::uint64_t key, std::uint32_t from) -> long {
    auto range = byEdge.equal_range(key);
    for (auto it = range.first; it != range.second; ++it)
      if (it->second != from && !used[it->second]) return static_cast<long>(it->second);
    return -1;
  };
  for (std::uint32_t s = 0; s < cuts.size(); ++s) {
    if (used[s]) continue;
    used[s] = 1;
    std::vector<V3> fwd{cuts[s].p[0], cuts[s].p[1]};
    // Extend both ways.
    for (int dir = 0; dir < 2; ++dir) {
      std::uint64_t key = cuts[s].e[dir == 0 ? 1 : 0];
      std::uint32_t cur = s;
      std::vector<V3> ext;
      for (;;) {
        const long nx = nextCut(key, cur);
        if (nx < 0) break;
        used[nx] = 1;
        const Cut& c = cuts[nx];
        const int enter = c.e[0] == key ? 0 : 1;
        ext.push_back(c.p[1 - enter]);
        key = c.e[1 - enter];
        cur = static_cast<std::uint32_t>(nx);
      }
      if (dir == 0) fwd.insert(fwd.end(), ext.begin(), ext.end());
      else fwd.insert(fwd.begin(), ext.rbegin(), ext.rend());
    }
    CrossSection::Polyline pl;
    pl.piece = mesh.pieceOf(cuts[s].face);
    for (const V3& p : fwd) pl.points.push_back(toUV(p));
    cs.polylines.push_back(std::move(pl));
  }
  std::stable_sort(cs.polylines.begin(), cs.polylines.end(),
                   [](const CrossSection::Polyline& a, const CrossSection::Polyline& b) {
                     return a.points.size() > b.points.size();
                   });
  return cs;
}

SectionPlane sectionAcrossNearestBoundary(const TriangleSoup& mesh, const std::array<double, 3>& point,
                                          std::string label) {
  const auto& P = mesh.points;
  const std::vector<std::uint32_t> canon = weldExactDuplicates(P);
  std::unordered_map<std::uint64_t, int> count;
  count.reserve(mesh.faces.size() * 3);
  for (const auto& t : mesh.faces)
    for (int k = 0; k < 3; ++k) ++count[edgeKey(canon[t[k]], canon[t[(k + 1) % 3]])];
  double best = std::numeric_limits<double>::infinity();
  V3 dir{0, 0, 0};
  for (const auto& [key, c] : count) {
    if (c != 1) continue;
    const V3& a = P[key >> 32];
    const V3& b = P[key & 0xffffffffu];
    const V3 ab = sub(b, a);
    const double len2 = dot(ab, ab);
    if (len2 <= 0) continue;
    const double s = std::clamp(dot(sub(point, a), ab) / len2, 0.0, 1.0);
    const double d = norm(sub(point, add(a, mul(ab, s))));
    if (d < best) best = d, dir = unit(ab);
  }
  if (norm(dir) == 0) {
    double bestF = std::numeric_limits<double>::infinity();
    for (const auto& t : mesh.faces) {
      const V3 c = mul(add(add(P[t[0]], P[t[1]]), P[t[2]]), 1.0 / 3.0);
      const double d = norm(sub(c, point));
      if (d >= bestF) continue;
      bestF = d;
      double longest = -1;
      for (int k = 0; k < 3; ++k) {
        const V3 e = sub(P[t[(k + 1) % 3]], P[t[k]]);
        if (norm(e) > longest) longest = norm(e), dir = unit(e);
      }
    }
  }
  if (norm(dir) == 0) dir = {1, 0, 0};
  return SectionPlane{point, dir, std::move(label)};
}

void addThreadCuts(CrossSection& cs, const ThreadSet& threads) {
  const V3 n = unit(cs.plane.normal);
  for (const auto& pl : threads.polylines)
    for (std::size_t i = 0; i + 1 < pl.size(); ++i) {
      const V3& a = threads.points[pl[i]];
      const V3& b = threads.points[pl[i + 1]];
      const double da = dot(sub(a, cs.plane.point), n), db = dot(sub(b, cs.plane.point), n);
      if ((da >= 0) == (db >= 0)) continue;
      const V3 x = sub(add(a, mul(sub(b, a), da / (da - db))), cs.plane.point);
      if (norm(x) > cs.radius) continue;
      cs.threadPoints.push_back({dot(x, cs.uAxis), dot(x, cs.vAxis)});
    }
}

}  // namespace trueseams::validate
