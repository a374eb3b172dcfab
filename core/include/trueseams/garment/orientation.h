#pragma once
// Making every piece's faces agree with its pattern, with the pieces it is sewn to, and
// with the outside of the garment (DESIGN.md §3: boundary loops counter-clockwise in
// pattern space, the right side facing +z there and outward in world space).
//
// CAD exports break this in two ways (DESIGN.md §7): a piece's texture coordinates may run
// clockwise against its faces (mirror-exported UVs), and a piece's pattern may be mirrored
// relative to its 3D faces, so its normals point into the garment where its neighbours'
// point out. The second shows at the seams: two pieces sewn along a boundary traverse it
// in the same 3D direction instead of opposite ones, and seam detection then falls apart
// into one-segment fragments. Both are repaired on the garment, never in the input file.
#include <string>
#include <vector>

#include "trueseams/garment/garment.h"

namespace trueseams {

/// Mirrors the piece's pattern across the vertical line through the middle of its
/// bounding box (u -> umin + umax - u), so it stays where it was, and toggles
/// Piece::patternMirrored. Faces are untouched, so they then wind the other way in 2D.
void mirrorPattern(Piece& piece);

/// Reverses the winding of every face of the piece (its 3D normals turn round); vertex
/// indices and every vertex property are kept. Boundary loops must be recomputed after
/// (detectSeams does it).
void reverseFaces(Piece& piece);

struct OrientationOptions {
  /// Faces per sewn group of pieces whose normals are tested for pointing outward (rays
  /// cast both ways, hits counted), >= 1. Spread evenly over the group's pieces.
  int raySamples = 256;
  /// The outward side is decided when the area-weighted vote of the sampled faces leans
  /// one way by at least this fraction of their area, in (0, 1]. Flat garments (no ray ever
  /// hits) stay undecided.
  double decisiveVote = 0.2;
};

struct OrientationResult {
  std::vector<char> flipped;  ///< per piece: faces reversed and pattern mirrored
  /// Per piece: its group's outward side was decided from the 3D (else only agreement
  /// with the pieces sewn to it, and the smaller mirrored area, chose its orientation).
  std::vector<char> outwardDecided;
  int groups = 0;             ///< sets of pieces connected by sewn boundary edges
  int undecided = 0;          ///< groups whose outward side the 3D could not tell
  /// Sewn boundary edges whose two sides still run the same way after orientation (a
  /// non-orientable sewing, e.g. a Möbius band, or a self seam of a piece).
  int conflicts = 0;
  std::vector<std::string> warnings;  ///< one line each, also appended to garment.warnings
};

/// Orients every piece consistently with the pieces it is sewn to (sewn = boundary edges
/// whose end vertices share world ids), then, per connected group, so that normals point
/// outward where rays cast from sampled faces tell inside from outside; where they cannot
/// (a flat garment), keeps the choice that mirrors the smaller pattern area. A piece is
/// oriented by reverseFaces + mirrorPattern together, so its pattern stays counter-
/// clockwise. Expects patterns counter-clockwise against their faces already (the reader
/// mirrors pieces whose total signed pattern area is negative). Warns, in the result and
/// in garment.warnings (prefixed by `source`, the file, when given), about conflicts only:
/// which pieces were flipped is the caller's to report. Precondition: world ids set on
/// every vertex. Does not recompute boundary loops or seams (run detectSeams after).
OrientationResult orientPieces(Garment& garment, const OrientationOptions& options = {},
                               const std::string& source = "");

}  // namespace trueseams
