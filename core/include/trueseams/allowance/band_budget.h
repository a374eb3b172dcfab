#pragma once
// What makes a job's seam bands large (issue 7): the estimate of their fabric nodes at the
// plan's resolution, and what is to blame when it is over the node budget — an operation
// whose allowance (or capture width) makes its bands unusually wide, or the resolution.
#include <string>

#include "trueseams/allowance/allowance_plan.h"
#include "trueseams/plan/resolve.h"

namespace trueseams {

/// Width of the bands of a usual seam: the plan format's default 10 mm allowance, captured
/// 10 mm into the allowance and 10 mm into the piece, mm.
constexpr double kUsualBandWidth = 20.0;

struct BandBudget {
  /// Estimated fabric nodes in all seam bands: 2 A / (√3 r²) (an equilateral mesh of edge
  /// r), A = Σ band length × (capture inside + capture outside). The same figure as
  /// estimateBandNodes (pipeline/apply.h).
  double nodes = 0;
  double bandArea = 0;    ///< A, mm²
  double bandLength = 0;  ///< Σ band length, mm
  /// JSON path of the cause: "<operation>/allowance" for a seam or hem whose bands are
  /// wider than kUsualBandWidth because of its allowance, "<operation>" for one whose
  /// capture (or fold band) is wide, "/resolution" when no single operation explains the
  /// total. Default seams share the path "/defaults/seam" and count as one operation.
  std::string where;
  /// One line, without the path: the estimate against the budget and its cause, e.g. "an
  /// allowance of 100000 mm makes the bands of 2 seams 2e+05 mm wide: about 139 M fabric
  /// nodes at resolution 1 mm, over the budget of 8 M; ...".
  std::string message;
  bool overBudget = false;  ///< nodes > maxNodes (and maxNodes > 0)
};

/// Estimates the seam-band nodes of `cut` (bands of allowanceSpecsFromPlan on `plan`) at
/// `resolution` (mm, > 0) and names what makes them large. Over `maxNodes` (> 0; <= 0: no
/// budget), the cause is the operation (operations sharing a JSON path count as one) whose
/// bands, narrowed to kUsualBandWidth, would save the most nodes, when that brings the total
/// under the budget; otherwise the resolution. Within budget, `where` names the operation
/// holding the most nodes. Band operation indices outside `plan` are skipped.
BandBudget estimateBandBudget(const AllowancePlan& cut, const ResolvedPlan& plan, double resolution,
                              double maxNodes);

}  // namespace trueseams
