#include <catch2/catch.hpp>

#include "trueseams/garment/seam_detection.h"

using namespace trueseams;

namespace {
// A w x h grid piece in the pattern plane at offset (ox, 0); world = pattern lifted to z=0
// then shifted by `worldShift`; world ids = column/row in a shared lattice.
Piece gridPiece(const std::string& name, int cols, int rows, double ox, int idOffsetCol) {
  Piece p;
  p.name = name;
  std::vector<VertexHandle> vh;
  for (int j = 0; j <= rows; ++j)
    for (int i = 0; i <= cols; ++i) {
      const Vec2d uv(ox + i * 10.0, j * 10.0);
      auto v = p.addVertex(Vec3d((idOffsetCol + i) * 10.0, j * 10.0, 0), uv);
      p.setWorldId(v, (idOffsetCol + i) + 1000 * j);
      vh.push_back(v);
    }
  auto at = [&](int i, int j) { return vh[j * (cols + 1) + i]; };
  for (int j = 0; j < rows; ++j)
    for (int i = 0; i < cols; ++i) {
      p.mesh.add_face(at(i, j), at(i + 1, j), at(i + 1, j + 1));
      p.mesh.add_face(at(i, j), at(i + 1, j + 1), at(i, j + 1));
    }
  return p;
}
}  // namespace

TEST_CASE("two pieces sharing an edge in 3D give one seam with opposite runs", "[garment]") {
  Garment g;
  g.pieces.push_back(gridPiece("left", 2, 3, 0.0, 0));
  g.pieces.push_back(gridPiece("right", 2, 3, 100.0, 2));  // column 2 shared in world ids
  detectSeams(g);
  REQUIRE(g.seams.size() == 1);
  const auto& s = g.seams[0];
  CHECK(s.a.segments == 3);
  CHECK(s.b.segments == 3);
  CHECK(s.a.piece != s.b.piece);
  const auto va = rangeVertices(g.pieces[s.a.piece], s.a);
  const auto vb = rangeVertices(g.pieces[s.b.piece], s.b);
  for (size_t k = 0; k < va.size(); ++k)
    CHECK(g.pieces[s.a.piece].worldId(VertexHandle(va[k])) ==
          g.pieces[s.b.piece].worldId(VertexHandle(vb[vb.size() - 1 - k])));
  CHECK(rangeLength3d(g.pieces[s.a.piece], s.a) == Approx(30.0));
}

TEST_CASE("boundary loops keep the piece on their left", "[garment]") {
  Piece p = gridPiece("p", 3, 2, 0.0, 0);
  computeBoundaryLoops(p);
  REQUIRE(p.boundary.size() == 1);
  const auto& vs = p.boundary[0].vertices;
  CHECK(vs.size() == 10);
  double twiceArea = 0;
  for (size_t k = 0; k < vs.size(); ++k) {
    const Vec2d& a = p.pattern(vs[k]);
    const Vec2d& b = p.pattern(vs[(k + 1) % vs.size()]);
    twiceArea += a[0] * b[1] - a[1] * b[0];
  }
  CHECK(twiceArea / 2 == Approx(600.0));
  CHECK(p.patternArea() == Approx(600.0));
}

TEST_CASE("a piece sewn to itself all round a tube gives a cyclic-free self seam", "[garment]") {
  // Columns 0 and 3 share world ids: a tube.
  Piece p = gridPiece("tube", 3, 2, 0.0, 0);
  for (auto v : p.mesh.vertices())
    if (p.worldId(v) % 1000 == 3) p.setWorldId(v, p.worldId(v) - 3);
  Garment g;
  g.pieces.push_back(p);
  detectSeams(g);
  REQUIRE(g.seams.size() == 1);
  CHECK(g.seams[0].a.piece == 0);
  CHECK(g.seams[0].b.piece == 0);
  CHECK(g.seams[0].a.segments == 2);
}
