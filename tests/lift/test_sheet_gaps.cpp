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

}  // namespace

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
    // Eq. 9's edge bounds still hold.
    CHECK(worstAngleViolation(problem, s, r.normals, 0.5) <= 1e-4);
    CHECK_FALSE(liftedLayersIntersect(s, r.normals, scaledHeights, 1));
    // The bounds, checked independently of the solver.
    for (const SheetGap& sg : problemSheetGaps(problem, s, averagedVertexNormals(s)))
      CHECK((r.normals[sg.vertex] | sg.direction) <= sg.bound + 1e-4);
  }
}
