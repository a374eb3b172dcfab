#pragma once
// Ironing rest angles (§7.2): seams are ironed right after sewing, so the folds they make
// are plastic, while the drape's bending is elastic. A simulator that bends the seamed
// fabric should rest each edge at the angle the seams folded into it, not flat and not at
// the drape's angle. Since TrueSeams folds in pattern space before lifting, the two are
// apart by construction: the rest angle of an edge is its dihedral angle in the folded,
// lifted fabric minus its dihedral angle in the same fabric lifted unfolded (every node at
// its cut position, height 0) onto the same drape.
#include <array>
#include <vector>

#include "trueseams/garment/mesh.h"

namespace trueseams {
namespace lift {

/// One interior fabric edge and its rest angle.
struct RestAngle {
  int a = -1, b = -1;  ///< node indices (into the positions given), a < b
  double angle = 0;    ///< radians, in (−2π, 2π): > 0 when the faces turn towards their normals
};

/// Signed dihedral angle at edge (a, b) between triangles (a, b, c) and (b, a, d), both
/// counter-clockwise: 0 when flat, > 0 when they fold towards their normals, in (−π, π].
double signedDihedral(const Vec3d& a, const Vec3d& b, const Vec3d& c, const Vec3d& d);

/// Rest angles of every interior edge of the triangle mesh `triangles` (node indices,
/// counter-clockwise, consistently oriented) whose folded dihedral (over `folded`) differs
/// from the unfolded one (over `unfolded`) by more than `threshold` radians; both position
/// sets index the same nodes. Edges shared by more than two triangles are skipped.
std::vector<RestAngle> ironingRestAngles(const std::vector<std::array<int, 3>>& triangles,
                                         const std::vector<Vec3d>& folded, const std::vector<Vec3d>& unfolded,
                                         double threshold = 1e-4);

/// The same over raw arrays: `folded` and `unfolded` each hold `nodes` positions, and the
/// triangles' indices are into them (a piece's range of a garment's nodes, say, without
/// copying it out).
std::vector<RestAngle> ironingRestAngles(const std::vector<std::array<int, 3>>& triangles, const Vec3d* folded,
                                         const Vec3d* unfolded, size_t nodes, double threshold = 1e-4);

}  // namespace lift
}  // namespace trueseams
