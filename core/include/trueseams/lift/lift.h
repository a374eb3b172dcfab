#pragma once
// Lifting fabric nodes to world space (§7, Eq. 8): p3d = p_surf + h·N(p_surf).
#include <array>
#include <vector>

#include "trueseams/lift/normal_field.h"
#include "trueseams/lift/surface.h"
#include "trueseams/util/status.h"

namespace trueseams {
namespace lift {

/// Where a fabric node sits (§3.3): a face of a piece, barycentric coordinates in that
/// face's pattern-space triangle, and a height along the surface normal (mm; > 0 towards
/// the garment's outside / the fabric's right side). Barycentric coordinates follow the
/// face's corner order (SeamedSurface: OpenMesh's fv_range order) and sum to 1; they may
/// be slightly negative for allowance nodes supported by the nearest boundary triangle
/// (the lift then extrapolates that triangle linearly).
/// Defined here until the fabric meshing stage (fabric/) provides its own node type;
/// that stage fills these in.
struct FabricNodeSupport {
  int piece = -1;                    ///< index into Garment::pieces
  int face = -1;                     ///< face index in that piece's mesh
  std::array<double, 3> bary{{1.0 / 3, 1.0 / 3, 1.0 / 3}};  ///< barycentric coordinates
  double h = 0;                      ///< height along the normal, mm
};

struct LiftResult {
  std::vector<Vec3d> positions;  ///< world-space position per node, mm (empty on failure)
  Status status;                 ///< BadInput naming the first bad node
};

/// The point of `surface` under support `n` (Eq. 8's p_surf): the barycentric combination
/// of its triangle's world corners. Precondition: `n` names a face of the surface.
Vec3d supportPoint(const SeamedSurface& surface, const FabricNodeSupport& n);

/// Eq. 8's N at support `n`: the barycentric combination of `normals` (one per surface
/// vertex) at its triangle's corners, normalised; (0, 0, 0) where it vanishes.
/// Precondition: `n` names a face of the surface.
Vec3d fieldDirection(const SeamedSurface& surface, const std::vector<Vec3d>& normals, const FabricNodeSupport& n);

/// Lifts `nodes` onto `surface` (Eq. 8): p_surf is the barycentric combination of the
/// triangle's world corners; N is the barycentric combination of `normals` at them,
/// normalised. A node with h == 0 lands exactly on p_surf (no normal is evaluated).
/// `normals`: one per surface vertex (e.g. NormalFieldResult::normals).
/// Fails (BadInput, positions empty) on a support naming no existing piece/face, or with
/// non-finite coordinates, or where the interpolated normal vanishes.
LiftResult liftNodes(const SeamedSurface& surface, const std::vector<Vec3d>& normals,
                     const std::vector<FabricNodeSupport>& nodes);

/// The same for the `count` nodes from `nodes` on (a piece's range of a garment's nodes,
/// without copying it out); a failure names the node by its place in that range.
LiftResult liftNodes(const SeamedSurface& surface, const std::vector<Vec3d>& normals, const FabricNodeSupport* nodes,
                     size_t count);

/// h_max per surface triangle for prepareNormalField (Appendix A.2): the largest |h| of the
/// nodes each triangle supports, 0 for a triangle supporting none. Nodes naming no
/// existing face are ignored (liftNodes reports them).
std::vector<double> triangleMaxHeights(const SeamedSurface& surface,
                                       const std::vector<FabricNodeSupport>& nodes);

/// Signed height ranges per surface triangle for prepareNormalField (and its facing-sheet
/// constraints): the deepest node below and the highest above the surface each triangle
/// supports, mm. Nodes naming no existing face are ignored.
TriangleHeights triangleHeightRanges(const SeamedSurface& surface, const std::vector<FabricNodeSupport>& nodes);

/// Pattern-space position of a node's support (the barycentric combination of the face's
/// pattern corners), mm. Precondition: the support names an existing face.
Vec2d supportPatternPosition(const SeamedSurface& surface, const FabricNodeSupport& node);

}  // namespace lift
}  // namespace trueseams
