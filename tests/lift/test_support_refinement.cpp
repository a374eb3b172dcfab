#include <catch2/catch.hpp>

#include <cstdio>
#include <set>

#include "fixtures/read_exported.h"
#include "lift/lift_test_support.h"
#include "trueseams/fixtures/fixtures.h"
#include "trueseams/fixtures/shirt.h"
#include "trueseams/lift/support_refinement.h"

using namespace trueseams;
using namespace trueseams::lift;
using namespace lifttest;

namespace {

double segDist(const Vec2d& p, const Vec2d& a, const Vec2d& b) {
  const Vec2d ab = b - a;
  double t = OpenMesh::dot(p - a, ab) / std::max(ab.sqrnorm(), 1e-300);
  t = std::max(0.0, std::min(1.0, t));
  return (p - (a + t * ab)).norm();
}

/// Pattern distance from point p to the range's polyline.
double rangeDistance(const Piece& piece, const BoundaryRange& r, const Vec2d& p) {
  const auto vs = rangeVertices(piece, r);
  double d = 1e300;
  for (size_t k = 0; k + 1 < vs.size(); ++k) d = std::min(d, segDist(p, piece.pattern(vs[k]), piece.pattern(vs[k + 1])));
  return d;
}

std::vector<RefinementBand> seamBands(const Garment& g, double distance) {
  std::vector<RefinementBand> bands;
  for (const auto& s : g.seams) {
    bands.push_back({s.a, distance});
    bands.push_back({s.b, distance});
  }
  return bands;
}

double maxEdge(const Piece& p) {
  double m = 0;
  for (auto e : p.mesh.edges()) {
    const auto h = p.mesh.halfedge_handle(e, 0);
    const auto a = p.mesh.from_vertex_handle(h), b = p.mesh.to_vertex_handle(h);
    m = std::max({m, (p.pattern(a) - p.pattern(b)).norm(), (p.mesh.point(a) - p.mesh.point(b)).norm()});
  }
  return m;
}

void checkSeamsConforming(const Garment& g) {
  for (const auto& s : g.seams) {
    const auto va = rangeVertices(g.pieces[s.a.piece], s.a);
    const auto vb = rangeVertices(g.pieces[s.b.piece], s.b);
    REQUIRE(va.size() == vb.size());
    for (size_t k = 0; k < va.size(); ++k) {
      const auto& pa = g.pieces[s.a.piece];
      const auto& pb = g.pieces[s.b.piece];
      const VertexHandle a(va[k]), b(vb[vb.size() - 1 - k]);
      CHECK(pa.worldId(a) == pb.worldId(b));
      CHECK((pa.mesh.point(a) - pb.mesh.point(b)).norm() <= 1e-9 * (1 + pa.mesh.point(a).norm()));
    }
  }
}

}  // namespace

TEST_CASE("support refinement: band edges at target, far region untouched, area exact, seams conform",
          "[lift]") {
  for (double k : {1.0, 1e-3, 1e3}) {
    CAPTURE(k);
    const Garment in = scaled(twoPanels(10, 10, 8, 10.0, cylinder(40.0)), k);
    REQUIRE(in.seams.size() == 1);
    Garment g = in;
    const double distance = 5.0 * k, target = 1.0 * k;
    SupportRefinementOptions o;
    o.targetEdgeLength = target;
    const auto bands = seamBands(in, distance);
    const auto r = refineSupports(g, bands, o);
    INFO(r.status.message);
    REQUIRE(r.status.ok());
    CHECK(r.verticesAfter > 4 * r.verticesBefore);
    CHECK(r.maxBandEdgeLength <= target);
    CHECK(r.maxBandEdgeLength > 0.5 * target);  // measured over the band's edges, not none
    CHECK(r.minAngleDegrees > 10);

    // Seams: still one, same vertex count and world ids on both sides.
    REQUIRE(g.seams.size() == 1);
    checkSeamsConforming(g);
    const auto& s = g.seams[0];
    CHECK(s.a.segments == s.b.segments);
    CHECK(s.a.segments >= 80);  // 80 mm of seam at <= 1 mm
    REQUIRE(r.refinedBands.size() == 2);
    CHECK(r.refinedBands[0].segments == s.a.segments);

    for (size_t p = 0; p < in.pieces.size(); ++p) {
      const Piece& before = in.pieces[p];
      const Piece& after = g.pieces[p];
      // Pattern space stays the flat pattern: same area, exactly up to rounding.
      CHECK(after.patternArea() == Approx(before.patternArea()).epsilon(1e-12));
      // Old vertices keep index and both positions.
      for (auto v : before.mesh.vertices()) {
        CHECK(after.pattern(v) == before.pattern(v));
        CHECK(after.mesh.point(v) == before.mesh.point(v));
      }
      // Independently of the result's bookkeeping: every edge that comes within the band
      // (tested at its end points and midpoint) is no longer than the target.
      const BoundaryRange& range = p == size_t(bands[0].range.piece) ? r.refinedBands[0] : r.refinedBands[1];
      for (auto e : after.mesh.edges()) {
        const auto h = after.mesh.halfedge_handle(e, 0);
        const auto a = after.mesh.from_vertex_handle(h), b = after.mesh.to_vertex_handle(h);
        const Vec2d mid = 0.5 * (after.pattern(a) + after.pattern(b));
        const double d = std::min({rangeDistance(after, range, after.pattern(a)),
                                   rangeDistance(after, range, after.pattern(b)),
                                   rangeDistance(after, range, mid)});
        if (d > distance) continue;
        CHECK((after.pattern(a) - after.pattern(b)).norm() <= target * (1 + 1e-12));
        CHECK((after.mesh.point(a) - after.mesh.point(b)).norm() <= target * (1 + 1e-12));
      }
      // Faces far beyond the graded region are the input's own faces.
      const double far = distance + (maxEdge(before) - target) / o.grading + maxEdge(before);
      std::set<std::array<int, 3>> faces;
      for (auto f : after.mesh.faces()) {
        std::array<int, 3> t{};
        int i = 0;
        for (auto v : after.mesh.fv_range(f)) t[i++] = v.idx();
        std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
        faces.insert(t);
      }
      int farFaces = 0;
      const BoundaryRange& oldRange = bands[p == size_t(bands[0].range.piece) ? 0 : 1].range;
      for (auto f : before.mesh.faces()) {
        std::array<int, 3> t{};
        int i = 0;
        double dmin = 1e300;
        for (auto v : before.mesh.fv_range(f)) {
          t[i++] = v.idx();
          dmin = std::min(dmin, rangeDistance(before, oldRange, before.pattern(v)));
        }
        if (dmin <= far) continue;
        ++farFaces;
        std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
        CHECK(faces.count(t) == 1);
      }
      if (k == 1.0) CHECK(farFaces > 0);
    }
    // The input garment object was not touched by a refinement of a copy.
    CHECK(in.pieces[0].mesh.n_vertices() == 99);
  }
}

TEST_CASE("support refinement follows the curved surface (normal-curve edge midpoints)", "[lift]") {
  const double R = 40.0;
  const Garment in = twoPanels(10, 10, 4, 10.0, cylinder(R));
  auto radialError = [&](bool smooth) {
    Garment g = in;
    SupportRefinementOptions o;
    o.smooth = smooth;
    const auto r = refineSupports(g, seamBands(in, 8.0), o);
    REQUIRE(r.status.ok());
    double worst = 0;
    for (const auto& p : g.pieces)
      for (auto v : p.mesh.vertices()) {
        const Vec3d q = p.mesh.point(v);
        worst = std::max(worst, std::abs(std::hypot(q[0], q[2]) - R));
      }
    return worst;
  };
  const double linear = radialError(false), loop = radialError(true);
  CHECK(linear > 0.2);        // chord sag of 10 mm facets on R = 40 is ~0.31 mm
  CHECK(loop < 0.05 * linear);  // measured: 0.0036 mm against 0.31 mm
}

TEST_CASE("support refinement rejects bad bands and leaves the garment untouched", "[lift]") {
  Garment g = twoPanels(4, 4, 4, 10.0, cylinder(40.0));
  const auto nv = g.pieces[0].mesh.n_vertices();
  RefinementBand bad{g.seams[0].a, 5.0};
  bad.range.loop = 7;
  auto r = refineSupports(g, {bad}, {});
  CHECK(r.status.code == ExitCode::BadInput);
  CHECK(r.status.message.find("band 0") != std::string::npos);
  CHECK(g.pieces[0].mesh.n_vertices() == nv);
  SupportRefinementOptions o;
  o.targetEdgeLength = 0;
  r = refineSupports(g, {{g.seams[0].a, 5.0}}, o);
  CHECK(r.status.code == ExitCode::BadInput);
  CHECK(g.pieces[0].mesh.n_vertices() == nv);
}

TEST_CASE("support refinement on the fixtures keeps every seam conforming", "[lift]") {
  for (const auto& name : fixtureNames()) {
    CAPTURE(name);
    FixtureOptions fo;
    fo.shape = FixtureShape::Cylinder;
    fo.edgeLength = 20.0;
    auto g = makeFixture(name, fo);
    REQUIRE(g);
    if (g->seams.empty()) continue;
    std::vector<double> areas;
    for (const auto& p : g->pieces) areas.push_back(p.patternArea());
    const size_t seams = g->seams.size();
    SupportRefinementOptions o;
    o.targetEdgeLength = 2.0;
    const auto r = refineSupports(*g, seamBands(*g, 4.0), o);
    INFO(r.status.message);
    REQUIRE(r.status.ok());
    CHECK(r.maxBandEdgeLength <= 2.0);
    CHECK(r.minAngleDegrees > 5);
    std::printf("[lift] refine %s: %d -> %d triangles, %d rounds, %d splits, min angle %.1f deg, %.3f s\n",
                name.c_str(), r.trianglesBefore, r.trianglesAfter, r.rounds, r.splits,
                r.minAngleDegrees, r.seconds);
    CHECK(g->seams.size() == seams);
    checkSeamsConforming(*g);
    for (size_t p = 0; p < areas.size(); ++p)
      CHECK(g->pieces[p].patternArea() == Approx(areas[p]).epsilon(1e-12));
  }
}

TEST_CASE("support refinement replayed on another drape: the refined garment's own drape bit for bit, "
          "a moved drape on its own edge curves", "[lift]") {
  for (const double s : {1e-3, 1.0, 1e3}) {
    CAPTURE(s);
    const Garment in = scaled(twoPanels(10, 10, 4, 10.0, cylinder(40.0)), s);
    Garment refined = in;
    SupportRefinementOptions o;
    o.targetEdgeLength = 2.0 * s;
    const auto r = refineSupports(refined, seamBands(in, 8.0 * s), o);
    REQUIRE(r.status.ok());
    REQUIRE(r.rounds > 1);  // later rounds' normals depend on the earlier rounds' vertices
    size_t recorded = 0;
    for (const auto& round : r.record.rounds)
      for (const auto& grp : round) recorded += grp.size();
    CHECK(recorded == size_t(r.splits));

    const ReplayedRefinement same = replayRefinement(in, r.record, o);
    REQUIRE(same.status.ok());
    REQUIRE(same.positions.size() == refined.pieces.size());
    for (size_t p = 0; p < refined.pieces.size(); ++p) {
      REQUIRE(same.positions[p].size() == refined.pieces[p].mesh.n_vertices());
      size_t differ = 0;
      for (auto v : refined.pieces[p].mesh.vertices()) differ += same.positions[p][v.idx()] != refined.pieces[p].mesh.point(v);
      CHECK(differ == 0);
    }

    // The same garment on a cylinder of another radius: old vertices where that drape has
    // them, new ones on its curve (as close as refining it directly would put them).
    const double R2 = 60.0;
    const Garment other = scaled(twoPanels(10, 10, 4, 10.0, cylinder(R2)), s);
    const ReplayedRefinement moved = replayRefinement(other, r.record, o);
    REQUIRE(moved.status.ok());
    double worst = 0;
    for (size_t p = 0; p < other.pieces.size(); ++p) {
      for (auto v : other.pieces[p].mesh.vertices()) CHECK(moved.positions[p][v.idx()] == other.pieces[p].mesh.point(v));
      for (const Vec3d& q : moved.positions[p]) worst = std::max(worst, std::abs(std::hypot(q[0], q[2]) - R2 * s));
    }
    CHECK(worst < 0.02 * s);  // the chord sag of 10 mm facets on R = 60 is ~0.21 mm

    // Prepared once, replayed on each drape: the same bits as a replay from scratch.
    const RefinementReplay once = prepareReplay(in, r.record);
    REQUIRE(once.status.ok());
    for (const Garment* drape : {&in, &other}) {
      const ReplayedRefinement a = replayOn(once, *drape, o), b = replayRefinement(*drape, r.record, o);
      REQUIRE(a.status.ok());
      CHECK(a.positions == b.positions);
    }
  }

  // A record made on another garment is refused.
  const Garment small = twoPanels(4, 4, 4, 10.0, cylinder(40.0));
  Garment big = twoPanels(10, 10, 4, 10.0, cylinder(40.0));
  SupportRefinementOptions o;
  o.targetEdgeLength = 2.0;
  const auto r = refineSupports(big, seamBands(big, 8.0), o);
  REQUIRE(r.status.ok());
  const ReplayedRefinement wrong = replayRefinement(small, r.record, o);
  CHECK(wrong.status.code == ExitCode::BadInput);
  CHECK(wrong.positions.empty());
  // And a drape of another garment, for a replay prepared on the right one.
  const Garment bigIn = twoPanels(10, 10, 4, 10.0, cylinder(40.0));
  const ReplayedRefinement other = replayOn(prepareReplay(bigIn, r.record), small, o);
  CHECK(other.status.code == ExitCode::BadInput);
  CHECK(other.positions.empty());
}

namespace {

/// The largest bend (degrees) between two faces of one piece that share an edge: the
/// surface's own turn, seams apart.
double largestBendInPieces(const Garment& g) {
  double worst = 0;
  for (const Piece& p : g.pieces) {
    const TriMesh& m = p.mesh;
    for (auto e : m.edges()) {
      if (m.is_boundary(e)) continue;
      Vec3d n[2];
      bool ok = true;
      for (int k = 0; k < 2; ++k) {
        Vec3d c[3];
        int i = 0;
        for (auto v : m.fv_range(m.face_handle(m.halfedge_handle(e, k)))) c[i++] = m.point(v);
        n[k] = OpenMesh::cross(c[1] - c[0], c[2] - c[0]);
        ok = ok && n[k].norm() > 0;
        if (ok) n[k] /= n[k].norm();
      }
      if (ok) worst = std::max(worst, std::acos(std::max(-1.0, std::min(1.0, double(n[0] | n[1])))) * 180 / M_PI);
    }
  }
  return worst;
}

}  // namespace

TEST_CASE("support refinement at a flat-packed shirt's armpits (cones of the drape) stays as smooth as the input",
          "[lift]") {
  // Around an armpit vertex the drape's faces turn through more than a half sphere; its
  // normal leans 70-80 degrees from some of them. Refining the seams' bands there with
  // each round's normals summed over the facets the last round made bent them further
  // round by round: at 40 and 45 mm two refined faces of one piece met at 94 and 112
  // degrees (the input's largest bends inside a piece are 35 and 41), and the shirts
  // lifted with 177 and 427 crossing pairs. From the edge curves' own normals: 46 and 66.
  for (const double edge : {40.0, 45.0}) {
    CAPTURE(edge);
    ShirtOptions so;
    so.edgeLength = edge;
    Garment g = test::readExported(makeShirt(so));
    const double before = largestBendInPieces(g);
    SupportRefinementOptions o;
    o.targetEdgeLength = 2.0;
    const auto r = refineSupports(g, seamBands(g, 6.0), o);
    REQUIRE(r.status.ok());
    const double after = largestBendInPieces(g);
    std::printf("[lift] shirt at %.0f mm refined: largest bend inside a piece %.1f -> %.1f deg\n", edge, before, after);
    CHECK(after < 80);
  }
}
