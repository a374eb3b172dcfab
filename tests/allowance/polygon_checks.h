#pragma once
// Plain double-precision polygon predicates for tests of outlines and layouts (the code
// under test uses exact ones; these only need to be right away from ties).
#include <algorithm>
#include <vector>

#include "trueseams/garment/mesh.h"

namespace trueseams::test {

inline double distToSegment(const Vec2d& p, const Vec2d& a, const Vec2d& b) {
  const Vec2d d = b - a;
  const double l2 = d.sqrnorm();
  const double t = l2 > 0 ? std::clamp(((p - a) | d) / l2, 0.0, 1.0) : 0.0;
  return (p - (a + d * t)).norm();
}

inline double distToPolygon(const Vec2d& p, const std::vector<Vec2d>& poly) {
  double d = 1e300;
  for (size_t i = 0; i < poly.size(); ++i) d = std::min(d, distToSegment(p, poly[i], poly[(i + 1) % poly.size()]));
  return d;
}

/// Even-odd point in polygon.
inline bool inside(const Vec2d& p, const std::vector<Vec2d>& poly) {
  bool in = false;
  for (size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++)
    if ((poly[i][1] > p[1]) != (poly[j][1] > p[1]) &&
        p[0] < (poly[j][0] - poly[i][0]) * (p[1] - poly[i][1]) / (poly[j][1] - poly[i][1]) + poly[i][0])
      in = !in;
  return in;
}

/// Do segments ab and cd cross properly?
inline bool segmentsCross(const Vec2d& a, const Vec2d& b, const Vec2d& c, const Vec2d& d) {
  const double d1 = orient2d(c, d, a), d2 = orient2d(c, d, b), d3 = orient2d(a, b, c), d4 = orient2d(a, b, d);
  return ((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0)) && d1 != 0 && d2 != 0 && d3 != 0 && d4 != 0;
}

/// Do two polygons overlap (their boundaries cross, or one lies inside the other)?
inline bool overlap(const std::vector<Vec2d>& a, const std::vector<Vec2d>& b) {
  for (size_t i = 0; i < a.size(); ++i)
    for (size_t j = 0; j < b.size(); ++j)
      if (segmentsCross(a[i], a[(i + 1) % a.size()], b[j], b[(j + 1) % b.size()])) return true;
  return inside(a[0], b) || inside(b[0], a);
}

}  // namespace trueseams::test
