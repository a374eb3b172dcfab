#include <catch2/catch.hpp>

#include <cmath>

#include "lift/lift_test_support.h"
#include "trueseams/lift/lift.h"
#include "trueseams/lift/normal_field.h"
#include "trueseams/lift/sheet_gaps.h"

using namespace trueseams;
using namespace trueseams::lift;
using namespace lifttest;

namespace {

/// A sheet folded back on itself along x = xc, as a flat-packed garment's side: the top
/// sheet (x <= xc, right side +z) rises by `slope` per mm from the fold, the part beyond
/// runs back underneath, mirrored (right side −z), so the insides face each other across a
/// wedge 2·slope·s wide at distance s from the fold.
Map3 foldBack(double xc, double slope) {
  return [xc, slope](const Vec2d& q) {
    if (q[0] <= xc) return Vec3d(q[0], q[1], slope * (xc - q[0]));
    return Vec3d(2 * xc - q[0], q[1], -slope * (q[0] - xc));
  };
}

TriangleHeights uniform(const SeamedSurface& s, double below, double above) {
  TriangleHeights h;
  h.below.assign(s.triangles.size(), below);
  h.above.assign(s.triangles.size(), above);
  return h;
}

/// facingSheetGaps without its grid and cones: every triangle against every vertex.
std::vector<SheetGap> bruteForceGaps(const SeamedSurface& s, const std::vector<Vec3d>& ref, const TriangleHeights& h,
                                     const SheetGapOptions& o = {}) {
  std::vector<double> hb(s.points.size(), 0), ha(s.points.size(), 0);
  for (size_t t = 0; t < s.triangles.size(); ++t)
    for (int v : s.triangles[t]) {
      hb[v] = std::max(hb[v], h.below[t]);
      ha[v] = std::max(ha[v], h.above[t]);
    }
  std::vector<SheetGap> out;
  for (size_t v = 0; v < s.points.size(); ++v) {
    const double r = std::max(hb[v], ha[v]) / o.fraction;
    if (!(r > 0)) continue;
    std::array<double, 2> best{{1e300, 1e300}};
    std::array<Vec3d, 2> dir;
    for (const auto& tri : s.triangles) {  // in index order: ties to the lowest, as facingSheetGaps
      if (tri[0] == int(v) || tri[1] == int(v) || tri[2] == int(v)) continue;
      Vec3d n = OpenMesh::cross(s.points[tri[1]] - s.points[tri[0]], s.points[tri[2]] - s.points[tri[0]]);
      if (!(n.norm() > 0)) continue;
      n /= n.norm();
      if (!((n | ref[v]) < o.facingDot)) continue;
      const Vec3d d = closestPointOnTriangle(s.points[v], s.points[tri[0]], s.points[tri[1]], s.points[tri[2]]) - s.points[v];
      const double g = d.norm();
      if (g > r) continue;
      const Vec3d u = g > 1e-12 ? d / g : -ref[v];
      const int side = (u | ref[v]) < 0 ? 0 : 1;
      if (side == 0 ? !((u | n) > 0) : !((u | n) < 0)) continue;
      if (g < best[side]) { best[side] = g; dir[side] = u; }
    }
    for (int side = 0; side < 2; ++side) {
      const double hh = side == 0 ? hb[v] : ha[v];
      if (!(best[side] <= r) || !(hh > 0) || !(o.fraction * best[side] / hh < 1)) continue;
      out.push_back({int(v), side == 0 ? -dir[side] : dir[side], o.fraction * best[side] / hh, best[side]});
      out.push_back({int(v), ref[v], o.fraction * best[side] / hh, best[side]});
    }
  }
  return out;
}

void sameGaps(const std::vector<SheetGap>& a, const std::vector<SheetGap>& b) {
  REQUIRE(a.size() == b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    CHECK(a[i].vertex == b[i].vertex);
    CHECK(a[i].gap == Approx(b[i].gap).margin(1e-12));
    CHECK(a[i].bound == Approx(b[i].bound).margin(1e-12));
    CHECK((a[i].direction - b[i].direction).norm() < 1e-9);
  }
}

}  // namespace

TEST_CASE("facingSheetGaps finds what comparing every vertex with every triangle finds", "[lift]") {
  SECTION("a sheet folded back, below and above, any reference normals") {
    Garment g = singlePiece(40, 4, 1.0, foldBack(20.0, 0.05));
    SeamedSurface s = buildSeamedSurface(g);
    TriangleHeights h = uniform(s, 0.5, 0);
    for (size_t t = 0; t < h.above.size(); t += 3) h.above[t] = 0.3;  // a few nodes above
    auto ref = averagedVertexNormals(s);
    const auto gaps = facingSheetGaps(s, ref, h.below, h.above);
    CHECK_FALSE(gaps.empty());
    sameGaps(gaps, bruteForceGaps(s, ref, h));
    // Reference normals that are no mean of the drape's: the cones must not skip them.
    for (size_t v = 0; v < ref.size(); v += 5) ref[v] = -ref[v];
    sameGaps(facingSheetGaps(s, ref, h.below, h.above), bruteForceGaps(s, ref, h));
  }
  SECTION("a fine sheet over one large triangle facing it (a coarse panel under a refined one)") {
    SeamedSurface s;
    const int n = 12;
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) s.points.push_back(Vec3d(i * 0.5, j * 0.5, 0.2));
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const int a = j * (n + 1) + i;
        s.triangles.push_back({a, a + 1, a + n + 2});
        s.triangles.push_back({a, a + n + 2, a + n + 1});
      }
    const int big = static_cast<int>(s.points.size());
    s.points.push_back(Vec3d(-100, -100, 0));
    s.points.push_back(Vec3d(0, 150, 0));
    s.points.push_back(Vec3d(100, -100, 0));  // clockwise seen from above: normal −z
    s.triangles.push_back({big, big + 1, big + 2});
    TriangleHeights h = uniform(s, 0.5, 0);
    h.below.back() = 0;  // the large triangle carries nothing
    const auto ref = averagedVertexNormals(s);
    const auto gaps = facingSheetGaps(s, ref, h.below, h.above);
    // Every vertex of the fine sheet: 0.2 mm over the large triangle, bound 0.4 · 0.2 / 0.5.
    CHECK(gaps.size() == 2 * static_cast<size_t>((n + 1) * (n + 1)));
    for (const SheetGap& sg : gaps) CHECK(sg.gap == Approx(0.2));
    sameGaps(gaps, bruteForceGaps(s, ref, h));
  }
}

TEST_CASE("closestPointOnTriangle: each Voronoi region of the triangle", "[lift]") {
  const Vec3d a(0, 0, 0), b(2, 0, 0), c(0, 2, 0);
  auto near = [](const Vec3d& p, const Vec3d& q) { return (p - q).norm() < 1e-12; };
  CHECK(near(closestPointOnTriangle(Vec3d(-1, -1, 3), a, b, c), a));
  CHECK(near(closestPointOnTriangle(Vec3d(3, -1, 1), a, b, c), b));
  CHECK(near(closestPointOnTriangle(Vec3d(-1, 3, -2), a, b, c), c));
  CHECK(near(closestPointOnTriangle(Vec3d(1, -1, 1), a, b, c), Vec3d(1, 0, 0)));
  CHECK(near(closestPointOnTriangle(Vec3d(-1, 1, 1), a, b, c), Vec3d(0, 1, 0)));
  CHECK(near(closestPointOnTriangle(Vec3d(2, 2, 0), a, b, c), Vec3d(1, 1, 0)));
  CHECK(near(closestPointOnTriangle(Vec3d(0.5, 0.5, -4), a, b, c), Vec3d(0.5, 0.5, 0)));
  // Random points: no point of a fine sample of the triangle is closer.
  for (int k = 0; k < 50; ++k) {
    const Vec3d p(std::sin(k * 1.7) * 3, std::cos(k * 2.3) * 3, std::sin(k * 0.9) * 2);
    const Vec3d q = closestPointOnTriangle(p, a, b, c);
    double best = 1e300;
    for (int i = 0; i <= 100; ++i)
      for (int j = 0; i + j <= 100; ++j) best = std::min(best, (p - (a + (b - a) * (i / 100.0) + (c - a) * (j / 100.0))).norm());
    CHECK((p - q).norm() <= best + 1e-12);
    CHECK((p - q).norm() >= best - 0.03);
  }
}

TEST_CASE("facingSheetGaps: a sheet folded back gets bounds from the gap, none far from it or with nothing below", "[lift]") {
  for (double scale : {1e-3, 1.0, 1e3}) {
    INFO("scale " << scale);
    const double h = 0.5 * scale, slope = 0.05, kappa = SheetGapOptions{}.fraction;
    Garment g = scaled(singlePiece(60, 4, 1.0, foldBack(30.0, slope)), scale);
    SeamedSurface s = buildSeamedSurface(g);
    const auto ref = averagedVertexNormals(s);
    const auto gaps = facingSheetGaps(s, ref, uniform(s, h, 0).below, uniform(s, h, 0).above);
    REQUIRE_FALSE(gaps.empty());
    for (const SheetGap& sg : gaps) {
      const Vec3d& x = s.points[sg.vertex];
      const double fromFold = std::abs(x[0] - 30.0 * scale);
      // The gap is the world distance to the other sheet (2·slope·s across, a little less
      // to its nearest point); the bound is κ g / h.
      CHECK(sg.gap <= 2 * slope * fromFold + 1e-9 * scale);
      CHECK(sg.gap >= 0.9 * 2 * slope * fromFold / std::sqrt(1 + slope * slope) - 1e-9 * scale);
      CHECK(sg.bound == Approx(kappa * sg.gap / h).margin(1e-12));
      CHECK(sg.bound < 1);
      CHECK(sg.direction.norm() == Approx(1.0));
      // Only where the bound can bind: κ g < h, i.e. within about h / (2 κ slope) of the fold.
      CHECK(fromFold < 1.01 * h / (2 * kappa * slope));
    }
    // The top sheet's bounds point up (its layers below the surface must not reach down).
    for (const SheetGap& sg : gaps)
      if (s.points[sg.vertex][2] > 1e-6 * scale) CHECK(sg.direction[2] > 0.5);
    // Nodes only above the surface move away from the other sheet: nothing to bound.
    CHECK(facingSheetGaps(s, ref, uniform(s, 0, h).below, uniform(s, 0, h).above).empty());
  }
  // An open crease (90°) has no facing sheets.
  Garment open = singlePiece(40, 4, 1.0, crease(20.0));
  SeamedSurface so = buildSeamedSurface(open);
  CHECK(facingSheetGaps(so, averagedVertexNormals(so), uniform(so, 2, 2).below, uniform(so, 2, 2).above).empty());
}

TEST_CASE("normal field on a sheet folded back: Eq. 9 alone lets facing layers cross, the facing-sheet bounds keep them apart", "[lift]") {
  const std::vector<double> heights = {-0.5, -0.25, 0};
  for (double scale : {1e-3, 1.0, 1e3}) {
    INFO("scale " << scale);
    Garment g = scaled(singlePiece(60, 3, 1.0, foldBack(30.0, 0.05)), scale);
    SeamedSurface s = buildSeamedSurface(g);
    std::vector<double> scaledHeights;
    for (double h : heights) scaledHeights.push_back(h * scale);
    const auto problem = prepareNormalField(s, uniform(s, 0.5 * scale, 0));

    NormalFieldOptions without;
    without.sheetGaps = false;
    const auto plain = solveNormalField(problem, s, without);
    REQUIRE(plain.status.ok());
    CHECK(plain.sheetGaps == 0);
    CHECK(liftedLayersIntersect(s, plain.normals, scaledHeights, 1));

    const auto r = solveNormalField(problem, s);
    INFO(r.status.message);
    REQUIRE(r.status.ok());
    CHECK(r.sheetGaps > 0);
    CHECK(r.sheetGapsViolatedByReference > 0);
    CHECK(r.worstViolation <= 1e-4);
    CHECK(r.worstSheetGapViolation <= 1e-3);
    // Eq. 9's edge bounds still hold.
    CHECK(worstAngleViolation(problem, s, r.normals, 0.5) <= 1e-4);
    CHECK_FALSE(liftedLayersIntersect(s, r.normals, scaledHeights, 1));
    // The bounds, checked independently of the solver.
    for (const SheetGap& sg : problemSheetGaps(problem, s, averagedVertexNormals(s)))
      CHECK((r.normals[sg.vertex] | sg.direction) <= sg.bound + 1e-4);
  }
}

TEST_CASE("normal field: a part that stalls is given up, the region stops growing, the field stays as found", "[lift]") {
  // Asked for a tolerance no iteration reaches (1e-15 rad), every part stalls at the
  // penalty cap: the solve gives up (NotConverged, stalled) after its restart and a few
  // iterations more, instead of growing the region and solving again each time.
  for (double scale : {1e-3, 1.0, 1e3}) {
    INFO("scale " << scale);
    Garment g = scaled(singlePiece(60, 3, 1.0, foldBack(30.0, 0.05)), scale);
    SeamedSurface s = buildSeamedSurface(g);
    const auto problem = prepareNormalField(s, uniform(s, 0.5 * scale, 0));
    const auto converged = solveNormalField(problem, s);
    REQUIRE(converged.status.ok());
    CHECK_FALSE(converged.stalled);

    NormalFieldOptions strict;
    strict.tolerance = 1e-15;
    strict.sheetGapTolerance = 1e-15;
    const auto r = solveNormalField(problem, s, strict);
    INFO(r.status.message << ", iterations " << r.iterations << ", parts " << r.parts);
    CHECK(r.status.code == ExitCode::NotConverged);
    CHECK(r.stalled);
    // One restart after 3 stalled iterations, then `stalledIterations` more, per part.
    CHECK(r.iterations < r.parts * strict.maxIterations);
    // The warning's place: the surface vertex at the worst violation.
    REQUIRE(std::isfinite(r.worstAt[0]));
    bool onSurface = false;
    for (const Vec3d& p : s.points) onSurface = onSurface || p == r.worstAt;
    CHECK(onSurface);
    // What it found is still the converged field, within the default tolerances.
    CHECK(r.worstViolation <= 1e-4);
    CHECK(r.worstSheetGapViolation <= 1e-3);
    for (size_t v = 0; v < s.points.size(); ++v) CHECK((r.normals[v] - converged.normals[v]).norm() < 1e-2);
  }
}
