#pragma once
// Facing sheets: where the drape folds back on itself (a flat-packed garment's side and
// underarm, a tight fold), two sheets of the surface lie a fraction of a millimetre apart
// in world space while the surface between them runs millimetres round the fold.
//
// Appendix A.1 bounds how fast normals may turn along the surface (θ_max = c·d/h, Eq. 9
// with our Eq. 11), which keeps offsets of neighbouring points from crossing. It says
// nothing about two points on facing sheets: their offsets h·N move towards each other
// whenever the normals tilt towards the other sheet, and near the fold the world gap g
// between the sheets shrinks to zero faster than any rate bound along the surface can
// follow (measured on the flat-packed shirt's right underarm: sheets 0.11 mm apart at
// 0.3 mm from the seam, allowances at h = −0.4 to −0.6 mm, offsets tilted 0.1 mm towards
// each other: 64 intersecting triangle pairs).
//
// Our completion: per vertex v and per facing sheet (the nearest point q of a triangle
// facing v within reach, on v's inner side for nodes below the surface, on its outer side
// for nodes above), the normal's component towards q is bounded so that v's offset covers
// at most the fraction κ of the gap g = |q − X_v|:
//
//   h_below(v) · (N_v · ŵ) ≤ κ g   with ŵ = (X_v − q)/g  (the sheet lies below v), and
//   h_above(v) · (N_v · ŵ) ≤ κ g   with ŵ = (q − X_v)/g  (the sheet lies above v),
//
// and the same with ŵ = N̄_v (the layer's depth under, or height over, its own sheet:
// where the sheets open as a wedge the two directions differ). h_below / h_above are the
// deepest / highest node the triangles round v carry. With κ < 1/2 two facing offsets
// together never close the gap; at κ = 1/2 they meet on the midplane (touching layers),
// hence 0.4. The bounds are satisfiable (N tangent to both sheets: the layer slides into
// the fold instead of through the other sheet) and only kept where they can bind
// (κ g < h). Measured on the flat-packed shirt (intersecting triangle pairs at its
// underarms): 69 without these bounds; at κ = 0.5, 69 with the first direction alone and
// 17 with both; at κ = 0.4, 11.
#include <array>
#include <vector>

#include "trueseams/lift/surface.h"

namespace trueseams {
namespace lift {

/// One facing-sheet constraint on a surface vertex's normal: N_vertex · direction ≤ bound.
struct SheetGap {
  int vertex = -1;            ///< surface vertex
  Vec3d direction{0, 0, 0};   ///< unit vector: ±(q − X_v)/g or N̄_v (see above)
  double bound = 0;           ///< κ g / h, in [0, 1)
  double gap = 0;             ///< g, world distance to the facing sheet, mm
};

struct SheetGapOptions {
  double fraction = 0.4;      ///< κ: share of the gap one side's offset may take (0, 1]
  /// A triangle faces v when its unit normal n_t has n_t · N̄_v below this (opposite
  /// orientations: a sheet folded back, not v's own sheet curving away).
  double facingDot = -0.5;
};

/// The facing-sheet constraints of the surface as it is now. `reference`: N̄, one unit
/// normal per surface vertex (decides which triangles face a vertex and which side is
/// "below"). `below` / `above`: per surface triangle, the largest depth below / height
/// above the surface of the nodes it supports, mm (>= 0; see triangleHeightRanges).
/// Only vertices with a positive range are constrained; each gets at most one constraint
/// per side (the nearest facing sheet), in the two directions above. Result sorted by
/// vertex.
/// Preconditions: reference.size() == surface.points.size(); below and above have one
/// finite value >= 0 per surface triangle.
std::vector<SheetGap> facingSheetGaps(const SeamedSurface& surface, const std::vector<Vec3d>& reference,
                                      const std::vector<double>& below, const std::vector<double>& above,
                                      const SheetGapOptions& options = {});

/// Closest point to `p` on triangle (a, b, c) (Ericson, Real-Time Collision Detection §5.1.5).
Vec3d closestPointOnTriangle(const Vec3d& p, const Vec3d& a, const Vec3d& b, const Vec3d& c);

}  // namespace lift
}  // namespace trueseams
