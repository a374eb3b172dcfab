#pragma once
// Ties a plan's chunk references (plan/plan.h) to a loaded garment: every side becomes a
// list of BoundaryRanges, detected seams the plan does not list get the plan's default
// seam, and sides that cannot be sewn are rejected with the plan's JSON path.
#include <array>
#include <map>
#include <string>
#include <vector>

#include "trueseams/garment/garment.h"
#include "trueseams/plan/plan.h"
#include "trueseams/util/status.h"

namespace trueseams {

/// One operation of the plan with its sides tied to the garment.
struct ResolvedOperation {
  Operation op;                                   ///< the plan's operation (or the default seam)
  std::vector<std::vector<BoundaryRange>> sides;  ///< same shape as op.sides
  int detectedSeam = -1;  ///< index into Garment::seams when the op came from the default seam
  /// Every detected seam a default operation sews: one, or a cyclic chain's (in order).
  std::vector<int> detectedSeams;
  bool fromDefault = false;
  int foldPiece = -1;     ///< piece index for folds
};

struct ResolveOptions {
  /// Largest distance (mm) from a chunk's `from`/`to` point to the piece boundary before
  /// the point is rejected as not on the boundary. 0: 2% of the piece's pattern diagonal.
  double snapTolerance = 0;
  /// Largest gap (fraction of the side's 3D length) between the 3D end points of two
  /// sides of a seam before they are rejected as not sewn together.
  double endGapFraction = 0.05;
  /// Default seams that close a loop round pieces already joined to each other (an armhole,
  /// a bag's base) are sewn as one cyclic multi-chunk seam (garment/cyclic_seams.h), after
  /// the single seams; false: every detected seam on its own, in detection order.
  bool groupCyclicSeams = true;
};

struct ResolvedPlan {
  /// Construction order: default seams first (the garment's basic assembly: single seams in
  /// detection order, then the cyclic seams that close loops round what they joined), then
  /// the plan's operations as listed.
  std::vector<ResolvedOperation> operations;
  std::vector<int> uncoveredSeams;    ///< detected seams neither listed nor defaulted
  std::vector<std::string> warnings;  ///< one line each
  Status status;
};

/// GarmentCode stitches mapped onto the garment (io/garmentcode.h): stitch k's two sides.
using PatternStitchRanges = std::vector<std::array<BoundaryRange, 2>>;

/// GarmentCode panel edges mapped onto the garment: per panel name, per edge of the panel
/// (as its "edges" list it), the boundary range it covers, running the loop's way (piece on
/// the left); piece = -1 where the edge was not found on the piece. Panels that matched no
/// piece are absent.
using PatternPanelEdges = std::map<std::string, std::vector<BoundaryRange>>;

/// Resolves every chunk of `plan` against `garment`. Fails (BadInput, "plan: /json/path:
/// ...") on missing pieces, points off the boundary, a Between pair with no shared
/// boundary, stitch indices out of range, sides whose chunks overlap each other or the
/// other side, sides that do not meet in 3D, a boundary edge sewn by two operations (the
/// message names both), and a fabric too thick for every seam that sews it to turn: a 180°
/// turn of one layer of thickness T takes at least π T / 2 of allowance, so a fabric sewn
/// by seams that turn their allowance (ISO classes 1, 2, 3, 6) is refused when its widest
/// such allowance is narrower. Listed seams and hems both keep the default seam off their
/// edges. Precondition: detectSeams(garment) ran.
/// `panelEdges` resolves {"panel", "edge"} chunks (null: such a chunk is refused, naming
/// the missing /garment/pattern).
ResolvedPlan resolvePlan(const Plan& plan, const Garment& garment,
                         const PatternStitchRanges* patternStitches = nullptr,
                         const ResolveOptions& options = {}, const PatternPanelEdges* panelEdges = nullptr);

/// Every boundary edge (piece, loop, position) a range covers, for overlap tests.
struct BoundaryEdgeKey {
  int piece, loop, pos;
  bool operator<(const BoundaryEdgeKey& o) const {
    return piece != o.piece ? piece < o.piece : loop != o.loop ? loop < o.loop : pos < o.pos;
  }
};
std::vector<BoundaryEdgeKey> rangeEdges(const Garment& garment, const BoundaryRange& range);

}  // namespace trueseams
