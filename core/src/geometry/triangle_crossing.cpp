#include "trueseams/geometry/triangle_crossing.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/intersections.h>

#include <algorithm>
#include <limits>

namespace trueseams {
namespace geometry {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_3;
using Triangle = K::Triangle_3;
using Segment = K::Segment_3;

Point toPoint(const Vec3d& p) { return Point(p[0], p[1], p[2]); }

/// Whether the points q (all but those flagged in `skip`) lie strictly on one side of the
/// plane of t, decided in doubles with a margin far above their rounding (so never where
/// the exact answer differs); false when unsure, for the exact predicates to decide.
bool clearlyOneSide(const std::array<Vec3d, 3>& t, const std::array<Vec3d, 3>& q, int skip = -1) {
  const Vec3d n = OpenMesh::cross(t[1] - t[0], t[2] - t[0]);
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  double reach = std::max((t[1] - t[0]).norm(), (t[2] - t[0]).norm());
  for (int k = 0; k < 3; ++k) {
    if (k == skip) continue;
    const Vec3d d = q[k] - t[0];
    const double s = n | d;
    lo = std::min(lo, s), hi = std::max(hi, s);
    reach = std::max(reach, d.norm());
  }
  const double tol = 1e-9 * n.norm() * reach + 1e-300;
  return lo > tol || hi < -tol;
}

}  // namespace

bool trianglesCross(const std::array<int, 3>& ta, const std::array<Vec3d, 3>& a, const std::array<int, 3>& tb,
                    const std::array<Vec3d, 3>& b) {
  int shared = 0, ia[3], ib[3];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (ta[i] == tb[j]) ia[shared] = i, ib[shared] = j, ++shared;
  if (shared == 3) return true;  // the same triangle twice: full overlap
  if (shared == 0) {
    // Cheap rejections first: boxes apart, or one triangle clearly on one side of the
    // other's plane.
    for (int d = 0; d < 3; ++d) {
      const double alo = std::min({a[0][d], a[1][d], a[2][d]}), ahi = std::max({a[0][d], a[1][d], a[2][d]});
      const double blo = std::min({b[0][d], b[1][d], b[2][d]}), bhi = std::max({b[0][d], b[1][d], b[2][d]});
      if (ahi < blo || bhi < alo) return false;
    }
    if (clearlyOneSide(a, b) || clearlyOneSide(b, a)) return false;
  }
  // One shared corner: the other two of one triangle clearly on one side of the other's
  // plane (they meet at the corner only). Two: the far corner clearly off the plane (a
  // fold, not an overlap).
  if (shared == 1 && (clearlyOneSide(a, b, ib[0]) || clearlyOneSide(b, a, ia[0]))) return false;
  if (shared == 2) {
    const Vec3d& far = b[3 - ib[0] - ib[1]];
    if (clearlyOneSide(a, {{far, far, far}})) return false;
  }
  const Point A[3] = {toPoint(a[0]), toPoint(a[1]), toPoint(a[2])};
  const Point B[3] = {toPoint(b[0]), toPoint(b[1]), toPoint(b[2])};
  if (shared == 2) {
    // A shared edge: the two overlap only if coplanar and on the same side of it.
    const Point& p = A[ia[0]];
    const Point& q = A[ia[1]];
    const Point& r = A[3 - ia[0] - ia[1]];
    const Point& s = B[3 - ib[0] - ib[1]];
    return CGAL::orientation(p, q, r, s) == CGAL::COPLANAR && CGAL::coplanar_orientation(p, q, r, s) == CGAL::POSITIVE;
  }
  if (shared == 1) {
    const int a0 = ia[0], b0 = ib[0];
    const Point &a1 = A[(a0 + 1) % 3], &a2 = A[(a0 + 2) % 3];
    const Point &b1 = B[(b0 + 1) % 3], &b2 = B[(b0 + 2) % 3];
    // B's other corners strictly on one side of A's plane (or the other way round): the
    // two meet only at the shared corner.
    const auto o1 = CGAL::orientation(A[0], A[1], A[2], b1), o2 = CGAL::orientation(A[0], A[1], A[2], b2);
    if (o1 != CGAL::COPLANAR && o1 == o2) return false;
    const auto o3 = CGAL::orientation(B[0], B[1], B[2], a1), o4 = CGAL::orientation(B[0], B[1], B[2], a2);
    if (o3 != CGAL::COPLANAR && o3 == o4) return false;
    return CGAL::do_intersect(Segment(a1, a2), Triangle(B[0], B[1], B[2])) ||
           CGAL::do_intersect(Segment(b1, b2), Triangle(A[0], A[1], A[2]));
  }
  // No shared corner: the rejections above, then exactly (one triangle strictly on one
  // side of the other's plane), then the full test.
  const auto o0 = CGAL::orientation(A[0], A[1], A[2], B[0]);
  if (o0 != CGAL::COPLANAR && o0 == CGAL::orientation(A[0], A[1], A[2], B[1]) &&
      o0 == CGAL::orientation(A[0], A[1], A[2], B[2]))
    return false;
  const auto q0 = CGAL::orientation(B[0], B[1], B[2], A[0]);
  if (q0 != CGAL::COPLANAR && q0 == CGAL::orientation(B[0], B[1], B[2], A[1]) &&
      q0 == CGAL::orientation(B[0], B[1], B[2], A[2]))
    return false;
  return CGAL::do_intersect(Triangle(A[0], A[1], A[2]), Triangle(B[0], B[1], B[2]));
}

}  // namespace geometry
}  // namespace trueseams
