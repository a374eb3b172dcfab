#pragma once
// The capture widths (§4.3) each operation's seam type asks for, known before any node
// exists: the fine bands of fabric meshing (§9.3) and the support refinement follow them.
// Evaluated for plates of a few layers of each side's fabric, since a seam crossing earlier
// seams folds a thicker plate (the fold stage widens its capture if it must).
#include <vector>

#include "trueseams/allowance/allowance_plan.h"
#include "trueseams/garment/fabric.h"
#include "trueseams/garment/garment.h"
#include "trueseams/plan/catalog.h"
#include "trueseams/plan/resolve.h"

namespace trueseams {
namespace fold {

/// Per resolved operation of `plan`, the band widths its profile asks for at plates of
/// `layers` layers (>= 1) of each side's fabric (`fabrics[piece.fabric]`), mm. Sides that
/// capture everything on one side of their seamline get a finite band there: a piece
/// fold's `foldBand` (mm), or for a side capturing its whole piece (a binding strip) twice
/// the other side's allowance plus the plates. Operations whose type has no profile get
/// -1 (the defaults of AllowancePlanOptions).
std::vector<OperationCapture> nominalCaptureWidths(const Garment& garment, const ResolvedPlan& plan,
                                                   const std::vector<Fabric>& fabrics, double layers,
                                                   double foldBand, const Catalog& catalog = defaultCatalog());

}  // namespace fold
}  // namespace trueseams
