#include "trueseams/seamline/seamline.h"

#include <algorithm>
#include <cmath>

#include "trueseams/util/error.h"

namespace trueseams {
namespace seamline {

namespace {

double cross(const Vec2d& a, const Vec2d& b) { return a[0] * b[1] - a[1] * b[0]; }

}  // namespace

void SeamlineSide::finalize() {
  TRUESEAMS_ASSERT(points.size() == vertexPiece.size(), "one piece per seamline vertex");
  TRUESEAMS_ASSERT(normals.empty() || normals.size() == points.size(), "one normal per seamline vertex");
  if (vertexMesh.empty()) vertexMesh.assign(points.size(), -1);
  if (pinned.empty()) pinned.assign(points.size(), Vec2d(0, 0));
  TRUESEAMS_ASSERT(vertexMesh.size() == points.size() && pinned.size() == points.size(),
                   "one mesh vertex and pin per seamline vertex");
  TRUESEAMS_ASSERT(chunkStart.size() >= 2, "a seamline side needs at least one chunk");
  // chunkStart arrives as the first *vertex* of each chunk (+ vertex count); turn it into
  // the first segment of each chunk.
  segmentStart.clear();
  std::vector<int> firstSegment;
  for (size_t c = 0; c + 1 < chunkStart.size(); ++c) {
    firstSegment.push_back(static_cast<int>(segmentStart.size()));
    TRUESEAMS_ASSERT(chunkStart[c + 1] - chunkStart[c] >= 2, "a seamline chunk needs at least one segment");
    for (int v = chunkStart[c]; v + 1 < chunkStart[c + 1]; ++v) segmentStart.push_back(v);
  }
  firstSegment.push_back(static_cast<int>(segmentStart.size()));
  chunkStart = std::move(firstSegment);
  arcStart.assign(1, 0.0);
  for (int s : segmentStart) arcStart.push_back(arcStart.back() + (points[s + 1] - points[s]).norm());
}

Vec2d SeamlineSide::point(int segment, double alpha) const {
  const Vec2d& x0 = points[segmentStart[segment]];
  const Vec2d& x1 = points[segmentStart[segment] + 1];
  return x0 + alpha * (x1 - x0);
}

Vec2d SeamlineSide::normal(int segment, double alpha) const {
  const Vec2d& n0 = normals[segmentStart[segment]];
  const Vec2d& n1 = normals[segmentStart[segment] + 1];
  if (alpha <= 0) return n0;
  if (alpha >= 1) return n1;
  Vec2d n = (1 - alpha) * n0 + alpha * n1;
  const double l = n.norm();
  // Normals of neighbours differ by at most θ_max (§4.2) < π, so the blend never vanishes.
  return l > 0 ? n / l : n0;
}

double SeamlineSide::normalCosine(int segment, double alpha) const {
  const int n = segments();
  auto perp = [&](int s) {
    const Vec2d d = points[segmentStart[s] + 1] - points[segmentStart[s]];
    const double l = d.norm();
    if (!(l > 0)) return Vec2d(0, 0);
    Vec2d q(d[1] / l, -d[0] / l);
    const Vec2d& ref = normals[segmentStart[s]];
    return (q | (ref + normals[segmentStart[s] + 1])) < 0 ? Vec2d(-q) : q;
  };
  auto chunkOf = [&](int s) {
    return static_cast<int>(std::upper_bound(chunkStart.begin(), chunkStart.end(), s) - chunkStart.begin()) - 1;
  };
  // The neighbour across the segment's start (-1 = none) and end, within its chunk.
  const int c = chunkOf(segment);
  int before = segment > chunkStart[c] ? segment - 1 : -1;
  int after = segment + 1 < chunkStart[c + 1] ? segment + 1 : -1;
  if (closed && chunkStart.size() == 2) {
    if (before < 0) before = n - 1;
    if (after < 0) after = 0;
  }
  const Vec2d own = perp(segment);
  auto bisector = [&](int other) {
    if (other < 0 || other == segment) return own;
    const Vec2d b = own + perp(other);
    const double l = b.norm();
    return l > 1e-12 ? Vec2d(b / l) : own;
  };
  const Vec2d g0 = bisector(before), g1 = bisector(after);
  const double a = std::clamp(alpha, 0.0, 1.0);
  Vec2d g = (1 - a) * g0 + a * g1;
  const double l = g.norm();
  if (!(l > 1e-12)) return 1.0;
  return std::clamp(normal(segment, alpha) | (g / l), 1e-3, 1.0);
}

bool SeamlineSide::handsOverBefore(int segment) const {
  if (segment <= 0 || segment >= segments()) return false;
  if (std::find(chunkStart.begin() + 1, chunkStart.end() - 1, segment) == chunkStart.end() - 1) return false;
  const int first = segmentStart[segment], last = segmentStart[segment - 1] + 1;
  // Two chunks on one boundary vertex run on into each other: no wedge between them.
  return !(vertexPiece[first] == vertexPiece[last] && vertexMesh[first] >= 0 && vertexMesh[first] == vertexMesh[last]);
}

double SeamlineSide::alphaMin(int segment) const {
  const double extend = segment == 0 && !closed ? extendBefore
                        : extendAtHandovers > 0 && handsOverBefore(segment) ? extendAtHandovers
                                                                            : 0.0;
  if (extend > 0) {
    const double l = segmentLength(segment);
    return l > 0 ? -extend / l : 0.0;
  }
  return 0.0;
}

double SeamlineSide::alphaMax(int segment) const {
  const double extend = segment == segments() - 1 && !closed ? extendAfter
                        : extendAtHandovers > 0 && handsOverAfter(segment) ? extendAtHandovers
                                                                           : 0.0;
  if (extend > 0) {
    const double l = segmentLength(segment);
    return l > 0 ? 1.0 + extend / l : 1.0;
  }
  return 1.0;
}

std::optional<SeamlineCoordinates> segmentCoordinates(const SeamlineSide& side, int segment, const Vec2d& p) {
  const Vec2d x0 = side.points[side.segmentStart[segment]];
  const Vec2d x1 = side.points[side.segmentStart[segment] + 1];
  const Vec2d n0 = side.normals[side.segmentStart[segment]];
  const Vec2d n1 = side.normals[side.segmentStart[segment] + 1];
  const Vec2d d = x1 - x0, q = p - x0, dn = n1 - n0;
  const double lo = side.alphaMin(segment), hi = side.alphaMax(segment);
  const double scale = d.norm() + q.norm();
  const double eps = 1e-12;
  std::optional<SeamlineCoordinates> best;
  auto consider = [&](double a) {
    if (!std::isfinite(a) || a < lo - 1e-9 || a > hi + 1e-9) return;
    a = std::clamp(a, lo, hi);
    const Vec2d n = side.normal(segment, a);
    const Vec2d r = q - a * d;
    // Reject a root of the squared form where the offset is not along N(α).
    if (std::abs(cross(n, r)) > 1e-7 * (scale + 1e-30)) return;
    const double u = r | n;
    if (!best || std::abs(u) < std::abs(best->u)) best = SeamlineCoordinates{segment, a, u};
  };
  // Eq. 5 inside the segment: cross((1−α)N0 + αN1, q − αd) = 0, i.e. Aα² + Bα + C = 0.
  const double A = -cross(dn, d), B = cross(dn, q) - cross(n0, d), C = cross(n0, q);
  const double mag = std::abs(A) + std::abs(B) + std::abs(C);
  if (mag > 0) {
    if (std::abs(A) <= eps * mag) {
      if (std::abs(B) > eps * mag) consider(-C / B);
    } else {
      double disc = B * B - 4 * A * C;
      if (disc < 0 && disc > -1e-12 * B * B) disc = 0;
      if (disc >= 0) {
        const double sq = std::sqrt(disc);
        const double t = -0.5 * (B + (B >= 0 ? sq : -sq));
        consider(t / A);
        if (t != 0) consider(C / t);
      }
    }
  } else {
    consider(0);  // p on a degenerate segment's point with parallel normals
  }
  // End extensions: the normal is constant there, α is linear.
  if (lo < 0) {
    const double den = cross(n0, d);
    if (std::abs(den) > 0) {
      const double a = cross(n0, q) / den;
      if (a < 0) consider(a);
    }
  }
  if (hi > 1) {
    const double den = cross(n1, d);
    if (std::abs(den) > 0) {
      const double a = cross(n1, q) / den;
      if (a > 1) consider(a);
    }
  }
  return best;
}

}  // namespace seamline
}  // namespace trueseams
