#pragma once
// World-space normal field optimisation (§7.1, Eq. 9; Appendix A.2).
//
// Offsetting fabric nodes along the naive averaged vertex normals can make offset layers
// cross where the surface bends faster than the offset height allows (a crease, a tight
// fold of radius below h). Eq. 9 finds the normal field closest to the averaged normals N̄
// whose rate of change inside each triangle is bounded:
//
//   min_N  Σ_i ‖N_i − N̄_i‖²   s.t.  acos(N_v·N_w) ≤ θ_max(t)  for every edge (v, w) of t,
//
// with θ_max(t) = c · d_t / h_max(t) (our completion of Eq. 11, in the spirit of Eq. 10):
// d_t the triangle's smallest vertex-to-opposite-edge distance in world space, h_max(t)
// the largest |h| of the fabric nodes it supports, c = NormalFieldOptions::angleFactor.
// The A.1 argument carries over: normals turning by less than d/h between points d apart
// keep offset segments of length h from crossing; c = 0.5 leaves the same margin as
// Eq. 10. An edge shared by two triangles keeps the smaller (most restrictive) bound.
// Triangles with h_max = 0 impose nothing; vertices touching no constrained triangle keep
// N̄ exactly.
//
// Where the drape folds back on itself (a flat-packed garment's side), facing sheets lie
// closer in world space than any rate bound along the surface accounts for; problems
// prepared with signed height ranges add the per-vertex facing-sheet bounds of
// lift/sheet_gaps.h to Eq. 9 (same solver, same region growth).
//
// Solver. nlopt's SLSQP is dense in the unknowns, and nlopt's own AUGLAG hands each
// constraint a dense gradient of all unknowns (O(constraints × unknowns) per evaluation),
// so neither scales to tens of thousands of normals. We run the augmented Lagrangian
// (Powell–Hestenes–Rockafellar, for inequalities) ourselves, with sparse constraint
// gradients, and minimise each subproblem with L-BFGS (util/lbfgs.h: nlopt's own spent 2.5x
// the objective's time in its vector algebra here; ours takes the sweatshirt's solve from
// 21.5 to 6.5 s). Unknowns
// are unconstrained 3-vectors x_i, N_i = x_i / ‖x_i‖ (no pole, no chart switching).
// Constraints are evaluated in the chord form ‖N_v − N_w‖ ≤ 2 sin(θ_max/2), which is the
// same set as the angle form and smooth where the normals agree.
//
// Only a region around the violated edges is solved: the objective is separable, so at the
// optimum a normal that no active constraint touches is exactly N̄; the region grows while
// violations remain at its border, so the result is the global one. The region's connected
// parts share no constraint and are solved apart, each to its own convergence (a garment's
// creases are many small parts and a few large ones), on several threads if allowed.
//
// Precompute / solve split: which edges are constrained and by which triangles depends
// only on topology and the heights (the 2D work), prepared once; d_t, N̄ and the solve
// depend on the 3D surface, redone per animation frame (optionally warm-started).
#include <array>
#include <limits>
#include <vector>

#include "trueseams/lift/sheet_gaps.h"
#include "trueseams/lift/surface.h"
#include "trueseams/util/progress.h"
#include "trueseams/util/status.h"

namespace trueseams {
namespace lift {

struct NormalFieldOptions {
  double angleFactor = 0.5;   ///< c in θ_max = c·d/h_max (dimensionless, > 0); Eq. 10 uses 0.5
  double tolerance = 1e-4;    ///< allowed constraint violation, radians (> 0)
  int maxIterations = 60;     ///< augmented Lagrangian outer iterations per part and growth (>= 1)
  /// A part that, after its one restart, goes this many outer iterations at the penalty cap
  /// without bettering its worst violation by a tenth is given up (>= 1; see
  /// NormalFieldResult::stalled).
  int stalledIterations = 6;
  /// L-BFGS function evaluations per outer iteration: an augmented Lagrangian subproblem
  /// needs no tight solve (on a creased shirt 100 gives the same worst violation and region
  /// as 2000, 4x faster).
  int maxInnerEvaluations = 100;
  /// L-BFGS stored correction pairs (>= 1). Each iteration costs O(history · unknowns),
  /// most of the solve: 5 instead of 10 gave the same objective (within 0.05 %) and the same
  /// intersection count on the creased shirt and the sweatshirt, in 0.7-0.8x the time.
  int lbfgsHistory = 5;
  /// Solve only around the violated edges: the region starts `regionRings` rings of
  /// constrained edges around them and doubles its growth while violations remain at its
  /// border (exact, see the solver notes). <= 0 optimises every unknown at once.
  /// 8: on a creased shirt (3,059 violated edges) 8 outer iterations instead of 66 at 3, half the
  /// time; regions still stay local where violations are few.
  int regionRings = 8;
  /// Facing-sheet constraints (lift/sheet_gaps.h) on problems prepared with height ranges:
  /// where the drape folds back on itself, offsets towards the other sheet stay within a
  /// share of the gap. Off: Eq. 9's edge bounds only.
  bool sheetGaps = true;
  SheetGapOptions sheetGap;
  /// Allowed facing-sheet violation, radians (> 0): an offset h·1e-3 past κg, far inside
  /// the (1 − 2κ)g the bounds leave; held to `tolerance`, the 5 mm shirt's field took 19 s
  /// instead of 11.
  double sheetGapTolerance = 1e-3;
  /// Threads for the region's connected parts, solved side by side: 0 = every core, 1 = one.
  /// The result does not depend on it (each part is solved alone, in the same way).
  int threads = 1;
  /// Stage "normal field": one unit per connected part solved, total 0 (not known in
  /// advance); called on the calling thread only.
  ProgressCallback onProgress;
};

struct NormalFieldResult {
  std::vector<Vec3d> normals;  ///< one unit normal per surface vertex
  Status status;               ///< NotConverged when worstViolation > tolerance (or the facing-sheet one > sheetGapTolerance) at the end
  int constraints = 0;         ///< constrained edges (one per edge, most restrictive bound)
  int activeConstraints = 0;   ///< constraints (edges and facing sheets) within tolerance of binding at the end
  int violatedByReference = 0; ///< edge constraints the reference normals N̄ violate
  double worstViolation = 0;   ///< max(0, max over edges of acos(N_v·N_w) − θ_max), radians
  double worstReferenceViolation = 0;  ///< the same for N̄, radians
  double worstSheetGapViolation = 0;   ///< max(0, max over facing-sheet bounds of asin(N·ŵ) − asin(bound)), radians
  /// Where the worst violation (of either kind, facing-sheet ones weighed as
  /// options.tolerance / options.sheetGapTolerance) lies at the end: a surface vertex, world
  /// units; NaN where nothing is violated.
  Vec3d worstAt{std::numeric_limits<double>::quiet_NaN()};
  int sheetGaps = 0;           ///< facing-sheet constraints (lift/sheet_gaps.h)
  int sheetGapsViolatedByReference = 0;  ///< of those, the ones N̄ violates
  int unknowns = 0;            ///< vertices of constrained triangles (candidates to move)
  int regionUnknowns = 0;      ///< of those, the ones in the solved region at the end
  int parts = 0;               ///< connected parts of the region solved (a part solved again after it grew counts again)
  int iterations = 0;          ///< augmented Lagrangian outer iterations, summed over the parts solved
  /// The region stopped growing because every part solved last stalled (options.stalledIterations)
  /// and the worst violation had not fallen by a tenth since the growth before: the bounds
  /// admit no field within tolerance there (status then says NotConverged, unless the last
  /// solve ended within tolerance after all).
  bool stalled = false;
  int evaluations = 0;         ///< objective + gradient evaluations, all L-BFGS runs
  double seconds = 0;          ///< wall time of the solve
  double cpuSeconds = 0;       ///< processor time of the solve (single-threaded)
};

/// The constraint structure of Eq. 9 for one surface and one set of heights.
struct NormalFieldProblem {
  int vertexCount = 0;
  std::vector<double> triangleHMax;       ///< per surface triangle, mm (>= 0)
  std::vector<int> variableVertex;        ///< surface vertex of each unknown
  std::vector<int> vertexVariable;        ///< unknown of each surface vertex, or -1
  std::vector<std::array<int, 2>> edges;  ///< constrained edges, as unknown indices
  /// Constraining triangles of edge e: edgeTriangles[edgeTriangleStart[e] ..
  /// edgeTriangleStart[e+1]).
  std::vector<int> edgeTriangleStart;
  std::vector<int> edgeTriangles;
  /// Per surface triangle, the deepest (below, −h) and highest (above, +h) node it
  /// supports, mm (>= 0); empty when prepared from |h| only (no facing-sheet constraints).
  std::vector<double> triangleBelow, triangleAbove;
};

/// Per surface triangle, the largest depth below and height above the surface of the
/// fabric nodes it supports (mm, >= 0; 0 where it supports none on that side).
struct TriangleHeights {
  std::vector<double> below, above;
};

/// Prepares Eq. 9 for `surface` with per-triangle maximum |h| `triangleHMax` (mm, one per
/// surface triangle, >= 0; 0 means the triangle supports no lifted node).
/// Precondition: triangleHMax.size() == surface.triangles.size(), all values finite, >= 0.
NormalFieldProblem prepareNormalField(const SeamedSurface& surface,
                                      const std::vector<double>& triangleHMax);

/// The same with signed height ranges (h_max = max(below, above) per triangle), which also
/// enables the facing-sheet constraints of lift/sheet_gaps.h.
/// Precondition: one finite value >= 0 per surface triangle in both vectors.
NormalFieldProblem prepareNormalField(const SeamedSurface& surface, const TriangleHeights& heights);

/// The per-edge bound θ_max (radians, in [0, π]) for the current world positions of
/// `surface`, one per problem edge.
std::vector<double> edgeAngleBounds(const NormalFieldProblem& problem, const SeamedSurface& surface,
                                    double angleFactor);

/// Solves Eq. 9 on the current world positions of `surface`. `reference` is N̄ (one unit
/// normal per surface vertex; empty: averagedVertexNormals(surface)); `initial` is an
/// optional warm start (e.g. the previous frame's result; empty: start from N̄).
/// Precondition: `problem` was prepared for a surface with the same topology.
NormalFieldResult solveNormalField(const NormalFieldProblem& problem, const SeamedSurface& surface,
                                   const NormalFieldOptions& options = {},
                                   const std::vector<Vec3d>& reference = {},
                                   const std::vector<Vec3d>& initial = {});

/// The facing-sheet constraints `problem` gets on the current world positions of `surface`
/// (empty for a problem prepared from |h| only).
std::vector<SheetGap> problemSheetGaps(const NormalFieldProblem& problem, const SeamedSurface& surface,
                                       const std::vector<Vec3d>& reference, const SheetGapOptions& options = {});

/// Per-edge constraint check of any normal field against `problem` on `surface`:
/// the worst violation acos(N_v·N_w) − θ_max (radians, may be negative when all hold).
double worstAngleViolation(const NormalFieldProblem& problem, const SeamedSurface& surface,
                           const std::vector<Vec3d>& normals, double angleFactor);

}  // namespace lift
}  // namespace trueseams
