#pragma once
// From a resolved construction plan (plan/resolve.h) to the plain allowance inputs of
// allowance.h and the seam bands of fabric/fabric_mesh.h, piece by piece.
#include <array>
#include <string>
#include <vector>

#include "trueseams/allowance/allowance.h"
#include "trueseams/fabric/fabric_mesh.h"
#include "trueseams/garment/garment.h"
#include "trueseams/plan/catalog.h"
#include "trueseams/plan/resolve.h"
#include "trueseams/util/status.h"

namespace trueseams {

/// Band widths of one operation, per side (side 0 for edge finishes and folds), mm; a
/// negative value means "use the default" (see AllowancePlanOptions). The folding stage
/// knows them from the seam type's profile (fold/capture_widths.h).
struct OperationCapture {
  std::array<double, 2> inside{{-1.0, -1.0}};   ///< μ_int: band width into the piece
  std::array<double, 2> outside{{-1.0, -1.0}};  ///< μ_ext: band width beyond the seam line
};

struct AllowancePlanOptions {
  double freeEdgeWidth = 0.0;  ///< mm, >= 0: allowance of edges no operation names (0 = cut on the line)
  /// mm: band width into the piece (μ_int, §4.3) for every operation that `capture` does not
  /// give; < 0 (default) = the side's own allowance width (at least `minCapture`).
  double captureInside = -1.0;
  double minCapture = 5.0;   ///< mm, lower bound of every band width into the piece
  double foldCapture = 10.0; ///< mm, default band half-width on each side of a piece fold line
  /// Per resolved operation (empty, or one per operation): band widths from the seam
  /// type's profile, overriding the defaults above where >= 0.
  std::vector<OperationCapture> capture;
};

/// The allowance input and fine bands of one piece.
struct PieceCutPlan {
  PieceAllowanceInput allowance;
  std::vector<SeamBand> bands;  ///< SeamBand::operation = index into ResolvedPlan::operations
};

struct AllowancePlan {
  std::vector<PieceCutPlan> pieces;  ///< one per Garment::pieces
  Status status;                     ///< BadInput with the operation's JSON path on failure
};

/// Seam sides get the operation's allowance (side A: allowance[0], side B: allowance[1]),
/// edge finishes allowance[0]. Allowances fold back onto the seam line (mirrored corners)
/// for superimposed seams (class 1: pressed open or to one side) and edge finishes (class
/// 6: hems); lapped, bound and flat seams do not. A fold with cut_on_fold becomes the
/// piece's cut-on-fold line (the straight boundary run between the boundary vertices
/// nearest its two end points); every fold also gets a band along its line.
AllowancePlan allowanceSpecsFromPlan(const Garment& garment, const ResolvedPlan& plan,
                                     const AllowancePlanOptions& options = {},
                                     const Catalog& catalog = defaultCatalog());

}  // namespace trueseams
