#include <catch2/catch.hpp>

#include <Eigen/Dense>
#include <climits>
#include <cstdio>
#include <random>

#include "lift/lift_test_support.h"
#include "trueseams/fixtures/fixtures.h"
#include "trueseams/lift/normal_field.h"
#include "trueseams/lift/support_refinement.h"

using namespace trueseams;
using namespace trueseams::lift;
using namespace lifttest;

namespace {

const double kThickness = 0.5;  // mm

std::vector<double> layerHeights() {
  std::vector<double> h = {0};
  for (int k = 1; k <= 4; ++k) {
    h.push_back(k * kThickness);
    h.push_back(-k * kThickness);
  }
  return h;
}

/// Singular values (min, max) of the affine map from a triangle's pattern corners to its
/// world corners: the input's own 3D/2D stretch on that triangle.
std::pair<double, double> stretch(const std::array<Vec2d, 3>& p, const std::array<Vec3d, 3>& q) {
  Eigen::Matrix2d E;
  E << p[1][0] - p[0][0], p[2][0] - p[0][0], p[1][1] - p[0][1], p[2][1] - p[0][1];
  Eigen::Matrix<double, 3, 2> F;
  for (int r = 0; r < 3; ++r) {
    F(r, 0) = q[1][r] - q[0][r];
    F(r, 1) = q[2][r] - q[0][r];
  }
  const Eigen::Matrix<double, 3, 2> J = F * E.inverse();
  Eigen::JacobiSVD<Eigen::Matrix<double, 3, 2>> svd(J);
  return {svd.singularValues()[1], svd.singularValues()[0]};
}

/// For every surface triangle, lattice nodes at height h lifted on that triangle; checks
/// each lattice edge's world/pattern length ratio against [lo·σmin, hi·σmax] of the
/// triangle. Returns the number of edges checked.
int checkLatticeLengths(const SeamedSurface& s, const std::vector<Vec3d>& normals, double h, int n,
                        double lo, double hi) {
  int checked = 0;
  for (size_t t = 0; t < s.triangles.size(); ++t) {
    std::vector<FabricNodeSupport> nodes;
    std::vector<Vec2d> uv;
    std::vector<std::array<int, 2>> ab;
    for (int a = 0; a <= n; ++a)
      for (int b = 0; a + b <= n; ++b) {
        FabricNodeSupport fn{s.trianglePiece[t], s.triangleFace[t], {double(a) / n, double(b) / n,
                                                                     double(n - a - b) / n}, h};
        nodes.push_back(fn);
        uv.push_back(supportPatternPosition(s, fn));
        ab.push_back({a, b});
      }
    const auto r = liftNodes(s, normals, nodes);
    REQUIRE(r.status.ok());
    const auto sv = stretch(s.patternCorners[t], {s.points[s.triangles[t][0]], s.points[s.triangles[t][1]],
                                                  s.points[s.triangles[t][2]]});
    for (size_t i = 0; i < nodes.size(); ++i)
      for (size_t j = i + 1; j < nodes.size(); ++j) {
        const int da = ab[j][0] - ab[i][0], db = ab[j][1] - ab[i][1];
        const bool neighbours = (std::abs(da) + std::abs(db) == 1) || (da == 1 && db == -1) ||
                                (da == -1 && db == 1);
        if (!neighbours) continue;
        const double ratio = (r.positions[i] - r.positions[j]).norm() / (uv[i] - uv[j]).norm();
        CHECK(ratio >= lo * sv.first * (1 - 1e-9));
        CHECK(ratio <= hi * sv.second * (1 + 1e-9));
        ++checked;
      }
  }
  return checked;
}

}  // namespace

TEST_CASE("a node at h = 0 lands exactly on the surface", "[lift]") {
  Garment g = twoPanels(4, 4, 3, 10.0, cylinder(30.0));
  SeamedSurface s = buildSeamedSurface(g);
  const auto normals = averagedVertexNormals(s);
  std::vector<FabricNodeSupport> nodes;
  for (size_t t = 0; t < s.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      FabricNodeSupport n{s.trianglePiece[t], s.triangleFace[t], {0, 0, 0}, 0.0};
      n.bary[k] = 1;
      nodes.push_back(n);
    }
  nodes.push_back({1, 5, {0.2, 0.3, 0.5}, 0.0});
  const auto r = liftNodes(s, normals, nodes);
  REQUIRE(r.status.ok());
  for (size_t t = 0; t < s.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) CHECK(r.positions[3 * t + k] == s.points[s.triangles[t][k]]);
  const auto& tri = s.triangles[s.triangleOf(1, 5)];
  const Vec3d expect = 0.2 * s.points[tri[0]] + 0.3 * s.points[tri[1]] + 0.5 * s.points[tri[2]];
  CHECK((r.positions.back() - expect).norm() == 0.0);
  // Seam vertices are merged: 5 + 5 columns share one, 4 rows -> 4 merged vertices.
  CHECK(s.points.size() == size_t(2 * 5 * 4 - 4));
  // And at h the node moves by exactly |h| along a unit direction.
  nodes.back().h = 1.5;
  const auto r2 = liftNodes(s, normals, nodes);
  CHECK((r2.positions.back() - expect).norm() == Approx(1.5));
}

TEST_CASE("the lift keeps pattern lengths within the input's own stretch", "[lift]") {
  for (double k : {1.0, 1e-3, 1e3}) {
    CAPTURE(k);
    FixtureOptions fo;
    fo.shape = FixtureShape::SphereCap;
    fo.edgeLength = 25.0;
    fo.scale = k;
    auto g = makeFixture("asymmetric_curved", fo);
    REQUIRE(g);
    SeamedSurface s = buildSeamedSurface(*g);
    const auto normals = averagedVertexNormals(s);
    // h = 0: the lift is the triangle's affine map, so every length ratio lies between the
    // triangle's singular values.
    CHECK(checkLatticeLengths(s, normals, 0.0, 4, 1.0, 1.0) > 1000);
  }
  // h != 0 on a cylinder of radius R: lengths across the axis grow by (R + h)/R.
  const double R = 40.0;
  Garment g = twoPanels(6, 6, 4, 8.0, cylinder(R));
  SeamedSurface s = buildSeamedSurface(g);
  const auto problem = prepareNormalField(s, std::vector<double>(s.triangles.size(), 2.0));
  const auto field = solveNormalField(problem, s);
  REQUIRE(field.status.ok());
  for (double h : {-2.0, -0.5, 0.5, 2.0}) {
    CAPTURE(h);
    const double slack = 1.1 * std::abs(h) / R;
    CHECK(checkLatticeLengths(s, field.normals, h, 3, 1 - slack, 1 + slack) > 500);
  }
}

TEST_CASE("triangle heights come from the nodes each triangle supports", "[lift]") {
  Garment g = twoPanels(2, 2, 2, 10.0, cylinder(30.0));
  SeamedSurface s = buildSeamedSurface(g);
  std::vector<FabricNodeSupport> nodes = {{0, 1, {0.2, 0.3, 0.5}, -1.5}, {0, 1, {0.5, 0.3, 0.2}, 0.5},
                                          {1, 3, {1, 0, 0}, 2.0}, {1, 99, {1, 0, 0}, 9.0}};
  const auto h = triangleMaxHeights(s, nodes);
  REQUIRE(h.size() == s.triangles.size());
  for (size_t t = 0; t < h.size(); ++t) {
    if (int(t) == s.triangleOf(0, 1)) CHECK(h[t] == 1.5);
    else if (int(t) == s.triangleOf(1, 3)) CHECK(h[t] == 2.0);
    else CHECK(h[t] == 0.0);
  }
}

TEST_CASE("the lift rejects bad supports with the node's index and no output", "[lift]") {
  Garment g = twoPanels(2, 2, 2, 10.0, cylinder(30.0));
  SeamedSurface s = buildSeamedSurface(g);
  const auto normals = averagedVertexNormals(s);
  std::vector<FabricNodeSupport> nodes(3, FabricNodeSupport{0, 0, {0.2, 0.3, 0.5}, 1.0});
  nodes[2].face = 99;
  auto r = liftNodes(s, normals, nodes);
  CHECK(r.status.code == ExitCode::BadInput);
  CHECK(r.status.message.find("node 2") != std::string::npos);
  CHECK(r.positions.empty());
  nodes[2] = {5, 0, {1, 0, 0}, 0};
  CHECK(liftNodes(s, normals, nodes).status.code == ExitCode::BadInput);
  nodes[2] = {0, 0, {std::nan(""), 0, 0}, 0};
  CHECK(liftNodes(s, normals, nodes).status.code == ExitCode::BadInput);
}

TEST_CASE("refined fixtures lifted at +-k thickness give intersection-free layers", "[lift]") {
  const auto heights = layerHeights();
  struct Case {
    std::string name;
    FixtureShape shape;
    double radius;
  };
  const std::vector<Case> cases = {{"two_panels", FixtureShape::Cylinder, 80.0},
                                   {"t_shape", FixtureShape::SphereCap, 0.0},
                                   {"tube", FixtureShape::Cylinder, 0.0},
                                   {"asymmetric_curved", FixtureShape::SphereCap, 0.0},
                                   {"collar", FixtureShape::Flat, 0.0}};
  int naiveFailures = 0;
  for (const auto& c : cases) {
    CAPTURE(c.name);
    FixtureOptions fo;
    fo.shape = c.shape;
    fo.radius = c.radius;
    fo.edgeLength = 25.0;
    auto g = makeFixture(c.name, fo);
    REQUIRE(g);
    std::vector<RefinementBand> bands;
    for (const auto& sm : g->seams) {
      bands.push_back({sm.a, 6.0});
      bands.push_back({sm.b, 6.0});
    }
    SupportRefinementOptions ro;
    ro.targetEdgeLength = 3.0;
    const auto rr = refineSupports(*g, bands, ro);
    REQUIRE(rr.status.ok());
    SeamedSurface s = buildSeamedSurface(*g);
    const auto problem = prepareNormalField(s, std::vector<double>(s.triangles.size(), 4 * kThickness));
    const auto field = solveNormalField(problem, s);
    INFO(field.status.message);
    REQUIRE(field.status.ok());
    CHECK(field.worstViolation <= 1e-4);
    const bool naive = liftedLayersIntersect(s, averagedVertexNormals(s), heights, 1);
    // The collar's neck seam stands at 90° on the yoke: refined to 3 mm along the edge
    // curves (support_refinement.h) its crease is still too tight for the naive field.
    if (c.name != "collar") naiveFailures += naive;
    CHECK_FALSE(liftedLayersIntersect(s, field.normals, heights, 1));
    std::printf("[lift] %s: %zu surface triangles, %d unknowns, %d constraints, %d violated by N-bar, "
                "%d active, worst %.1e rad, naive layers %s\n",
                c.name.c_str(), s.triangles.size(), field.unknowns, field.constraints,
                field.violatedByReference, field.activeConstraints, field.worstViolation,
                naive ? "INTERSECT" : "clear");
  }
  CHECK(naiveFailures == 0);  // elsewhere at 3 mm the naive field passes; see the next case
}

TEST_CASE("collar refined to 1 mm at its neck seam: naive offsets cross, optimised do not", "[lift]") {
  // The collar stands at 90 degrees on the yoke. Refined linearly to the paper's 1 mm (the
  // input's crease kept crisp, as a fine simulation would drape it), the neck seam is a
  // fold far tighter than 4 x thickness: the naive layers cross there. (The default
  // normal-curve midpoints round the crease a little; linear ones keep this test about
  // the crease the drape has.) Scaled to 0.3 to keep the test fast.
  FixtureOptions fo;
  fo.edgeLength = 25.0;
  fo.scale = 0.3;
  auto g = makeFixture("collar", fo);
  REQUIRE(g);
  std::vector<RefinementBand> bands;
  for (const auto& sm : g->seams)
    if (sm.a.piece != sm.b.piece) {  // the neck seam only
      bands.push_back({sm.a, 4.0});
      bands.push_back({sm.b, 4.0});
    }
  REQUIRE(bands.size() == 2);
  SupportRefinementOptions ro;
  ro.targetEdgeLength = 1.0;
  ro.smooth = false;
  const auto rr = refineSupports(*g, bands, ro);
  REQUIRE(rr.status.ok());
  SeamedSurface s = buildSeamedSurface(*g);
  const auto problem = prepareNormalField(s, std::vector<double>(s.triangles.size(), 4 * kThickness));
  const auto field = solveNormalField(problem, s);
  INFO(field.status.message);
  REQUIRE(field.status.ok());
  CHECK(field.violatedByReference > 0);
  CHECK(field.worstViolation <= 1e-4);
  const auto heights = layerHeights();
  CHECK(liftedLayersIntersect(s, averagedVertexNormals(s), heights, 1));
  CHECK_FALSE(liftedLayersIntersect(s, field.normals, heights, 1));
  std::printf("[lift] collar at 1 mm: %zu triangles, %d unknowns, %d constraints, %d violated by N-bar "
              "(worst %.2f rad), %d active, worst %.1e rad, %d iterations, %d evaluations, %.2f s\n",
              s.triangles.size(), field.unknowns, field.constraints, field.violatedByReference,
              field.worstReferenceViolation, field.activeConstraints, field.worstViolation,
              field.iterations, field.evaluations, field.seconds);
}

TEST_CASE("the seamed surface merges seam vertices and their normals, frames update in place", "[lift]") {
  const double R = 40.0;
  Garment g = twoPanels(5, 5, 3, 10.0, cylinder(R));
  SeamedSurface s = buildSeamedSurface(g);
  const auto normals = averagedVertexNormals(s);
  // Seam vertices: one surface vertex for both pieces, normal ~ the cylinder's radial
  // direction; a single piece alone would tilt it by about half a facet angle.
  Garment alone;
  alone.pieces.push_back(g.pieces[0]);
  SeamedSurface sa = buildSeamedSurface(alone);
  const auto na = averagedVertexNormals(sa);
  int seamVertices = 0;
  for (auto v : g.pieces[0].mesh.vertices()) {
    const int sv = s.pieceVertex[0][v.idx()];
    if (s.multiplicity[sv] != 2) continue;
    ++seamVertices;
    bool found = false;
    for (auto w : g.pieces[1].mesh.vertices()) found |= s.pieceVertex[1][w.idx()] == sv;
    CHECK(found);
    const Vec3d p = s.points[sv];
    const Vec3d radial = Vec3d(p[0], 0, p[2]).normalized();
    const double merged = std::acos(std::min(1.0, OpenMesh::dot(normals[sv], radial)));
    const double single = std::acos(std::min(1.0, OpenMesh::dot(na[sa.pieceVertex[0][v.idx()]], radial)));
    CHECK(merged < 0.05);  // the alternating diagonals make the fans slightly uneven
    CHECK(single > 0.1);
  }
  CHECK(seamVertices == 4);
  // Next frame: same topology, new positions.
  Garment moved = scaled(g, 1.0);
  for (auto& p : moved.pieces)
    for (auto v : p.mesh.vertices()) p.mesh.point(v) += Vec3d(0, 0, 5.0 + 0.1 * p.mesh.point(v)[1]);
  updateSurfacePositions(s, moved);
  const SeamedSurface fresh = buildSeamedSurface(moved);
  REQUIRE(fresh.points.size() == s.points.size());
  for (size_t i = 0; i < s.points.size(); ++i) CHECK(s.points[i] == fresh.points[i]);
}

TEST_CASE("the seamed surface lists a scattered piece's triangles along its pattern, the same for every drape", "[lift]") {
  // A 60 x 60 grid piece whose vertices and faces are numbered at random, as a support
  // refinement's splits leave them: the surface still reads nearby points one triangle
  // after another, and maps every face and corner back.
  const int n = 60;
  Piece p;
  p.name = "shuffled";
  std::vector<int> vorder((n + 1) * (n + 1));
  for (size_t i = 0; i < vorder.size(); ++i) vorder[i] = static_cast<int>(i);
  std::mt19937 rng(7);
  std::shuffle(vorder.begin(), vorder.end(), rng);
  std::vector<VertexHandle> at(vorder.size());
  for (int lattice : vorder) {
    const Vec2d q(lattice % (n + 1), lattice / (n + 1));
    at[lattice] = p.addVertex(Vec3d(q[0], q[1], 0.01 * q[0] * q[1]), q);
    p.setWorldId(at[lattice], lattice);
  }
  std::vector<std::array<int, 3>> faces;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int a = j * (n + 1) + i, b = a + 1, c = a + n + 2, d = a + n + 1;
      faces.push_back({a, b, c});
      faces.push_back({a, c, d});
    }
  std::shuffle(faces.begin(), faces.end(), rng);
  for (const auto& f : faces) p.mesh.add_face(at[f[0]], at[f[1]], at[f[2]]);
  Garment g;
  g.pieces.push_back(p);

  const SeamedSurface s = buildSeamedSurface(g);
  REQUIRE(s.points.size() == vorder.size());
  REQUIRE(s.triangles.size() == faces.size());
  double span = 0, pieceSpan = 0;
  for (auto f : g.pieces[0].mesh.faces()) {
    const int t = s.triangleOf(0, f.idx());
    CHECK(s.trianglePiece[t] == 0);
    CHECK(s.triangleFace[t] == f.idx());
    int k = 0, lo = INT_MAX, hi = INT_MIN, plo = INT_MAX, phi = INT_MIN;
    for (auto v : g.pieces[0].mesh.fv_range(f)) {
      CHECK(s.triangles[t][k] == s.pieceVertex[0][v.idx()]);
      CHECK(s.patternCorners[t][k] == g.pieces[0].pattern(v));
      CHECK(s.points[s.triangles[t][k]] == g.pieces[0].mesh.point(v));
      lo = std::min(lo, s.triangles[t][k]), hi = std::max(hi, s.triangles[t][k]);
      plo = std::min(plo, v.idx()), phi = std::max(phi, v.idx());
      ++k;
    }
    span += hi - lo;
    pieceSpan += phi - plo;
  }
  span /= double(faces.size());
  pieceSpan /= double(faces.size());
  CAPTURE(span, pieceSpan);
  CHECK(pieceSpan > 1000);  // the piece's own numbering: a third of its vertices apart
  CHECK(span < 2 * (n + 1));  // along the Morton curve: about a row of the grid (61.7)

  // Another drape of the same piece: the same order.
  Garment moved = g;
  for (auto v : moved.pieces[0].mesh.vertices()) moved.pieces[0].mesh.point(v) += Vec3d(0, 0, 3.0 * moved.pieces[0].pattern(v)[0]);
  const SeamedSurface m = buildSeamedSurface(moved);
  CHECK(m.triangles == s.triangles);
  CHECK(m.pieceVertex == s.pieceVertex);
  CHECK(m.pieceTriangle == s.pieceTriangle);
}

TEST_CASE("the reference normals do not change when a face around a vertex is split, at any scale", "[lift]") {
  // A cone: apex over a quadrilateral, four faces of different sizes (an armpit's faces
  // turn more than this; the point is the weighting). Splitting the edge from the apex to
  // the far corner, as the support refinement does, halves the two faces the apex keeps
  // there but leaves its angles, so its angle-weighted normal, as they were; an
  // area-weighted one turned by 9.5° here.
  for (const double k : {1e-3, 1.0, 1e3}) {
    CAPTURE(k);
    SeamedSurface s;
    s.points = {k * Vec3d(0, 0, 1), k * Vec3d(4, 0, 0), k * Vec3d(0, 1, 0), k * Vec3d(-1, 0, 0), k * Vec3d(0, -1, 0)};
    s.triangles = {{{0, 1, 2}}, {{0, 2, 3}}, {{0, 3, 4}}, {{0, 4, 1}}};
    const Vec3d before = averagedVertexNormals(s)[0];
    s.points.push_back(k * Vec3d(2, 0, 0.5));  // midpoint of edge 0-1
    s.triangles[0] = {{0, 5, 2}};
    s.triangles[3] = {{0, 4, 5}};
    s.triangles.push_back({{5, 1, 2}});
    s.triangles.push_back({{5, 4, 1}});
    const Vec3d after = averagedVertexNormals(s)[0];
    CHECK((after - before).norm() < 1e-12);
    CHECK(before[2] > 0.5);  // it still points out of the cone
  }
}
