#include "trueseams/fold/capture_widths.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "trueseams/fold/profile.h"
#include "trueseams/util/error.h"

namespace trueseams {
namespace fold {

std::vector<OperationCapture> nominalCaptureWidths(const Garment& garment, const ResolvedPlan& plan,
                                                   const std::vector<Fabric>& fabrics, double layers,
                                                   double foldBand, const Catalog& catalog) {
  TRUESEAMS_ASSERT(layers >= 1 && !fabrics.empty(), "nominal capture needs at least one layer and a fabric");
  std::vector<OperationCapture> out(plan.operations.size());
  auto thickness = [&](int piece) {
    if (piece < 0 || piece >= static_cast<int>(garment.pieces.size())) return fabrics.front().thickness;
    return fabrics[std::clamp(garment.pieces[piece].fabric, 0, static_cast<int>(fabrics.size()) - 1)].thickness;
  };
  for (size_t oi = 0; oi < plan.operations.size(); ++oi) {
    const ResolvedOperation& ro = plan.operations[oi];
    const SeamTypeInfo* type = catalog.findSeamType(ro.op.seamType);
    if (!type || !type->profile) continue;
    const ProfileVariation* v =
        type->profile->findVariation(ro.op.variation.empty() ? type->variations.front() : ro.op.variation);
    if (!v) continue;
    const int sides = ro.op.kind == OperationKind::Seam ? 2 : 1;
    ProfileInputs in;
    double thinnest = std::numeric_limits<double>::infinity();
    for (int s = 0; s < sides; ++s) {
      double t = std::numeric_limits<double>::infinity();
      if (ro.op.kind == OperationKind::PieceFold) t = thickness(ro.foldPiece);
      else
        for (const auto& r : ro.sides[s]) t = std::min(t, thickness(r.piece));
      if (!std::isfinite(t)) t = fabrics.front().thickness;
      in.plate[s] = {0.5 * layers * t, 0.5 * layers * t};
      thinnest = std::min(thinnest, t);
    }
    in.thickness = thinnest;
    in.clearance = 0.1 * thinnest;
    in.thread = stitchThreadDiameter(ro.op, catalog);
    if (ro.op.kind == OperationKind::Seam) in.width = {ro.op.allowance[0], ro.op.allowance[1]};
    else if (ro.op.kind == OperationKind::EdgeFinish) in.width = {ro.op.allowance[0], 0.0};
    for (int s = 0; s < sides; ++s) {
      in.span[s] = foldBand;
      in.depth[s] = 2 * in.width[1 - s] + 4 * layers * thinnest + foldBand;
    }
    CaptureRegion region;
    std::string error;
    if (!captureWidths(*type->profile, *v, in, sides, region, error)) continue;  // the fold stage reports it
    for (int s = 0; s < sides; ++s) {
      out[oi].inside[s] = std::isfinite(region.inside[s]) ? region.inside[s] : in.depth[s];
      out[oi].outside[s] = std::isfinite(region.outside[s]) ? region.outside[s] : foldBand;
      if (ro.op.kind == OperationKind::PieceFold) out[oi].inside[s] = std::min(out[oi].inside[s], foldBand);
    }
  }
  return out;
}

}  // namespace fold
}  // namespace trueseams
