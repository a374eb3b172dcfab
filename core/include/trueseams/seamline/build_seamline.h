#pragma once
// The seamline of one construction operation (§3.1, §4.1): a seam's two sides, an edge
// finish's one side, or a piece fold's fold line, as SeamlineSides over the garment's
// pattern (normals still unset: seamline_normals.h).
#include <array>

#include "trueseams/garment/garment.h"
#include "trueseams/plan/resolve.h"
#include "trueseams/seamline/seamline.h"
#include "trueseams/util/status.h"

namespace trueseams {
namespace seamline {

struct SeamlineBuildResult {
  Seamline seamline;
  Status status;  ///< BadInput naming the operation's JSON path for malformed sides
};

/// The seamline of `op` on `garment`. Seams: side A and B from their chunks in order (a
/// resolved seam's sides have matching segments, seam/correspondence.h); edge finishes:
/// side A. Piece folds: side A is the fold line, one segment run on by `foldReach` mm past
/// both ends (enough to cross the whole cut piece); the part of the piece on the line's
/// left stays, the part on its right folds over (for a cut-on-fold piece the line is
/// turned so that the piece is on its left and its mirrored half folds). `extend`, per
/// side, is how far the capture continues past the open ends of a seam or hem side.
SeamlineBuildResult buildSeamline(const Garment& garment, const ResolvedOperation& op, double foldReach,
                                  const std::array<double, 2>& extend);

}  // namespace seamline
}  // namespace trueseams
