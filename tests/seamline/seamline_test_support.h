#pragma once
// Shared by the seamline tests: a one-chunk side built from points.
#include <vector>

#include "trueseams/seamline/seamline.h"

namespace trueseams::test {

/// One chunk through `points` (pattern mm) on piece 0, normals given (or none, for the
/// optimisation to set); closed: the last point repeats the first.
inline seamline::SeamlineSide oneChunkSide(const std::vector<Vec2d>& points, const std::vector<Vec2d>& normals = {},
                                           bool closed = false) {
  seamline::SeamlineSide s;
  s.points = points;
  s.normals = normals;
  s.vertexPiece.assign(points.size(), 0);
  s.chunkStart = {0, static_cast<int>(points.size())};
  s.closed = closed;
  s.finalize();
  return s;
}

}  // namespace trueseams::test
