#include <catch2/catch.hpp>

#include <cmath>

#include "fabric/fabric_locality.h"
#include "trueseams/allowance/allowance.h"
#include "trueseams/fabric/fabric_mesh.h"
#include "trueseams/fabric/support.h"
#include "trueseams/fixtures/fixtures.h"
#include "trueseams/garment/piece.h"

using namespace trueseams;

namespace {

/// Structural checks every fabric mesh must pass: CCW non-degenerate triangles covering
/// exactly the cut area, every node used, one band label and height per node.
void checkMesh(const FabricMesh& m, double cutArea) {
  REQUIRE(m.status.ok());
  REQUIRE(m.band.size() == m.positions.size());
  REQUIRE(m.height.size() == m.positions.size());
  std::vector<char> used(m.positions.size(), 0);
  double area = 0;
  bool allPositive = true;
  for (const auto& t : m.triangles) {
    const double a = 0.5 * orient2d(m.positions[t[0]], m.positions[t[1]], m.positions[t[2]]);
    allPositive = allPositive && a > 0;
    area += a;
    for (int v : t) used[v] = 1;
  }
  CHECK(allPositive);
  CHECK(area == Approx(cutArea).epsilon(1e-9));
  CHECK(std::all_of(used.begin(), used.end(), [](char u) { return u != 0; }));
}

AllowanceOutline rectOutline(double s, double w) {
  PolygonAllowanceInput in;
  in.polygon = {{0, 0}, {300 * s, 0}, {300 * s, 200 * s}, {0, 200 * s}};
  in.width = {0, w * s, 0, 0};
  return computePolygonAllowance(in);
}

Piece gridPiece(double w, double h, int nx, int ny) {
  Piece p;
  p.name = "grid";
  std::vector<VertexHandle> v;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) {
      const Vec2d q(w * i / nx, h * j / ny);
      v.push_back(p.addVertex(Vec3d(q[0], q[1], 0), q));
    }
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int a = j * (nx + 1) + i;
      p.mesh.add_face(v[a], v[a + 1], v[a + nx + 2]);
      p.mesh.add_face(v[a], v[a + nx + 2], v[a + nx + 1]);
    }
  computeBoundaryLoops(p);
  return p;
}

/// The rectangle `o` (at scale s) meshed with a band of operation 3 along x = 300 s, 10 s
/// wide either side, at resolution s and coarse size 20 s (set in `opt`).
FabricMesh straightBandMesh(const AllowanceOutline& o, double s, FabricMeshOptions& opt) {
  SeamBand b;
  b.operation = 3;
  b.seamLine = {{300 * s, 0}, {300 * s, 200 * s}};
  b.captureInside = 10 * s;
  b.captureOutside = 10 * s;
  opt.resolution = 1 * s;
  opt.coarseSize = 20 * s;
  return meshFabricOutline(o, {b}, opt);
}

/// rectOutline(s, 10) (300 s x 200 s with a 10 s allowance on its right) meshed as
/// straightBandMesh does, its outline and mesh checked (checkMesh).
struct StraightBand {
  AllowanceOutline outline;
  FabricMeshOptions opt;
  FabricMesh mesh;
};
StraightBand checkedStraightBand(double s) {
  StraightBand b;
  b.outline = rectOutline(s, 10);
  REQUIRE(b.outline.status.ok());
  b.mesh = straightBandMesh(b.outline, s, b.opt);
  checkMesh(b.mesh, b.outline.area);
  return b;
}

}  // namespace

TEST_CASE("straight seam band: edges <= resolution in the band, graded outside, node count near reference",
          "[fabric]") {
  for (double s : {1e-3, 1.0, 1e3}) {
    const StraightBand band = checkedStraightBand(s);
    const auto& o = band.outline;
    const auto& opt = band.opt;
    const auto& m = band.mesh;
    const auto st = fabricMeshStats(m);
    CHECK(st.maxBandEdge <= opt.resolution * (1 + 1e-9));
    CHECK(st.maxEdge > 8 * opt.resolution);  // graded, not a uniform fine mesh
    CHECK(st.minAngleDeg > 20);
    // Reference: band 200 x 20 fine, the rest coarse (see referenceNodeCount).
    const double ref = referenceNodeCount(o.area, 200 * 20 * s * s, opt.resolution, opt.coarseSize);
    CHECK(st.nodes < 3 * ref);
    CHECK(st.bandNodes > 0.9 * 2 * 4000 / std::sqrt(3.0));  // at least an equilateral r-mesh's worth
    for (size_t i = 0; i < m.positions.size(); ++i) {
      const double d = std::abs(m.positions[i][0] - 300 * s);
      if (d < 9.99 * s) CHECK(m.band[i] == 3);
      if (d > 10.01 * s) CHECK(m.band[i] == -1);
    }
  }
}

TEST_CASE("curved and cornered seam lines keep band edges <= resolution", "[fabric]") {
  // A half disc whose curved edge is the seam, allowance 8, sharp corners at the diameter.
  std::vector<Vec2d> poly;
  const int n = 48;
  for (int i = 0; i <= n; ++i) poly.emplace_back(100 * std::cos(M_PI * i / n), 100 * std::sin(M_PI * i / n));
  // Exactly on the diameter: sin(π) in doubles is 1.2e-14, which makes the end vertex an ulp
  // off the straight cut line, the known stall case (see FabricMesh::warnings).
  poly.back() = Vec2d(-100, 0);
  PolygonAllowanceInput in;
  in.polygon = poly;
  in.width.assign(poly.size(), 8.0);
  in.width.back() = 0;  // the diameter (closing edge)
  const auto o = computePolygonAllowance(in);
  REQUIRE(o.status.ok());
  SeamBand b;
  b.operation = 0;
  b.seamLine = poly;
  b.captureInside = 6;
  b.captureOutside = 8;
  FabricMeshOptions opt;
  opt.resolution = 1.5;
  opt.coarseSize = 15;
  const auto m = meshFabricOutline(o, {b}, opt);
  checkMesh(m, o.area);
  const auto st = fabricMeshStats(m);
  CHECK(m.warnings.empty());
  CHECK(st.maxBandEdge <= 1.5 * (1 + 1e-9));
  CHECK(st.minAngleDeg > 20);
}

TEST_CASE("support: every fabric node maps back to its pattern position", "[fabric]") {
  const Piece p = gridPiece(100, 60, 5, 3);
  PieceAllowanceInput in;
  in.defaultWidth = 10;
  const auto o = computeAllowanceOutline(p, 0, in);
  REQUIRE(o.status.ok());
  SeamBand b;
  b.operation = 1;
  b.seamLine = {{100, 0}, {100, 60}};
  b.captureInside = 5;
  b.captureOutside = 10;
  FabricMeshOptions opt;
  opt.resolution = 2;
  const auto m = meshFabric(p, o, {b}, opt);
  checkMesh(m, o.area);
  REQUIRE(m.support.size() == m.positions.size());
  const SupportLocator loc(p, 0);
  size_t outside = 0;
  for (size_t i = 0; i < m.positions.size(); ++i) {
    const auto& s = m.support[i];
    CHECK(s.piece == 0);
    CHECK((loc.position(s) - m.positions[i]).norm() < 1e-9);
    const Vec2d q = m.positions[i];
    const bool in = q[0] > 1e-9 && q[0] < 100 - 1e-9 && q[1] > 1e-9 && q[1] < 60 - 1e-9;
    if (in) {
      CHECK(!s.outside);
      CHECK(std::min({s.bary[0], s.bary[1], s.bary[2]}) >= -1e-9);
    }
    if (q[0] < -1e-9 || q[0] > 100 + 1e-9 || q[1] < -1e-9 || q[1] > 60 + 1e-9) {
      CHECK(s.outside);
      ++outside;
    }
  }
  CHECK(outside > 0);
  // The coarse size defaults to the piece's own edge length (20 mm here).
  CHECK(fabricMeshStats(m).maxEdge > 10);
}

TEST_CASE("cut on fold: the mirrored half is supported by mirror images", "[fabric]") {
  const Piece p = gridPiece(100, 60, 5, 3);
  int k0 = -1;
  const int n = static_cast<int>(p.boundary[0].vertices.size());
  for (int k = 0; k < n; ++k)
    if ((p.pattern(p.boundary[0].vertices[k]) - Vec2d(0, 60)).norm() == 0) k0 = k;
  REQUIRE(k0 >= 0);
  PieceAllowanceInput in;
  in.defaultWidth = 10;
  in.folds.push_back({0, 0, k0, 3});  // the left edge, (0,60) -> (0,0)
  const auto o = computeAllowanceOutline(p, 0, in);
  REQUIRE(o.status.ok());
  CHECK(o.area == Approx(220.0 * 80.0));
  FabricMeshOptions opt;
  opt.resolution = 2;
  SeamBand fold;
  fold.operation = 0;
  fold.seamLine = {{0, -10}, {0, 70}};
  fold.captureInside = 4;
  fold.captureOutside = 4;
  const auto m = meshFabric(p, o, {fold}, opt);
  checkMesh(m, o.area);
  const SupportLocator loc(p, 0, o.foldLine);
  size_t mirrored = 0, onFold = 0;
  for (size_t i = 0; i < m.positions.size(); ++i) {
    CHECK((loc.position(m.support[i]) - m.positions[i]).norm() < 1e-9);
    if (m.positions[i][0] < -1e-9) {
      CHECK(m.support[i].mirrored);
      ++mirrored;
    }
    onFold += std::abs(m.positions[i][0]) < 1e-12;
  }
  CHECK(mirrored > 0);
  CHECK(onFold >= 40);  // the fold line is a constraint: a row of nodes at <= 2 mm
  CHECK(fabricMeshStats(m).maxBandEdge <= 2 * (1 + 1e-9));
}

TEST_CASE("fabric mesh degenerate input", "[fabric]") {
  const auto o = rectOutline(1, 10);
  FabricMeshOptions opt;
  opt.resolution = 0;
  CHECK(meshFabricOutline(o, {}, opt).status.code == ExitCode::BadInput);
  opt.resolution = std::nan("");
  CHECK(meshFabricOutline(o, {}, opt).status.code == ExitCode::BadInput);
  opt.resolution = 1;
  SeamBand bad;
  bad.operation = 0;
  bad.seamLine = {{0, 0}};
  CHECK(meshFabricOutline(o, {bad}, opt).status.code == ExitCode::BadInput);
  // A band of zero-length segments only, and zero capture widths: no fine band, still a mesh.
  SeamBand dup;
  dup.operation = 0;
  dup.seamLine = {{300, 0}, {300, 0}, {300, 200}};
  dup.captureInside = 0;
  dup.captureOutside = 0;
  opt.coarseSize = 25;
  const auto m = meshFabricOutline(o, {dup}, opt);
  checkMesh(m, o.area);
  // A failed outline is passed through.
  AllowanceOutline failed;
  failed.status = Status::failure(ExitCode::BadInput, "x");
  CHECK(meshFabricOutline(failed, {}, opt).status.code == ExitCode::BadInput);
  // No bands at all: a coarse mesh of the input's resolution.
  const auto coarse = meshFabricOutline(o, {}, opt);
  checkMesh(coarse, o.area);
  CHECK(fabricMeshStats(coarse).nodes < 400);
}

TEST_CASE("fixtures: outlines are simple and fabric meshes valid", "[fabric][allowance]") {
  for (const auto& name : fixtureNames()) {
    auto g = makeFixture(name);
    REQUIRE(g);
    for (size_t pi = 0; pi < g->pieces.size(); ++pi) {
      const Piece& p = g->pieces[pi];
      PieceAllowanceInput in;
      in.defaultWidth = 15;  // hems on free edges
      for (const auto& s : g->seams)
        for (const auto& r : {s.a, s.b})
          if (r.piece == static_cast<int>(pi)) in.specs.push_back({r, 10.0, AllowanceCorner::Mitre, true});
      const auto o = computeAllowanceOutline(p, static_cast<int>(pi), in);
      INFO(name << " / " << p.name << ": " << o.status.message);
      REQUIRE(o.status.ok());
      CHECK(isSimplePolygon(o.cut));
      for (const auto& h : o.cutHoles) CHECK(isSimplePolygon(h));
      CHECK(o.area > std::abs(p.patternArea()));
      if (name == "two_panels" || name == "collar") {
        FabricMeshOptions opt;
        opt.resolution = 2;
        const auto m = meshFabric(p, o, bandsFromSpecs(p, in.specs, 8), opt);
        checkMesh(m, o.area);
        CHECK(fabricMeshStats(m).maxBandEdge <= 2 * (1 + 1e-9));
      }
    }
  }
}

TEST_CASE("fabric nodes are numbered for locality: a triangle's nodes lie close in the node order, at any scale",
          "[fabric]") {
  // Every pass over the triangles (sewing, stitching, each frame's lift) reads their nodes:
  // numbered in CGAL's face order they lay a quarter of the nodes apart (a median 10^5 on
  // the GarmentCode skirt). Along a Z-order curve, and the triangles by their lowest node.
  for (double s : {1e-3, 1.0, 1e3}) {
    const FabricMesh m = checkedStraightBand(s).mesh;
    const test::MeshLocality l = test::meshLocality(m);
    INFO("scale " << s << ": " << m.positions.size() << " nodes, median index spread in a triangle " << l.medianSpread);
    CHECK(l.sortedByLowestNode);
    CHECK(l.medianSpread * 100 < static_cast<int>(m.positions.size()));
  }
}
