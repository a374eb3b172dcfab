#pragma once
// Crossing layers after the lift, re-lifted along one direction where the normal field
// cannot keep them apart.
//
// Eq. 8 offsets a node by h along the normal field. Where the drape's faces around a
// vertex turn through nearly a half sphere (the seam junctions of a garment packed flat:
// an armpit, a shoulder point, a collar's ends), no direction is far from all of them:
// at a flat-packed shirt's armpit the best one (the direction that maximises the smallest
// dot product with the incident faces) is still 77° from one of them, and Eq. 9 only
// bounds how fast the field turns (Appendix A.2 assumes it stays near the faces' normal).
// An offset along it mostly slides a layer within the surface, and where the field
// turns, the turn of a fold lands on itself. The folds are clean there: lifted flat, at
// (pattern position, h), these garments have no crossing.
//
// This is not in the paper. After the lift, the fabric triangles supported where the
// field leans far from the drape's faces are tested for crossings (the test
// trueseams-validate counts, geometry/triangle_crossing.h). Around each place that has
// some, the nodes are lifted again along one direction, blended back into the field over
// a few rings of neighbours: along one direction the layers shear, and cannot fold onto
// each other. Where the drape turns more sharply than the stack is thick (the inside of a
// flat pack's shoulder point), no direction has room for the stack, and it is squeezed
// there (h scaled, LayerSeparationOptions::squeeze). A place is changed only if that
// leaves it fewer crossings.
#include <utility>
#include <vector>

#include "trueseams/fabric/fabric_mesh.h"
#include "trueseams/lift/lift.h"
#include "trueseams/lift/surface.h"

namespace trueseams {
namespace lift {

struct LayerSeparationOptions {
  /// A surface triangle is looked at when one of its corner normals leans from its face
  /// normal by more than this angle (radians; default 30°), with the triangles around it.
  /// At 60° some folds of the flat-packed shirts near a shoulder point or an armhole went
  /// unseen: the 15 mm shirt kept 1 pair, the sweatshirt meshed at 20 mm 9, at 45 mm 6
  /// (measured at 29°: 3-4x as many triangles tested, the separation taking 0.4-2.6 s).
  double leaning = 0.5235987755982988;
  /// Widths tried for the blend back into the field around a place, in fabric rings
  /// (neighbour steps; at 1 mm resolution about mm).
  std::vector<int> blendRings{2, 4, 8, 16, 32};
  /// Rounds of detection and re-lifting at most.
  int rounds = 4;
  /// Where no direction alone separates a place's layers, the share of the stack's height
  /// (Eq. 8's h) the last trials keep over the place (in (0, 1]), blended back to all of
  /// it over the rings around: the inside of a turn of the drape sharper than the stack is
  /// thick has no room for it.
  double squeeze = 0.5;
  /// Threads for a place's trial blends (0 = every core); the result does not depend on it.
  int threads = 1;
};

/// How a node is lifted after the separation: Eq. 8 with squeeze·h along
/// normalise((1 − weight)·N + weight·direction), N the field at its support.
struct LayerBlend {
  int node = -1;                  ///< node index (into the positions given)
  double weight = 0;              ///< 1 over a place and its first ring, down to 0 at the blend's edge
  Vec3d direction{0, 0, 0};       ///< the place's one direction, unit
  double squeeze = 1;             ///< share of h kept: 1 − weight·(1 − the place's squeeze)
};

struct LayerSeparationResult {
  int tested = 0;          ///< fabric triangles looked at
  int found = 0;           ///< crossing pairs among the leaning ones after the lift
  int left = 0;            ///< crossing pairs left among the tested ones after the last kept round
  int rounds = 0;          ///< rounds kept
  double largestMove = 0;  ///< the largest move of a node from where the field lifted it, mm
  /// The nodes moved and by how much (world mm), in increasing node order.
  std::vector<std::pair<int, Vec3d>> moved;
  /// Every node a kept re-lift reached, h 0 ones too (they do not move, what rides on them
  /// does: thread points), in increasing node order.
  std::vector<LayerBlend> blends;
};

/// Re-lifts the nodes around the crossing layers of the lifted fabric (see above).
/// `positions`: the lifted node positions (liftNodes over `nodes`; piece p's node i at
/// nodeOffset[p] + i), moved in place; `normals`: the field the lift used, one per surface
/// vertex. Only nodes with h != 0 move, so the drape itself stays where it is. A place is
/// re-lifted only if that leaves it fewer crossings, a round kept only if it leaves fewer
/// in all; crossings it cannot reduce stay, counted in `left`. Deterministic: the same
/// input gives the same moves, whatever the thread count.
LayerSeparationResult separateLayers(const SeamedSurface& surface, const std::vector<Vec3d>& normals,
                                     const std::vector<FabricNodeSupport>& nodes,
                                     const std::vector<FabricMesh>& fabric, const std::vector<int>& nodeOffset,
                                     std::vector<Vec3d>& positions, const LayerSeparationOptions& options = {});

}  // namespace lift
}  // namespace trueseams
