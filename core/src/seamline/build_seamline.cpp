#include "trueseams/seamline/build_seamline.h"

#include "trueseams/garment/boundary_range.h"
#include "trueseams/garment/piece.h"

namespace trueseams {
namespace seamline {

SeamlineBuildResult buildSeamline(const Garment& garment, const ResolvedOperation& op, double foldReach,
                                  const std::array<double, 2>& extend) {
  SeamlineBuildResult r;
  Seamline& sl = r.seamline;
  auto fail = [&](const std::string& what) {
    r.status = Status::failure(ExitCode::BadInput, op.op.jsonPath + ": " + what);
    return r;
  };
  if (op.op.kind == OperationKind::PieceFold) {
    if (op.foldPiece < 0 || op.foldPiece >= static_cast<int>(garment.pieces.size())) return fail("fold names no piece");
    const Piece& piece = garment.pieces[op.foldPiece];
    Vec2d a = op.op.foldFrom, b = op.op.foldTo;
    const Vec2d d = b - a;
    const double len = d.norm();
    if (!(len > 0)) return fail("the fold line has no length");
    if (op.op.cutOnFold) {
      // The piece must lie on the line's left (u < 0): the mirrored half is what folds.
      double s = 0;
      for (auto v : piece.mesh.vertices()) {
        const Vec2d q = piece.pattern(v) - a;
        s += d[0] * q[1] - d[1] * q[0];
      }
      if (s < 0) std::swap(a, b);
    }
    const Vec2d e = (b - a) / len;
    SeamlineSide& side = sl.sides[0];
    side.points = {a - foldReach * e, b + foldReach * e};
    side.vertexPiece = {op.foldPiece, op.foldPiece};
    side.chunkStart = {0, 2};
    side.finalize();
    sl.sideCount = 1;
    return r;
  }
  const int sides = op.op.kind == OperationKind::Seam ? 2 : 1;
  if (static_cast<int>(op.sides.size()) != sides) return fail("expected " + std::to_string(sides) + " side(s)");
  sl.sideCount = sides;
  for (int s = 0; s < sides; ++s) {
    SeamlineSide& side = sl.sides[s];
    side.chunkStart.push_back(0);
    for (const BoundaryRange& range : op.sides[s]) {
      if (range.piece < 0 || range.piece >= static_cast<int>(garment.pieces.size())) return fail("a side names no piece");
      const Piece& piece = garment.pieces[range.piece];
      if (range.loop < 0 || range.loop >= static_cast<int>(piece.boundary.size()) || range.segments < 1)
        return fail("a side's chunk is not on a boundary loop of piece \"" + piece.name + "\"");
      for (int v : rangeVertices(piece, range)) {
        side.points.push_back(piece.pattern(v));
        side.vertexPiece.push_back(range.piece);
        side.vertexMesh.push_back(v);
      }
      side.chunkStart.push_back(static_cast<int>(side.points.size()));
    }
    if (op.sides[s].size() == 1) {
      const BoundaryRange& r0 = op.sides[s][0];
      side.closed = r0.segments == static_cast<int>(garment.pieces[r0.piece].boundary[r0.loop].vertices.size());
    }
    side.extendBefore = side.extendAfter = side.closed ? 0.0 : extend[s];
    side.finalize();
  }
  if (sides == 2 && sl.sides[0].segments() != sl.sides[1].segments())
    return fail("the two sides have " + std::to_string(sl.sides[0].segments()) + " and " +
                std::to_string(sl.sides[1].segments()) + " segments (they must be resampled to match)");
  return r;
}

}  // namespace seamline
}  // namespace trueseams
