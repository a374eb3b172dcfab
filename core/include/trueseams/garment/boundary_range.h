#pragma once
#include <vector>

namespace trueseams {

class Piece;

/// A contiguous run of a piece's boundary (a seam chunk, §3.1): `segments` boundary edges
/// of loop `loop` starting at position `start` of that loop, following the loop's order
/// (piece on the left). `segments == loop size` means the whole closed loop.
struct BoundaryRange {
  int piece = -1;    ///< index into Garment::pieces
  int loop = -1;     ///< index into Piece::boundary
  int start = 0;     ///< position in the loop's vertex list, 0 <= start < loop size
  int segments = 0;  ///< number of edges covered, 1 <= segments <= loop size

  bool operator==(const BoundaryRange& o) const {
    return piece == o.piece && loop == o.loop && start == o.start && segments == o.segments;
  }
};

/// The vertex indices (of the piece's mesh) along `range`, segments + 1 of them; for a
/// whole loop the first vertex is repeated at the end.
/// Precondition: range indexes an existing loop of `piece`.
std::vector<int> rangeVertices(const Piece& piece, const BoundaryRange& range);

/// Length of `range` in pattern space (2D) and world space (3D), mm.
double rangeLength2d(const Piece& piece, const BoundaryRange& range);
double rangeLength3d(const Piece& piece, const BoundaryRange& range);

}  // namespace trueseams
