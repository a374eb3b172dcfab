#include "trueseams/lift/lift.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "trueseams/util/error.h"

namespace trueseams {
namespace lift {

namespace {
bool validSupport(const SeamedSurface& s, const FabricNodeSupport& n) {
  if (n.piece < 0 || n.piece >= int(s.pieceTriangle.size())) return false;
  return n.face >= 0 && n.face < int(s.pieceTriangle[n.piece].size());
}
}  // namespace

Vec3d supportPoint(const SeamedSurface& surface, const FabricNodeSupport& n) {
  const auto& t = surface.triangles[surface.triangleOf(n.piece, n.face)];
  return n.bary[0] * surface.points[t[0]] + n.bary[1] * surface.points[t[1]] + n.bary[2] * surface.points[t[2]];
}

Vec3d fieldDirection(const SeamedSurface& surface, const std::vector<Vec3d>& normals, const FabricNodeSupport& n) {
  const auto& t = surface.triangles[surface.triangleOf(n.piece, n.face)];
  const Vec3d v = n.bary[0] * normals[t[0]] + n.bary[1] * normals[t[1]] + n.bary[2] * normals[t[2]];
  const double l = v.norm();
  return l > 1e-12 ? Vec3d(v / l) : Vec3d(0, 0, 0);
}

LiftResult liftNodes(const SeamedSurface& surface, const std::vector<Vec3d>& normals,
                     const std::vector<FabricNodeSupport>& nodes) {
  return liftNodes(surface, normals, nodes.data(), nodes.size());
}

LiftResult liftNodes(const SeamedSurface& surface, const std::vector<Vec3d>& normals, const FabricNodeSupport* nodes,
                     size_t count) {
  LiftResult r;
  TRUESEAMS_ASSERT(normals.size() == surface.points.size(), "one normal per surface vertex");
  std::vector<Vec3d> out;
  out.reserve(count);
  for (size_t i = 0; i < count; ++i) {
    const FabricNodeSupport& n = nodes[i];
    auto fail = [&](const std::string& what) {
      r.status = Status::failure(ExitCode::BadInput,
                                 "lift: node " + std::to_string(i) + ": " + what);
      return r;
    };
    if (!validSupport(surface, n))
      return fail("support (piece " + std::to_string(n.piece) + ", face " +
                  std::to_string(n.face) + ") names no face of the garment");
    if (!std::isfinite(n.bary[0]) || !std::isfinite(n.bary[1]) || !std::isfinite(n.bary[2]) ||
        !std::isfinite(n.h))
      return fail("non-finite barycentric coordinates or height");
    Vec3d p = supportPoint(surface, n);
    if (n.h != 0) {
      const Vec3d N = fieldDirection(surface, normals, n);
      if (N.sqrnorm() == 0) return fail("interpolated normal vanishes");
      p += n.h * N;  // Eq. 8
    }
    out.push_back(p);
  }
  r.positions = std::move(out);
  return r;
}

TriangleHeights triangleHeightRanges(const SeamedSurface& surface, const std::vector<FabricNodeSupport>& nodes) {
  TriangleHeights r;
  r.below.assign(surface.triangles.size(), 0.0);
  r.above.assign(surface.triangles.size(), 0.0);
  for (const auto& n : nodes) {
    if (!validSupport(surface, n) || !std::isfinite(n.h)) continue;
    const int t = surface.triangleOf(n.piece, n.face);
    if (n.h < 0) r.below[t] = std::max(r.below[t], -n.h);
    else r.above[t] = std::max(r.above[t], n.h);
  }
  return r;
}

std::vector<double> triangleMaxHeights(const SeamedSurface& surface,
                                       const std::vector<FabricNodeSupport>& nodes) {
  const TriangleHeights r = triangleHeightRanges(surface, nodes);
  std::vector<double> h(r.below.size());
  for (size_t t = 0; t < h.size(); ++t) h[t] = std::max(r.below[t], r.above[t]);
  return h;
}

Vec2d supportPatternPosition(const SeamedSurface& surface, const FabricNodeSupport& n) {
  TRUESEAMS_ASSERT(validSupport(surface, n), "support names no face");
  const auto& c = surface.patternCorners[surface.triangleOf(n.piece, n.face)];
  return n.bary[0] * c[0] + n.bary[1] * c[1] + n.bary[2] * c[2];
}

}  // namespace lift
}  // namespace trueseams
