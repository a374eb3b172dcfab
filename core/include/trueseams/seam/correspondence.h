#pragma once
// Seam side correspondence (§3.1): "each seamline is a sequence of seamline segments and
// each segment has a corresponding segment on the other seamline". The two sides of a
// seam are resampled so that they have the same number of vertices and vertex k of one
// sits on its partner of the other, in 3D.
//
// How: each side is parametrised by its normalised 3D arc length (the sides coincide in
// world space, so that is their natural common parameter; the 2D arc length is used when
// the 3D side is degenerate). The two parameter sets are merged; where one side has a
// vertex the other lacks, the other side's boundary edge is split there (its one adjacent
// triangle is split in two, the pattern position is interpolated linearly along the edge,
// so pattern area and orientation are kept exactly), and the new vertex takes its
// partner's world position and world id: the two are sewn. A vertex that would land closer
// to an existing, still unpaired vertex than `snapFraction` of the local segment is not
// inserted; the two existing vertices are paired instead (no slivers), and side B's vertex
// (with every vertex sharing its world id) moves to side A's world position.
//
// Boundary loops are edited in place (a new vertex is inserted into its loop after the
// edge's first vertex), never recomputed, so loop numbering and the positions of vertices
// before the insertion stay as they were; every BoundaryRange this module is told about is
// shifted to match (shiftRange). Calling computeBoundaryLoops() or detectSeams() afterwards
// renumbers loops: re-detect seams then rather than reusing old ranges.
#include <vector>

#include "trueseams/garment/boundary_range.h"
#include "trueseams/garment/garment.h"
#include "trueseams/util/status.h"

namespace trueseams {

/// A seam as its two sides, each a list of chunks (§3.1, DESIGN §3).
/// Side A runs along its chunks in list order, each chunk in its loop's order. Side B's
/// chunks are each in their own loop's order and listed in that order too, so side B runs
/// the opposite way along the seam: B's first vertex sits on A's last (as in DetectedSeam).
/// Consecutive chunks of one side must meet in 3D (the last vertex of one and the first of
/// the next coincide; they may be on different pieces). A closed side (one chunk covering
/// its whole loop, a cyclic seam such as a collar round a neck) may start anywhere: the
/// functions below turn its start to the loop vertex nearest where the other side begins
/// (and report the turned range back through `sides`).
struct SeamSides {
  std::vector<BoundaryRange> a;
  std::vector<BoundaryRange> b;
};

/// The sides of a detected seam (one chunk each).
SeamSides sidesOf(const DetectedSeam& seam);
/// The sides of every seam in garment.seams, in order.
std::vector<SeamSides> sidesOf(const Garment& garment);

/// One vertex of a resampled side.
struct SidePoint {
  int piece = -1;   ///< index into Garment::pieces
  int vertex = -1;  ///< mesh vertex index in that piece
  int chunk = -1;   ///< index of the chunk (in its side's list) whose next segment starts here
                    ///< (the last chunk for the side's last point)
  double t = 0;     ///< normalised arc length along the side, in the side's own order, 0..1
  /// At a junction between chunks: the previous chunk's last vertex (same 3D point as
  /// `vertex`); -1 elsewhere.
  int joinPiece = -1;
  int joinVertex = -1;
};

/// Matched sides. `a` and `b` are each in their own side's order and have the same size
/// K + 1: a[k] sits on b[K - k] in 3D, and segment k of A (a[k] to a[k+1]) corresponds to
/// segment K-1-k of B (b[K-1-k] to b[K-k]).
struct SeamCorrespondence {
  std::vector<SidePoint> a, b;
  double length2dA = 0, length2dB = 0;  ///< pattern-space length of each side, mm
  double length3dA = 0, length3dB = 0;  ///< world-space length of each side, mm
  /// |length2dA - length2dB| / max(length2dA, length2dB): how far the pattern lengths of the
  /// sides disagree (0 for a symmetric seam); paper §6.2 flags large values.
  double asymmetry = 0;
  /// True when t is 2D arc length because the sides have (almost) no 3D length.
  bool parametrised2d = false;

  int segments() const { return a.empty() ? 0 : static_cast<int>(a.size()) - 1; }
  /// Index into `b` of a[k]'s partner. Precondition: 0 <= k <= segments().
  int partnerOfA(int k) const { return segments() - k; }
};

/// A vertex inserted into boundary loop `loop` of piece `piece` between old positions
/// `position` and `position + 1`: its new position is `position + 1`, and every later
/// vertex of the loop moves up by one.
struct LoopInsertion {
  int piece = -1;
  int loop = -1;
  int position = -1;
  int loopSizeBefore = 0;  ///< the loop's vertex count before the insertion
};

/// Updates `range` for one insertion (no-op for another piece or loop): a range that covers
/// the split edge gains a segment; a range starting after it shifts by one.
void shiftRange(BoundaryRange& range, const LoopInsertion& insertion);

struct CorrespondenceOptions {
  /// Pair with an existing, unpaired vertex instead of inserting a new one when the new
  /// one would be closer to it than this fraction of the local segment (in the common
  /// parameter). In [0, 0.5); default 0.1 (no new segment shorter than ~10% of its edge).
  double snapFraction = 0.1;
  /// The sides must coincide in 3D: a pair of points farther apart than this fraction of
  /// the local 3D edge length (plus 1e-9 of the side length) makes the call fail with
  /// BadInput. Default 0.5.
  double maxGapFraction = 0.5;
};

struct CorrespondenceResult {
  Status status;  ///< BadInput for malformed ranges or sides that do not meet in 3D
  SeamCorrespondence correspondence;  ///< valid when status.ok()
  std::vector<LoopInsertion> insertions;  ///< in the order they were made
  int insertedA = 0;  ///< vertices added to side A
  int insertedB = 0;  ///< vertices added to side B
  int snapped = 0;    ///< pairs of existing vertices that were not already coincident
  /// Largest distance a vertex was moved in 3D to meet its partner, mm (0 when the sides'
  /// polylines already coincide; at most the chord sagitta of a curved seam otherwise).
  double maxMove3d = 0;
};

/// Resamples one seam so that its sides correspond segment by segment (see the file
/// comment). Updates `sides` and the ranges in garment.seams to the new loops; the returned
/// `insertions` let callers shift their own ranges (shiftRange), in order.
/// Preconditions: boundary loops are computed (detectSeams or computeBoundaryLoops).
/// On failure the garment and `sides` are left as they were.
CorrespondenceResult resampleSeam(Garment& garment, SeamSides& sides,
                                  const CorrespondenceOptions& options = {});

struct AllCorrespondenceResult {
  Status status;  ///< on failure the message starts with "seam <index>: "
  std::vector<CorrespondenceResult> seams;  ///< one per input seam, when status.ok()
};

/// Resamples every seam of `seams` in order, keeping all of their ranges (and
/// garment.seams) valid through each other's insertions. All or nothing: on failure the
/// garment and `seams` are untouched.
AllCorrespondenceResult resampleAllSeams(Garment& garment, std::vector<SeamSides>& seams,
                                         const CorrespondenceOptions& options = {});

/// The correspondence of sides that already match (same segment count), without editing
/// anything; status BadInput when the counts differ or the ranges are malformed.
CorrespondenceResult measureCorrespondence(const Garment& garment, const SeamSides& sides);

}  // namespace trueseams
