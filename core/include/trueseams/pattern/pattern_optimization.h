#pragma once
// Pattern-space optimisation (§6.2, Eq. 7). Where a later operation's capture region
// reaches across an earlier seam, that seam's two sides must be congruent in pattern space
// there: otherwise the later seamline space is discontinuous across it (Fig. 12), because
// the alignment deformation a seamster (or the drape simulator) applies to an asymmetric
// seam exists only in 3D. So, before any seam is sewn:
//  - flag every segment of a seam within the capture distance of a later operation's
//    segments (on the same piece), and its coupled segment on the other side;
//  - move the pattern vertices near the flagged segments so that coupled flagged segments
//    have equal lengths (f_i = 0, I_norm) and contiguous flagged segments turn by the same
//    angle on both sides (g_j = 0, I_angle), minimising E_shape: the change of edge lengths
//    and triangle areas from the input pattern.
// The result is a working copy of the pattern positions; the garment given is not changed.
//
// Solver: Gauss-Newton sequential quadratic programming on Eigen's sparse LDLᵀ. E_shape is
// a sum of squares with small residuals, so its Gauss-Newton Hessian is nearly exact and a
// few steps reach the constraints to rounding. A first-order method (our L-BFGS on an
// augmented Lagrangian) took 11,239 evaluations and 3.8 s on the 3,923 free vertices of
// the asymmetric fixture: the band is an elastic sheet whose conditioning grows with its
// width in edges.
#include <array>
#include <string>
#include <vector>

#include "trueseams/garment/garment.h"
#include "trueseams/seamline/seamline.h"
#include "trueseams/util/status.h"

namespace trueseams {
namespace pattern {

struct PatternOptions {
  /// Vertices within this many capture distances (of the later operation that flagged the
  /// segment) of a flagged segment may move; the rest of the pattern is held (> 0). The
  /// alignment deformation spreads over this band.
  double freeRadius = 4.0;
  /// A coupled pair counts as equal when |‖s‖ − ‖s̃‖| is at most this fraction of their mean
  /// input length (> 0).
  double lengthTolerance = 1e-4;
  /// Contiguous segments turn by the same angle within this many radians (> 0).
  double angleTolerance = 1e-4;
  int maxIterations = 30;  ///< Gauss-Newton steps (>= 1)
};

/// One operation's seamline as the flagging sees it: the sides' segments on the pattern,
/// and how far the operation's capture reaches from them (mm, per side, > 0).
struct OperationSeamline {
  seamline::Seamline seamline;
  std::array<double, 2> capture{{0.0, 0.0}};
  /// A seam whose coupled segments may be constrained (two sides of matching segment
  /// counts on mesh vertices). Edge finishes and folds only flag.
  bool constrainable = false;
};

struct PatternResult {
  /// ok; NotConverged (with the worst residual) when a constraint is still off after
  /// maxIterations, or when the solution would fold a triangle over: then `pattern` is
  /// the input's.
  Status status;
  /// The working copy: per piece, per mesh vertex, the pattern position (mm). Pieces no
  /// constraint reaches are copied unchanged.
  std::vector<std::vector<Vec2d>> pattern;
  bool changed = false;          ///< some vertex of `pattern` differs from the input
  int flaggedPairs = 0;          ///< |I_norm|: coupled segment pairs made equal in length
  int angleConstraints = 0;      ///< |I_angle|: contiguous flagged pairs on both sides
  int freeVertices = 0;          ///< pattern vertices the solve could move
  double lengthMismatchBefore = 0;  ///< largest |‖s‖ − ‖s̃‖| / mean over I_norm, input pattern
  double lengthMismatchAfter = 0;   ///< the same on `pattern`
  double angleMismatchBefore = 0;   ///< largest |g_j|, radians, input pattern
  double angleMismatchAfter = 0;    ///< the same on `pattern`
  double maxDeformation = 0;     ///< largest vertex displacement, mm
  double meanDeformation = 0;    ///< mean displacement over the free vertices, mm
  double energy = 0;             ///< E_shape of `pattern` (dimensionless: squared strains)
  int iterations = 0;            ///< Gauss-Newton steps taken
};

/// Which segments of `operations[i]` must be symmetric: per operation, per side, per
/// segment, true when it lies within a later operation's capture distance of that
/// operation's segments on the same piece, or its coupled segment does (§6.2, first step).
/// Only constrainable operations get flags; the others' vectors are all false.
std::vector<std::array<std::vector<bool>, 2>> flagSegments(const std::vector<OperationSeamline>& operations);

/// Eq. 7 on `garment`'s pattern for the seams of `operations` (construction order; their
/// seamlines built on `garment`, seamline/build_seamline.h). Preconditions: every seamline
/// vertex with vertexMesh >= 0 indexes a vertex of garment.pieces[vertexPiece]; options as
/// documented. `garment` is not modified.
PatternResult optimizePattern(const Garment& garment, const std::vector<OperationSeamline>& operations,
                              const PatternOptions& options = {});

}  // namespace pattern
}  // namespace trueseams
