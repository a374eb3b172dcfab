#pragma once
// Whether two triangles of one mesh cross: the decision procedure of CGAL's
// Polygon_mesh_processing::self_intersections, shared by trueseams-validate's check and
// by the lift's layer separation (lift/layer_separation.h), so that what one repairs is
// what the other counts.
#include <array>

#include "trueseams/garment/mesh.h"

namespace trueseams {
namespace geometry {

/// Whether triangles `ta` and `tb` (corner indices into one mesh, corners `a` and `b` in
/// the same order, world units) intersect anywhere but at the corners they share:
/// - no shared corner: the closed triangles meet (exact predicates, CGAL Epick);
/// - one shared corner: an edge opposite it pierces the other triangle;
/// - two (a shared edge): the two lie in one plane, folded onto each other;
/// - three (the same triangle twice): always.
/// Precondition: neither triangle is degenerate (three collinear corners); a degenerate
/// one gives an unspecified answer, never an exception.
bool trianglesCross(const std::array<int, 3>& ta, const std::array<Vec3d, 3>& a, const std::array<int, 3>& tb,
                    const std::array<Vec3d, 3>& b);

}  // namespace geometry
}  // namespace trueseams
