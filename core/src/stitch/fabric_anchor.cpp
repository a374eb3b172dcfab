#include "trueseams/stitch/fabric_anchor.h"

#include <cmath>

namespace trueseams {
namespace stitch {

FabricAnchor anchorOn(int mesh, int triangle, const Vec3d& a, const Vec3d& b, const Vec3d& c, const Vec3d& x,
                      bool leftHanded) {
  FabricAnchor out;
  out.mesh = mesh;
  out.triangle = triangle;
  Vec3d n = rightNormal(a, b, c);
  if (leftHanded) n = -n;
  out.offset = (x - a) | n;
  const Vec3d p = x - out.offset * n;
  // Barycentric coordinates of p in the triangle's plane (least squares in the plane).
  const Vec3d e0 = b - a, e1 = c - a, q = p - a;
  const double d00 = e0 | e0, d01 = e0 | e1, d11 = e1 | e1, d20 = q | e0, d21 = q | e1;
  const double den = d00 * d11 - d01 * d01;
  if (!(std::abs(den) > 0)) return out;  // degenerate: the centroid
  const double v = (d11 * d20 - d01 * d21) / den;
  const double w = (d00 * d21 - d01 * d20) / den;
  out.bary = Vec3d(1 - v - w, v, w);
  return out;
}

Vec3d evaluateAnchor(const FabricAnchor& anchor, const std::vector<FabricMesh>& fabric,
                     const std::vector<int>& nodeOffset, const std::vector<Vec3d>& positions) {
  const auto& t = fabric[anchor.mesh].triangles[anchor.triangle];
  const int o = nodeOffset[anchor.mesh];
  const Vec3d& a = positions[o + t[0]];
  const Vec3d& b = positions[o + t[1]];
  const Vec3d& c = positions[o + t[2]];
  return anchor.bary[0] * a + anchor.bary[1] * b + anchor.bary[2] * c + anchor.offset * rightNormal(a, b, c);
}

}  // namespace stitch
}  // namespace trueseams
