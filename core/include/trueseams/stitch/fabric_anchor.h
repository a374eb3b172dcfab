#pragma once
// A point attached to the fabric (§8: "stitching nodes are generated as new fabric nodes"):
// a triangle of a fabric mesh, barycentric coordinates in it and an offset along the
// triangle's right-side normal. The fabric's triangles carry it wherever later operations
// fold them and wherever the lift (§7, Eq. 8) puts them, so a stitch sewn early follows the
// seams sewn after it (the neck of Fig. 1) with no bookkeeping of its own; its world point
// is evaluated from the lifted fabric. Barycentric coordinates may leave [0, 1] a little
// (a thread wrapping a raw edge lies just past the fabric's last triangle).
#include <vector>

#include "trueseams/fabric/fabric_mesh.h"
#include "trueseams/garment/mesh.h"

namespace trueseams {
namespace stitch {

struct FabricAnchor {
  int mesh = -1;      ///< fabric mesh (= garment piece) index
  int triangle = -1;  ///< index into that mesh's triangles
  Vec3d bary{1.0 / 3, 1.0 / 3, 1.0 / 3};  ///< weights of the triangle's corners (sum 1)
  double offset = 0;  ///< mm along the unit right-side normal (counter-clockwise in pattern space)
};

/// The unit right-side normal of triangle (a, b, c) whose corners are listed counter-clockwise
/// in pattern space, in a frame of the same handedness as the pattern's (x, y, z).
inline Vec3d rightNormal(const Vec3d& a, const Vec3d& b, const Vec3d& c) {
  Vec3d n = (b - a) % (c - a);
  const double l = n.norm();
  return l > 0 ? n / l : Vec3d(0, 0, 0);
}

/// The anchor of point `x` on triangle (a, b, c) (corners as in rightNormal, same frame as
/// x): the barycentric coordinates of x's projection on the triangle's plane and x's signed
/// distance from it. `leftHanded`: the frame is mirrored relative to the pattern's (the
/// seamline frame (σ, μ, h) is), so the right-side normal is the opposite of rightNormal.
FabricAnchor anchorOn(int mesh, int triangle, const Vec3d& a, const Vec3d& b, const Vec3d& c, const Vec3d& x,
                      bool leftHanded);

/// The point of `anchor` where the fabric's nodes are `positions` (indexed as the meshes'
/// nodes, each mesh's from `nodeOffset[mesh]`), in the positions' frame (world, mm).
Vec3d evaluateAnchor(const FabricAnchor& anchor, const std::vector<FabricMesh>& fabric,
                     const std::vector<int>& nodeOffset, const std::vector<Vec3d>& positions);

}  // namespace stitch
}  // namespace trueseams
