#pragma once
// Seam allowance outlines (§3.3 "Fabric nodes"): the paper starts from pattern pieces that
// already carry their seam allowance; user files do not, so this stage cuts them the way
// pattern-making software does (Seamly2D/Valentina, FreeSewing):
//  - every boundary edge is offset outward by its allowance width in pattern space;
//  - convex corners are mitred (the two offset lines extended to their intersection) and
//    cut square when the mitre would be longer than a limit, or bevelled / rounded;
//  - reflex corners and concave curves tighter than the allowance are trimmed (the raw
//    offset's loops never appear: the outline is computed as an exact union, see below);
//  - where a seam type folds its allowance back onto the seam line (hems, pressed
//    allowances) the corner is the "mirrored corner": the allowance's side is the mirror,
//    across the folding edge's seam line, of the neighbouring edge's cut line, so that the
//    folded allowance lies flush with its neighbour; where both fold back (a seam pressed
//    open, then a hem across it), the one sewn first is the mirrored one;
//  - cut-on-fold pieces are mirrored across their fold line to make the full cut piece.
// The outline is the exact (CGAL Epeck) union of the piece polygon with one quad per
// offset edge and one wedge per convex corner, so it is a simple polygon by construction
// whatever the widths, curvatures and degenerate edges; a final exact check proves it.
#include <array>
#include <optional>
#include <vector>

#include "trueseams/garment/boundary_range.h"
#include "trueseams/garment/mesh.h"
#include "trueseams/util/status.h"

namespace trueseams {

class Piece;

/// Corner treatment at the end vertex of an allowance spec's range (where it meets the next
/// edge of the loop). Interior vertices of a range (curve polylines) always use Mitre.
enum class AllowanceCorner {
  Mitre,  ///< offset lines extended to their intersection; cut square beyond the mitre limit
  Bevel,  ///< a straight cut between the two offset edges' end points
  Round   ///< a circular arc of the larger width around the corner vertex
};

/// The allowance of one run of boundary edges.
struct AllowanceSpec {
  BoundaryRange range;  ///< edges of one loop of the piece (range.piece is not checked)
  double width = 10.0;  ///< mm, >= 0; 0 cuts on the seam line
  AllowanceCorner corner = AllowanceCorner::Mitre;  ///< treatment at the range's end vertex
  /// The seam type folds this allowance back onto the seam line (hem, pressed allowance):
  /// the corners at both ends of the range get the mirrored ("fold-back") shape.
  bool foldsBack = false;
  /// Construction order of the operation sewing this run (its index in the plan, >= 0).
  /// Where two fold-back allowances meet at a corner, the one sewn first is pressed first
  /// and gets the mirrored corner against the other's cut line; equal orders are mitred.
  int order = 0;
};

/// Everything the outline of one piece needs, as plain data.
struct PieceAllowanceInput {
  std::vector<AllowanceSpec> specs;  ///< later specs override earlier ones on shared edges
  double defaultWidth = 0.0;         ///< mm, >= 0, width of edges no spec covers (free edges)
  /// Cut-on-fold lines: each a range of the outer loop whose end points define the fold
  /// line. The piece is mirrored across that line and its edges on it get no allowance.
  /// At most one fold per piece (a piece folded twice is cut as a quarter: not supported).
  std::vector<BoundaryRange> folds;
};

struct AllowanceOptions {
  /// A mitre longer than mitreLimit × (larger width) from the corner vertex is cut square
  /// (perpendicular to the corner's bisector) at that distance; a mirrored corner reaching
  /// further than that beyond its corner along the seam line is cut square there
  /// (perpendicular to the seam line). >= 1. Default 4 (as SVG).
  double mitreLimit = 4.0;
  /// Consecutive edges of one run (same width and fold-back) are offset as one edge while
  /// the vertices between them stay within simplify × (largest width of the loop) of it
  /// (dimensionless, >= 0; default 0.01: 0.1 mm at 10 mm). So near-duplicate and nearly
  /// collinear vertices do not tilt corners into hooks. The seam line keeps every vertex.
  double simplify = 0.01;
  double notchLength = 5.0;    ///< mm, depth of a notch cut into the allowance, clamped to the width
  double roundTolerance = 0.1; ///< mm, max chord error of Round corners
};

/// A notch (a short cut from the cut line towards the seam line) marking a seam end.
struct Notch {
  Vec2d seamPoint{0, 0};  ///< the seam-line point marked, pattern space, mm
  Vec2d cutPoint{0, 0};   ///< where the notch starts on the cut line, mm
  Vec2d inward{0, 0};     ///< unit direction of the cut, from cutPoint towards seamPoint
  double length = 0;      ///< mm, depth of the notch
};

/// The cut outline of one piece.
struct AllowanceOutline {
  int piece = -1;
  std::vector<Vec2d> cut;  ///< outer cut line, counter-clockwise simple polygon, mm
  std::vector<std::vector<Vec2d>> cutHoles;  ///< holes of the cut piece, clockwise
  std::vector<Vec2d> seamLine;  ///< the piece's outer boundary (mirrored whole for cut-on-fold), CCW
  std::vector<std::vector<Vec2d>> seamHoles;  ///< the piece's inner boundary loops, clockwise
  std::vector<Notch> notches;  ///< at both ends of every spec with width > 0
  /// Cut-on-fold: the fold line (two points). Pattern points p on the mirrored half map
  /// back to the piece at reflect(p) (see reflectAcross).
  std::optional<std::array<Vec2d, 2>> foldLine;
  double area = 0;  ///< area of the cut piece (outer minus holes), mm²
  Status status;    ///< BadInput for invalid specs (the other fields are then empty)
};

/// Computes the cut outline of `piece` (its boundary loops must be computed).
/// Pieces whose pattern is degenerate (fewer than 3 distinct outer vertices, zero area)
/// return BadInput.
AllowanceOutline computeAllowanceOutline(const Piece& piece, int pieceIndex,
                                         const PieceAllowanceInput& input,
                                         const AllowanceOptions& options = {});

/// Allowance outline of a plain polygon (CCW, the piece on the left) with one width per
/// edge (edge i joins poly[i] and poly[i+1 mod n]), per-edge corner treatment at the edge's
/// end vertex and fold-back flags. Used by computeAllowanceOutline and by stress tests.
/// `endsRange[i]` says whether edge i is the last edge of a spec (else its end corner is a
/// curve join and uses Mitre). `order[i]` is the construction order of edge i's seam (see
/// AllowanceSpec::order). Empty `corner`/`foldsBack`/`endsRange`/`order` mean defaults.
struct PolygonAllowanceInput {
  std::vector<Vec2d> polygon;
  std::vector<double> width;
  std::vector<AllowanceCorner> corner;
  std::vector<char> foldsBack;
  std::vector<char> endsRange;
  std::vector<int> order;
  std::vector<std::vector<Vec2d>> holes;       ///< clockwise, piece on the left
  std::vector<std::vector<double>> holeWidth;  ///< per hole edge (empty = 0)
  std::optional<std::array<Vec2d, 2>> fold;    ///< mirror line (cut on fold)
};
AllowanceOutline computePolygonAllowance(const PolygonAllowanceInput& input,
                                         const AllowanceOptions& options = {});

/// Exact test (CGAL, exact predicates) that `polygon` is simple: no repeated vertices, no
/// edge touching a non-adjacent edge, at least 3 vertices.
bool isSimplePolygon(const std::vector<Vec2d>& polygon);

/// Signed area (> 0 counter-clockwise), mm².
double signedArea(const std::vector<Vec2d>& polygon);

/// Reflection of p across the line through a and b.
Vec2d reflectAcross(const Vec2d& p, const Vec2d& a, const Vec2d& b);

}  // namespace trueseams
