#pragma once
// Seamline space (§4.1, Eqs. 1, 2, 4, 5): around each side of a seam, a point of pattern
// space is (segment, α, u): α along the segment (Eq. 1), u the signed offset along the
// normal interpolated at α (Eqs. 2, 4), u < 0 inside the piece, u > 0 in the allowance.
// Segment k of side A is paired with segment K−1−k of side B (sides run in opposite
// directions, seam/correspondence.h), and α on A is 1 − α on B, so (α, u) on one side is
// (1 − α, u) on the partner segment with the common-frame μ = u on A and μ = −u on B: the
// space is continuous across the seam (§4.1, Fig. 7).
//
// Data structures are for sides of several chunks (§6) from the start: the vertices of a
// side are the chunks' vertices one after the other; segments never join two chunks.
#include <array>
#include <optional>
#include <vector>

#include "trueseams/garment/mesh.h"

namespace trueseams {
namespace seamline {

/// One side of a seam (or the one side of an edge finish or a piece fold).
struct SeamlineSide {
  std::vector<Vec2d> points;      ///< seamline vertices, pattern space of their piece, mm
  std::vector<Vec2d> normals;     ///< unit normals N, out of the piece (into the allowance)
  std::vector<int> vertexPiece;   ///< garment piece of each vertex
  std::vector<int> vertexMesh;    ///< mesh vertex of each vertex in its piece, or -1 (fold lines)
  /// Per vertex, a normal the optimisation must keep (unit), or (0, 0) for a free one: where
  /// a side ends on an earlier seam, its normal runs along that seam, so that folding
  /// slides fabric along the earlier seam and never across it; where two chunks meet, the
  /// normal they share (§6.1, fold/sew.cpp).
  std::vector<Vec2d> pinned;
  std::vector<int> segmentStart;  ///< per segment: index of its first vertex (the next is +1)
  /// Per chunk: its first segment; one more entry at the end (= segment count).
  std::vector<int> chunkStart;
  /// One chunk covering a whole boundary loop (a cyclic side): its last vertex repeats the
  /// first, and the normal there is shared.
  bool closed = false;
  /// How far (mm) the capture region goes on past the side's open ends, straight along the
  /// end segments with the end normals: the fold of a seam runs on through the allowances
  /// of the neighbouring edges to the cut line, as the pressed crease does.
  double extendBefore = 0, extendAfter = 0;
  /// How far (mm) the capture region goes on past a chunk's inner end, where the next chunk
  /// starts on another piece (or another boundary vertex): straight along the end segment
  /// with the end normal, as at an open end. There lies the wedge between the end normal
  /// and the earlier seam that joined the two chunks' pieces, which the next chunk's region
  /// does not reach (fold/sew.cpp takes only that wedge there). 0 = none.
  double extendAtHandovers = 0;
  std::vector<double> arcStart;   ///< pattern arc length at each segment's start, mm; + total

  int segments() const { return static_cast<int>(segmentStart.size()); }
  double length() const { return arcStart.empty() ? 0 : arcStart.back(); }
  int pieceOf(int segment) const { return vertexPiece[segmentStart[segment]]; }
  double segmentLength(int segment) const { return arcStart[segment + 1] - arcStart[segment]; }

  /// Arc length σ (mm) of (segment, α), continuing past the ends for α outside [0, 1].
  double arcLength(int segment, double alpha) const {
    return arcStart[segment] + alpha * segmentLength(segment);
  }
  /// Eq. 1 with the extension: the seamline point at α (any α; outside [0, 1] the segment
  /// line continues).
  Vec2d point(int segment, double alpha) const;
  /// Eq. 4: the interpolated unit normal at α; beyond the segment's ends the end normal.
  Vec2d normal(int segment, double alpha) const;
  /// Eq. 2: p(α) + u·N(α), pattern space of the segment's piece, mm.
  Vec2d position(int segment, double alpha, double u) const {
    return point(segment, alpha) + u * normal(segment, alpha);
  }
  /// Smallest and largest α a point of `segment` may take: [0, 1], widened by the
  /// extensions on the end segments of an open side and at its chunks' inner ends.
  double alphaMin(int segment) const;
  double alphaMax(int segment) const;
  /// Whether `segment` starts a chunk (not the first) that takes over from the previous
  /// one on another piece or at another vertex; `handsOverAfter`: ends a chunk (not the
  /// last) followed by such a one.
  bool handsOverBefore(int segment) const;
  bool handsOverAfter(int segment) const { return segment + 1 < segments() && handsOverBefore(segment + 1); }
  /// cos of the angle between N(α) and the seamline's own normal at α (the interpolated
  /// bisectors of its segments; at a chunk's ends, the end segment's perpendicular), in
  /// (0, 1]. Below 1 where a pinned normal runs along an earlier seam that the seamline
  /// meets askew: there the offset u to a line parallel to the seamline is its distance
  /// divided by this.
  double normalCosine(int segment, double alpha) const;

  /// Recomputes segmentStart (from chunkStart and points), arcStart; checks sizes.
  /// Precondition: points, vertexPiece and chunkStart describe the chunks.
  void finalize();
};

/// Seamline coordinates of a point (§4.4).
struct SeamlineCoordinates {
  int segment = -1;
  double alpha = 0;  ///< Eq. 1 parameter (may leave [0, 1] in an end extension)
  double u = 0;      ///< signed offset along N(α), mm, < 0 inside the piece
};

/// Eq. 5: the (α, u) of pattern point `p` for segment `segment` of `side`, with α in
/// [alphaMin, alphaMax] (the segment's range by default), or none. Solves the quadratic
/// in α of Eq. 5; robust where it degenerates: parallel normals (linear), a zero-length
/// segment, α at the ends; in an extension (α < 0 on the first segment, > 1 on the last)
/// the normal is constant and α is linear. Of two valid roots, the one with the smaller
/// |u|.
std::optional<SeamlineCoordinates> segmentCoordinates(const SeamlineSide& side, int segment, const Vec2d& p);

/// The two sides of a seam (sideCount 2), or the one side of an edge finish / piece fold.
struct Seamline {
  std::array<SeamlineSide, 2> sides;
  int sideCount = 2;

  /// The same point of seamline space in the other side's coordinates (§4.1): segment
  /// K−1−k, 1 − α, −u (u > 0 beyond this side's seamline is inside the partner's piece).
  /// Precondition: sideCount == 2 and both sides have K segments.
  SeamlineCoordinates partner(int side, const SeamlineCoordinates& c) const {
    const int K = sides[side].segments();
    return {K - 1 - c.segment, 1.0 - c.alpha, -c.u};
  }
};

}  // namespace seamline
}  // namespace trueseams
