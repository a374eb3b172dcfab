#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "trueseams/fixtures/fixtures.h"
#include "trueseams/garment/seam_detection.h"
#include "trueseams/io/garment_reader.h"
#include "trueseams/seam/correspondence.h"

using namespace trueseams;

namespace {

const FixtureShape kShapes[] = {FixtureShape::Flat, FixtureShape::Cylinder, FixtureShape::SphereCap};

double minOrient(const Piece& p) {
  double m = 1e300;
  for (auto f : p.mesh.faces()) {
    auto it = p.mesh.cfv_iter(f);
    const Vec2d a = p.pattern(*it++), b = p.pattern(*it++), c = p.pattern(*it);
    m = std::min(m, orient2d(a, b, c));
  }
  return m;
}

SeamSides sidesFromOp(const Garment& g, const FixtureOp& op) {
  SeamSides s;
  for (const auto& c : op.sideA) s.a.push_back(chunkRange(g, c).value());
  for (const auto& c : op.sideB) s.b.push_back(chunkRange(g, c).value());
  return s;
}

int maxWorldId(const Garment& g) {
  int m = -1;
  for (const auto& p : g.pieces)
    for (auto v : p.mesh.vertices()) m = std::max(m, p.worldId(v));
  return m;
}

// Splits every `every`-th edge of `range` (in its loop order) at fraction f, linearly in
// both spaces, with fresh world ids: a side with vertices its partner lacks. `range` and
// every range in `shift` are updated.
void splitSomeEdges(Garment& g, BoundaryRange& range, std::vector<BoundaryRange*> shift, int every, double f) {
  Piece& p = g.pieces[range.piece];
  int nextId = maxWorldId(g) + 1;
  shift.push_back(&range);
  const std::vector<int> vs = rangeVertices(p, range);
  for (size_t k = 0; k + 1 < vs.size(); k += every) {
    const VertexHandle u(vs[k]), w(vs[k + 1]);
    const VertexHandle v = p.addVertex(p.mesh.point(u) * (1 - f) + p.mesh.point(w) * f,
                                       p.pattern(u) * (1 - f) + p.pattern(w) * f);
    p.setWorldId(v, nextId++);
    p.mesh.split(p.mesh.edge_handle(p.mesh.find_halfedge(u, w)), v);
    auto& loop = p.boundary[range.loop].vertices;
    const int n = static_cast<int>(loop.size());
    const int pos = static_cast<int>(std::find(loop.begin(), loop.end(), u.idx()) - loop.begin());
    REQUIRE(loop[(pos + 1) % n] == w.idx());
    loop.insert(loop.begin() + pos + 1, v.idx());
    const LoopInsertion li{range.piece, range.loop, pos, n};
    for (BoundaryRange* r : shift) shiftRange(*r, li);
  }
}

// The invariants every resampled seam must satisfy.
void checkMatched(const Garment& before, const Garment& after, const SeamCorrespondence& c) {
  REQUIRE(c.a.size() == c.b.size());
  REQUIRE(c.segments() >= 1);
  const int K = c.segments();
  const double tol = 1e-9 * std::max(c.length3dA, c.length3dB);
  for (int k = 0; k <= K; ++k) {
    const SidePoint& a = c.a[k];
    const SidePoint& b = c.b[c.partnerOfA(k)];
    const Vec3d pa = after.pieces[a.piece].mesh.point(VertexHandle(a.vertex));
    const Vec3d pb = after.pieces[b.piece].mesh.point(VertexHandle(b.vertex));
    REQUIRE((pa - pb).norm() <= tol);
    if (k > 0) {
      CHECK(c.a[k].t > c.a[k - 1].t);  // monotone, no zero-length segment
      CHECK(c.b[k].t > c.b[k - 1].t);
    }
  }
  CHECK(c.a.front().t == 0.0);
  CHECK(c.a.back().t == 1.0);
  REQUIRE(before.pieces.size() == after.pieces.size());
  for (size_t i = 0; i < after.pieces.size(); ++i) {
    INFO(after.pieces[i].name);
    CHECK(minOrient(after.pieces[i]) > 0);
    CHECK(after.pieces[i].patternArea() == Approx(before.pieces[i].patternArea()).epsilon(1e-12));
  }
}

}  // namespace

TEST_CASE("correspondence: a seam whose sides already match is left unchanged", "[correspondence]") {
  for (const auto& name : fixtureNames())
    for (FixtureShape shape : kShapes) {
      INFO(name);
      FixtureOptions o;
      o.shape = shape;
      Garment g = *makeFixture(name, o);
      const Garment before = g;
      std::vector<SeamSides> sides = sidesOf(g);
      const std::vector<SeamSides> sidesBefore = sides;
      const auto r = resampleAllSeams(g, sides);
      REQUIRE(r.status.ok());
      REQUIRE(r.seams.size() == before.seams.size());
      for (size_t s = 0; s < r.seams.size(); ++s) {
        CHECK(r.seams[s].insertedA == 0);
        CHECK(r.seams[s].insertedB == 0);
        CHECK(r.seams[s].snapped == 0);
        CHECK(r.seams[s].correspondence.segments() == before.seams[s].a.segments);
        CHECK(sides[s].a == sidesBefore[s].a);
        CHECK(sides[s].b == sidesBefore[s].b);
        checkMatched(before, g, r.seams[s].correspondence);
      }
      for (size_t i = 0; i < g.pieces.size(); ++i) CHECK(g.pieces[i].mesh.n_vertices() == before.pieces[i].mesh.n_vertices());
    }
}

TEST_CASE("correspondence: asymmetric seam with different vertex counts gets a partner per segment",
          "[correspondence]") {
  for (FixtureShape shape : kShapes) {
    INFO(int(shape));
    FixtureOptions o;
    o.shape = shape;
    o.conformingSeams = false;
    auto fx = buildFixture("asymmetric_curved", o);
    REQUIRE(fx);
    Garment g = fx->garment;
    const Garment before = g;
    SeamSides sides = sidesFromOp(g, fx->construction.ops[0]);
    const int ka = sides.a[0].segments, kb = sides.b[0].segments;
    REQUIRE(ka != kb);
    const auto r = resampleSeam(g, sides);
    REQUIRE(r.status.ok());
    const auto& c = r.correspondence;
    CHECK(c.segments() == ka + r.insertedA);
    CHECK(c.segments() == kb + r.insertedB);
    CHECK(c.segments() >= std::max(ka, kb));
    CHECK(r.insertedA > 0);
    CHECK(r.insertedB > 0);
    CHECK(c.asymmetry > 0.03);
    CHECK(c.asymmetry < 0.07);
    CHECK(c.length3dA == Approx(c.length3dB).epsilon(1e-3));
    CHECK(r.maxMove3d < 0.1 * o.edgeLength);
    checkMatched(before, g, c);
    // The pairing follows the common parameter: partners sit at nearly the same fraction.
    for (int k = 0; k <= c.segments(); ++k) CHECK(std::abs(c.a[k].t - (1.0 - c.b[c.partnerOfA(k)].t)) < 0.02);
    // Now sewn through shared world ids: detection sees the whole seam.
    Garment d = g;
    detectSeams(d);
    REQUIRE(d.seams.size() == 1);
    CHECK(d.seams[0].a.segments == c.segments());
  }
}

TEST_CASE("correspondence: self seam of the tube, with extra vertices on one side", "[correspondence]") {
  Garment g = makeTube();
  REQUIRE(g.seams.size() == 1);
  SeamSides sides = sidesOf(g.seams[0]);
  const int k0 = sides.a[0].segments;
  splitSomeEdges(g, sides.b[0], {&sides.a[0], &g.seams[0].a, &g.seams[0].b}, 2, 0.37);
  REQUIRE(sides.b[0].segments > k0);
  REQUIRE(sides.a[0].segments == k0);
  const Garment before = g;
  const auto r = resampleSeam(g, sides);
  REQUIRE(r.status.ok());
  CHECK(r.insertedA == sides.b[0].segments - k0);
  CHECK(r.insertedB == 0);
  CHECK(r.correspondence.segments() == sides.a[0].segments);
  CHECK(r.correspondence.asymmetry < 1e-12);
  checkMatched(before, g, r.correspondence);
  Garment d = g;
  detectSeams(d);
  REQUIRE(d.seams.size() == 1);
  CHECK(d.seams[0].a.segments == r.correspondence.segments());
}

TEST_CASE("correspondence: T shape seam 2 with a two-chunk side, other seams stay valid",
          "[correspondence]") {
  for (FixtureShape shape : kShapes) {
    INFO(int(shape));
    FixtureOptions o;
    o.shape = shape;
    auto fx = buildFixture("t_shape", o);
    REQUIRE(fx);
    Garment g = fx->garment;
    std::vector<SeamSides> seams = {sidesFromOp(g, fx->construction.ops[0]), sidesFromOp(g, fx->construction.ops[1])};
    REQUIRE(seams[1].a.size() == 2);
    // Give the stem's side extra vertices, one right next to the A|B junction's neighbour.
    splitSomeEdges(g, seams[1].b[0], {&seams[0].a[0], &seams[0].b[0], &seams[1].a[0], &seams[1].a[1]}, 1, 0.5);
    const std::vector<int> seam1A = rangeVertices(g.pieces[seams[0].a[0].piece], seams[0].a[0]);
    const std::vector<int> seam1B = rangeVertices(g.pieces[seams[0].b[0].piece], seams[0].b[0]);
    const Garment before = g;
    const auto r = resampleAllSeams(g, seams);
    REQUIRE(r.status.ok());
    REQUIRE(r.seams.size() == 2);
    CHECK(r.seams[0].insertedA + r.seams[0].insertedB == 0);
    CHECK(r.seams[1].insertedA == seams[1].b[0].segments / 2);
    checkMatched(before, g, r.seams[0].correspondence);
    checkMatched(before, g, r.seams[1].correspondence);
    // Seam 1's ranges were shifted by the insertions on A's and B's loops: same vertices.
    CHECK(rangeVertices(g.pieces[seams[0].a[0].piece], seams[0].a[0]) == seam1A);
    CHECK(rangeVertices(g.pieces[seams[0].b[0].piece], seams[0].b[0]) == seam1B);
    // The junction point lists both chunks' vertices.
    const auto& c = r.seams[1].correspondence;
    int junctions = 0;
    for (const auto& p : c.a)
      if (p.joinVertex >= 0) {
        ++junctions;
        CHECK(p.joinPiece != p.piece);
        CHECK((g.pieces[p.joinPiece].mesh.point(VertexHandle(p.joinVertex)) - g.pieces[p.piece].mesh.point(VertexHandle(p.vertex))).norm() == 0.0);
      }
    CHECK(junctions == 1);
    // Every seam of the garment is still found whole.
    Garment d = g;
    detectSeams(d);
    CHECK(d.seams.size() == 3);
  }
}

TEST_CASE("correspondence: collar cyclic seam (whole neck loop) after refining the neck", "[correspondence]") {
  Garment g = makeCollar();
  auto fx = buildFixture("collar", {});
  REQUIRE(fx);
  std::vector<SeamSides> seams = {sidesFromOp(g, fx->construction.ops[0]), sidesFromOp(g, fx->construction.ops[2])};
  const int neckBefore = seams[1].b[0].segments;
  splitSomeEdges(g, seams[1].b[0], {&seams[0].a[0], &seams[0].b[0], &seams[1].a[0]}, 3, 0.6);
  const Garment before = g;
  const auto r = resampleAllSeams(g, seams);
  REQUIRE(r.status.ok());
  CHECK(r.seams[1].insertedA == seams[1].b[0].segments - neckBefore);
  CHECK(seams[1].b[0].segments == static_cast<int>(g.pieces[seams[1].b[0].piece].boundary[seams[1].b[0].loop].vertices.size()));
  checkMatched(before, g, r.seams[0].correspondence);
  checkMatched(before, g, r.seams[1].correspondence);
}

TEST_CASE("correspondence: scale robustness (x1e-3, x1e3)", "[correspondence]") {
  auto run = [](double scale) {
    FixtureOptions o;
    o.shape = FixtureShape::SphereCap;
    o.conformingSeams = false;
    o.scale = scale;
    auto fx = buildFixture("asymmetric_curved", o);
    Garment g = fx->garment;
    const Garment before = g;
    SeamSides sides = sidesFromOp(g, fx->construction.ops[0]);
    auto r = resampleSeam(g, sides);
    REQUIRE(r.status.ok());
    checkMatched(before, g, r.correspondence);
    return r;
  };
  const auto ref = run(1.0);
  for (double s : {1e-3, 1e3}) {
    const auto r = run(s);
    CHECK(r.insertedA == ref.insertedA);
    CHECK(r.insertedB == ref.insertedB);
    CHECK(r.snapped == ref.snapped);
    CHECK(r.correspondence.asymmetry == Approx(ref.correspondence.asymmetry).epsilon(1e-9));
    CHECK(r.maxMove3d / s == Approx(ref.maxMove3d).epsilon(1e-6).margin(1e-12));
    for (size_t k = 0; k < r.correspondence.a.size(); ++k)
      CHECK(r.correspondence.a[k].t == Approx(ref.correspondence.a[k].t).margin(1e-12));
  }
}

TEST_CASE("correspondence: bad sides fail cleanly and leave the garment untouched", "[correspondence]") {
  Garment g = makeTwoPanels();
  REQUIRE(g.seams.size() == 1);
  const Garment before = g;
  SECTION("a loop that does not exist") {
    SeamSides s = sidesOf(g.seams[0]);
    s.a[0].loop = 7;
    const SeamSides keep = s;
    const auto r = resampleSeam(g, s);
    CHECK(r.status.code == ExitCode::BadInput);
    CHECK(r.status.message.find("loop") != std::string::npos);
    CHECK(s.a[0] == keep.a[0]);
  }
  SECTION("sides that do not meet in 3D") {
    SeamSides s = sidesOf(g.seams[0]);
    // Side B: panel B's opposite (right) edge, 200 mm away.
    const Piece& pb = g.pieces[s.b[0].piece];
    const int n = static_cast<int>(pb.boundary[s.b[0].loop].vertices.size());
    s.b[0].start = (s.b[0].start + s.b[0].segments + 20) % n;
    const auto r = resampleSeam(g, s);
    CHECK(r.status.code == ExitCode::BadInput);
    CHECK(r.status.message.find("do not meet in 3D") != std::string::npos);
  }
  SECTION("an empty side") {
    SeamSides s;
    s.a = {g.seams[0].a};
    const auto r = resampleSeam(g, s);
    CHECK(r.status.code == ExitCode::BadInput);
  }
  for (size_t i = 0; i < g.pieces.size(); ++i) {
    REQUIRE(g.pieces[i].mesh.n_vertices() == before.pieces[i].mesh.n_vertices());
    REQUIRE(g.pieces[i].boundary[0].vertices == before.pieces[i].boundary[0].vertices);
  }
  CHECK(g.seams[0].a == before.seams[0].a);
}

TEST_CASE("correspondence: resampleAllSeams is all or nothing", "[correspondence]") {
  FixtureOptions o;
  o.conformingSeams = false;
  auto fx = buildFixture("asymmetric_curved", o);
  Garment g = fx->garment;
  std::vector<SeamSides> seams = {sidesFromOp(g, fx->construction.ops[0]), sidesOf(DetectedSeam{})};
  const Garment before = g;
  const auto keep = seams;
  const auto r = resampleAllSeams(g, seams);
  CHECK(r.status.code == ExitCode::BadInput);
  CHECK(r.status.message.rfind("seam 1: ", 0) == 0);
  for (size_t i = 0; i < g.pieces.size(); ++i) CHECK(g.pieces[i].mesh.n_vertices() == before.pieces[i].mesh.n_vertices());
  CHECK(seams[0].a == keep[0].a);
  CHECK(seams[0].b == keep[0].b);
}

TEST_CASE("correspondence: shiftRange follows an insertion, wrapping ranges included", "[correspondence]") {
  const LoopInsertion at5{0, 0, 5, 10};
  BoundaryRange before{0, 0, 1, 3};  // edges 1..3
  shiftRange(before, at5);
  CHECK(before == BoundaryRange{0, 0, 1, 3});
  BoundaryRange covering{0, 0, 4, 3};  // edges 4..6
  shiftRange(covering, at5);
  CHECK(covering == BoundaryRange{0, 0, 4, 4});
  BoundaryRange after{0, 0, 6, 2};
  shiftRange(after, at5);
  CHECK(after == BoundaryRange{0, 0, 7, 2});
  BoundaryRange wrapping{0, 0, 8, 4};  // edges 8, 9, 0, 1
  shiftRange(wrapping, LoopInsertion{0, 0, 0, 10});
  CHECK(wrapping == BoundaryRange{0, 0, 9, 5});
  BoundaryRange whole{0, 0, 3, 10};
  shiftRange(whole, at5);
  CHECK(whole == BoundaryRange{0, 0, 3, 11});
  BoundaryRange otherLoop{0, 1, 6, 2};
  shiftRange(otherLoop, at5);
  CHECK(otherLoop == BoundaryRange{0, 1, 6, 2});
}

TEST_CASE("correspondence: measureCorrespondence reports lengths and refuses unmatched sides",
          "[correspondence]") {
  auto fx = buildFixture("asymmetric_curved", {});
  const Garment& g = fx->garment;
  const auto m = measureCorrespondence(g, sidesOf(g.seams[0]));
  REQUIRE(m.status.ok());
  CHECK(m.correspondence.asymmetry > 0.03);
  CHECK(m.correspondence.length3dA == Approx(m.correspondence.length3dB));
  FixtureOptions o;
  o.conformingSeams = false;
  auto nc = buildFixture("asymmetric_curved", o);
  CHECK(measureCorrespondence(nc->garment, sidesFromOp(nc->garment, nc->construction.ops[0])).status.code ==
        ExitCode::BadInput);
}

TEST_CASE("correspondence: a closed side may start anywhere on its loop", "[correspondence]") {
  auto fx = buildFixture("collar", {});
  REQUIRE(fx);
  Garment g = fx->garment;
  SeamSides s = sidesFromOp(g, fx->construction.ops[2]);
  const int n = s.b[0].segments;
  const int start0 = s.b[0].start;
  s.b[0].start = (s.b[0].start + 7) % n;  // the neck loop, started elsewhere
  const Garment before = g;
  const auto m = measureCorrespondence(g, s);
  REQUIRE(m.status.ok());
  const auto r = resampleSeam(g, s);
  REQUIRE(r.status.ok());
  CHECK(r.insertedA + r.insertedB == 0);
  CHECK(s.b[0].start == start0);
  checkMatched(before, g, r.correspondence);
}

TEST_CASE("correspondence: sides given the same way round fail as not meeting", "[correspondence]") {
  Garment g = makeTwoPanels();
  SeamSides s = sidesOf(g.seams[0]);
  // Side B given the same way round as side A (here: A itself): A's start would have to
  // meet B's end, 300 mm away.
  s.b = s.a;
  const Garment before = g;
  const auto r = resampleSeam(g, s);
  CHECK(r.status.code == ExitCode::BadInput);
  CHECK(g.pieces[0].mesh.n_vertices() == before.pieces[0].mesh.n_vertices());
}

TEST_CASE("correspondence: real GarmentCode skirt, one side refined, all seams resampled", "[correspondence]") {
  auto rr = io::readGarment(std::string(TRUESEAMS_SHARED_DATA_DIR) + "/garmentcode-skirt/skirt_maya_coords_sim.obj");
  REQUIRE(rr.status.ok());
  Garment g = rr.garment;
  REQUIRE(g.seams.size() == 2);
  std::vector<SeamSides> seams = sidesOf(g);
  const int k0 = seams[0].a[0].segments;
  splitSomeEdges(g, seams[0].b[0], {&seams[0].a[0], &seams[1].a[0], &seams[1].b[0], &g.seams[0].a, &g.seams[0].b,
                                    &g.seams[1].a, &g.seams[1].b}, 2, 0.45);
  const Garment before = g;
  const auto r = resampleAllSeams(g, seams);
  REQUIRE(r.status.ok());
  CHECK(r.seams[0].insertedA == seams[0].b[0].segments - k0);
  CHECK(r.seams[0].insertedB == 0);
  CHECK(r.seams[1].insertedA + r.seams[1].insertedB == 0);
  for (const auto& s : r.seams) {
    checkMatched(before, g, s.correspondence);
    CHECK(s.correspondence.asymmetry < 1e-9);  // GarmentCode sews equal lengths
  }
  Garment d = g;
  detectSeams(d);
  CHECK(d.seams.size() == 2);
}
