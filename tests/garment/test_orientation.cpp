#include <catch2/catch.hpp>

#include <cmath>

#include "trueseams/garment/orientation.h"
#include "trueseams/garment/seam_detection.h"

using namespace trueseams;

namespace {

// Half k (0 or 1) of a tube of radius 100 mm, axis y, as a grid piece: columns round the
// axis, rows along it; pattern = unrolled (arc length, y), counter-clockwise against the
// faces; world ids shared on the two seam columns. `inward` builds the faces (and a
// mirrored pattern, still counter-clockwise) so that the normals point into the tube.
Piece halfTube(int k, bool inward) {
  const int cols = 6, rows = 4;
  const double r = 100, dy = 40;
  Piece p;
  p.name = k == 0 ? "a" : "b";
  std::vector<VertexHandle> vh;
  for (int j = 0; j <= rows; ++j)
    for (int i = 0; i <= cols; ++i) {
      const int col = k * cols + i;
      const double t = M_PI * col / cols;
      // x = -r cos t, z = r sin t: columns run so that (d/dcol x d/drow) points outward.
      const Vec2d uv((inward ? -1 : 1) * r * M_PI * i / cols, j * dy);
      auto v = p.addVertex(Vec3d(-r * std::cos(t), j * dy, r * std::sin(t)), uv);
      p.setWorldId(v, (col % (2 * cols)) + 100 * j);
      vh.push_back(v);
    }
  auto at = [&](int i, int j) { return vh[j * (cols + 1) + i]; };
  for (int j = 0; j < rows; ++j)
    for (int i = 0; i < cols; ++i) {
      VertexHandle a = at(i, j), b = at(i + 1, j), c = at(i + 1, j + 1), d = at(i, j + 1);
      if (inward) std::swap(b, d);
      p.mesh.add_face(a, b, c);
      p.mesh.add_face(a, c, d);
    }
  return p;
}

Garment tube(bool inwardA, bool inwardB) {
  Garment g;
  g.pieces.push_back(halfTube(0, inwardA));
  g.pieces.push_back(halfTube(1, inwardB));
  return g;
}

// Fraction of faces whose normal points away from the axis.
double outwardFraction(const Piece& p) {
  int out = 0, n = 0;
  for (auto f : p.mesh.faces()) {
    auto it = p.mesh.cfv_iter(f);
    const Vec3d a = p.mesh.point(*it++), b = p.mesh.point(*it++), c = p.mesh.point(*it);
    const Vec3d m = (a + b + c) / 3.0;
    out += (OpenMesh::cross(b - a, c - a) | Vec3d(m[0], 0, m[2])) > 0;
    ++n;
  }
  return static_cast<double>(out) / n;
}

}  // namespace

TEST_CASE("orientation: a half tube facing inward is turned to agree with its neighbour and point out", "[garment]") {
  for (int variant = 0; variant < 4; ++variant) {
    const bool inA = variant & 1, inB = variant & 2;
    INFO("a inward " << inA << ", b inward " << inB);
    Garment g = tube(inA, inB);
    const double areaA = g.pieces[0].patternArea();
    Garment before = g;
    detectSeams(before);
    const OrientationResult r = orientPieces(g);
    CHECK(r.groups == 1);
    CHECK(r.undecided == 0);
    CHECK(r.conflicts == 0);
    CHECK(r.flipped[0] == inA);
    CHECK(r.flipped[1] == inB);
    for (const Piece& p : g.pieces) {
      CHECK(outwardFraction(p) == 1.0);
      CHECK(p.patternArea() == Approx(areaA));  // still counter-clockwise
      CHECK(p.patternMirrored == (&p == &g.pieces[0] ? inA : inB));
    }
    detectSeams(g);
    // Two whole seams of 4 segments; before, disagreeing halves gave one-segment fragments.
    REQUIRE(g.seams.size() == 2);
    for (const DetectedSeam& s : g.seams) CHECK(s.a.segments == 4);
    if (inA != inB) CHECK(before.seams.size() == 8);
  }
}

TEST_CASE("orientation: mirrorPattern keeps the piece in place, reverseFaces keeps its vertices", "[garment]") {
  Piece p = halfTube(0, false);
  const Vec2d first = p.pattern(VertexHandle(0));
  const double area = p.patternArea();
  mirrorPattern(p);
  CHECK(p.patternMirrored);
  CHECK(p.patternArea() == Approx(-area));
  double lo = 1e300, hi = -1e300;
  for (auto v : p.mesh.vertices()) { lo = std::min(lo, p.pattern(v)[0]); hi = std::max(hi, p.pattern(v)[0]); }
  CHECK(lo == Approx(0).margin(1e-9));
  CHECK(hi == Approx(100 * M_PI));
  reverseFaces(p);
  CHECK(p.patternArea() == Approx(area));
  CHECK(p.pattern(VertexHandle(0))[1] == first[1]);
  CHECK(p.worldId(VertexHandle(3)) == 3);
  CHECK(outwardFraction(p) == 0.0);
}
