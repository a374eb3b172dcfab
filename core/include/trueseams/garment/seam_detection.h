#pragma once
// Seams as the input shows them: runs of boundary edges whose two endpoints share world
// ids with a boundary edge elsewhere (same piece or another). Both input layouts — one
// welded component (GarmentCode) and unwelded pieces (CLO3D, Marvelous) — reduce to
// shared world ids before this runs, so one mechanism serves both.
#include <string>
#include <vector>

#include "trueseams/garment/garment.h"

namespace trueseams {

/// Fills `garment.seams` with maximal runs of sewn boundary edges, and appends warnings
/// (e.g. a world edge shared by more than two boundary edges). A dart (a piece sewn to
/// itself along the two legs of a notch) is one seam whose sides are the two legs. Also
/// recomputes every piece's boundary loops first. Precondition: world ids are set on
/// every vertex.
void detectSeams(Garment& garment);

}  // namespace trueseams
