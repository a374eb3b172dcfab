#include "trueseams/garment/boundary_range.h"

#include "trueseams/garment/piece.h"
#include "trueseams/util/error.h"

namespace trueseams {

std::vector<int> rangeVertices(const Piece& piece, const BoundaryRange& range) {
  TRUESEAMS_ASSERT(range.loop >= 0 && range.loop < static_cast<int>(piece.boundary.size()),
                   "boundary range names a missing loop");
  const auto& vs = piece.boundary[range.loop].vertices;
  const int n = static_cast<int>(vs.size());
  TRUESEAMS_ASSERT(range.segments >= 1 && range.segments <= n && range.start >= 0 && range.start < n,
                   "boundary range out of its loop");
  std::vector<int> out;
  out.reserve(range.segments + 1);
  for (int k = 0; k <= range.segments; ++k) out.push_back(vs[(range.start + k) % n]);
  return out;
}

double rangeLength2d(const Piece& piece, const BoundaryRange& range) {
  const auto vs = rangeVertices(piece, range);
  double len = 0;
  for (size_t i = 1; i < vs.size(); ++i) len += (piece.pattern(vs[i]) - piece.pattern(vs[i - 1])).norm();
  return len;
}

double rangeLength3d(const Piece& piece, const BoundaryRange& range) {
  const auto vs = rangeVertices(piece, range);
  double len = 0;
  for (size_t i = 1; i < vs.size(); ++i)
    len += (piece.mesh.point(VertexHandle(vs[i])) - piece.mesh.point(VertexHandle(vs[i - 1]))).norm();
  return len;
}

}  // namespace trueseams
