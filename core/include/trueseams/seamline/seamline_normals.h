#pragma once
// Seamline normal optimisation (§4.2, Eq. 3; Appendix A.1, Eq. 10). Eq. 2 offsets the
// seamline along its normals; where the averaged normals N̄ turn faster than the seamline
// advances, capture lines of neighbouring vertices cross within the capture distance and
// seamline space folds over itself (Fig. 8). Eq. 3 finds the normals closest to N̄ with
//     acos(N_v · N_w) <= θ_max = 0.5 · d_vw / μ_max
// for every pair of consecutive seamline vertices v, w at pattern distance d_vw (Eq. 10).
//
// The normals are 2D, so each is an angle φ: N = (cos φ, sin φ), and the constraint is
// |φ_w − φ_v| <= θ_max, linear in φ. Objective Σ ‖N_i − N̄_i‖² = Σ 2 − 2 cos(φ_i − φ̄_i).
// Solved per chunk with an augmented Lagrangian (Powell–Hestenes–Rockafellar) whose
// subproblems nlopt's L-BFGS minimises; gradients are sparse (a chain). A closed side
// (a whole loop) also constrains its last vertex against its first, with the winding
// of its normals (±2π) added: it is feasible only when Σ θ_max >= 2π, i.e. when the loop
// is at least 4π μ_max long. A shorter loop (a 400 mm neckline with a 40 mm capture) turns
// its normals faster, at up to NormalOptions::closedAngleFactor: A.1 keeps capture lines
// from crossing within μ_max at any factor below 1; the 0.5 is a margin against crammed
// fabric that a loop cannot keep, its normals having to turn as much as it does.
//
// Pinned normals (SeamlineSide::pinned) are kept as given: the fold stage pins a side's
// normal where it ends on an earlier seam, along that seam, and gives two chunks that meet
// their shared normal (§6.1, fold/sew.cpp); the optimisation turns the neighbours towards
// it within the bounds, each chunk on its own.
#include <string>
#include <vector>

#include "trueseams/seamline/seamline.h"
#include "trueseams/util/status.h"

namespace trueseams {
namespace seamline {

struct NormalOptions {
  double angleFactor = 0.5;   ///< the 0.5 of Eq. 10 (dimensionless, > 0)
  /// A closed side that angleFactor's budget cannot turn through its winding (a loop shorter
  /// than 2π μ_max / angleFactor) is solved with 1.2 times the factor that budget needs, at
  /// most this; one that needs this much or more is refused (dimensionless, < 1 keeps its
  /// capture lines from crossing within μ_max, A.1).
  double closedAngleFactor = 0.9;
  double tolerance = 1e-6;    ///< allowed violation of a constraint, radians (> 0)
  int maxIterations = 50;     ///< augmented Lagrangian outer iterations (>= 1)
  int maxInnerEvaluations = 4000;  ///< L-BFGS evaluations per outer iteration
};

struct NormalResult {
  Status status;             ///< BadInput for an infeasible closed side, NotConverged past tolerance
  int constraints = 0;       ///< consecutive pairs constrained
  int violatedByReference = 0;  ///< pairs the averaged normals N̄ violate
  double worstReferenceViolation = 0;  ///< max(0, angle − θ_max) of N̄, radians
  double worstViolation = 0;  ///< the same after optimisation, radians
  double maxDeviation = 0;    ///< largest angle between an optimised normal and its N̄, radians
  /// Eq. 10's factor the side was solved with: NormalOptions::angleFactor, or more for a
  /// closed side too short for it (NormalOptions::closedAngleFactor).
  double angleFactor = 0;
  int iterations = 0;         ///< outer iterations over all chunks
  int evaluations = 0;        ///< objective evaluations over all chunks
  /// Where the worst violation (or the infeasibility) is: vertex index on the side.
  int worstVertex = -1;
};

/// The averaged normals N̄ of `side` (§4.2): per vertex the normalised sum of the unit
/// normals of its incident segments (segment direction turned −90°, out of the piece on
/// the left); at an open chunk end, its one segment's normal.
std::vector<Vec2d> averagedNormals(const SeamlineSide& side);

/// Solves Eq. 3 for `side` with capture distance `captureDistance` (μ_max, mm, > 0;
/// infinite: every normal of a chunk equal) and writes side.normals. Starts from N̄. On
/// failure side.normals still holds the best normals found (never unset).
NormalResult optimizeSeamlineNormals(SeamlineSide& side, double captureDistance, const NormalOptions& options = {});

}  // namespace seamline
}  // namespace trueseams
