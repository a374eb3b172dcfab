#include <catch2/catch.hpp>

#include <cstdio>

#include "lift/lift_test_support.h"
#include "trueseams/lift/normal_field.h"

using namespace trueseams;
using namespace trueseams::lift;
using namespace lifttest;

namespace {
const double kThickness = 0.5;  // mm
const std::vector<double> kHeights = {-4 * kThickness, -3 * kThickness, -2 * kThickness, -kThickness, 0,
                                      kThickness, 2 * kThickness, 3 * kThickness, 4 * kThickness};

NormalFieldResult solveAll(const SeamedSurface& s, double hmax, const NormalFieldOptions& o = {}) {
  const auto problem = prepareNormalField(s, std::vector<double>(s.triangles.size(), hmax));
  return solveNormalField(problem, s, o);
}

void checkUnit(const std::vector<Vec3d>& n) {
  for (const auto& v : n) REQUIRE(v.norm() == Approx(1.0).margin(1e-12));
}
}  // namespace

TEST_CASE("naive offsets of a sharp crease cross, the optimised field does not", "[lift]") {
  // A 1 mm grid folded by 90 degrees: layers up to 2 mm into the concave side cross each
  // other (a fold tighter than 4 x thickness).
  Garment g = singlePiece(40, 6, 1.0, crease(20.0));
  SeamedSurface s = buildSeamedSurface(g);
  const auto naive = averagedVertexNormals(s);
  CHECK(liftedLayersIntersect(s, naive, kHeights, 2));

  const auto r = solveAll(s, 4 * kThickness);
  INFO(r.status.message);
  REQUIRE(r.status.ok());
  CHECK(r.violatedByReference > 0);
  CHECK(r.worstReferenceViolation > 0.5);
  CHECK(r.worstViolation <= 1e-4);
  CHECK(r.activeConstraints > 0);
  checkUnit(r.normals);
  CHECK_FALSE(liftedLayersIntersect(s, r.normals, kHeights, 2));
  // Each problem edge, checked independently of the solver's bookkeeping.
  const auto problem = prepareNormalField(s, std::vector<double>(s.triangles.size(), 2.0));
  CHECK(worstAngleViolation(problem, s, r.normals, 0.5) <= 1e-4);
}

TEST_CASE("smooth cylinder and sphere cap: both fields lift to intersection-free layers", "[lift]") {
  SECTION("cylinder") {
    Garment g = twoPanels(8, 8, 6, 5.0, cylinder(20.0));
    SeamedSurface s = buildSeamedSurface(g);
    CHECK_FALSE(liftedLayersIntersect(s, averagedVertexNormals(s), kHeights, 3));
    const auto r = solveAll(s, 4 * kThickness);
    REQUIRE(r.status.ok());
    checkUnit(r.normals);
    CHECK_FALSE(liftedLayersIntersect(s, r.normals, kHeights, 3));
  }
  SECTION("sphere cap") {
    Garment g = singlePiece(12, 12, 4.0, sphereCap(30.0, Vec2d(24, 24)));
    SeamedSurface s = buildSeamedSurface(g);
    CHECK_FALSE(liftedLayersIntersect(s, averagedVertexNormals(s), kHeights, 3));
    const auto r = solveAll(s, 4 * kThickness);
    REQUIRE(r.status.ok());
    checkUnit(r.normals);
    CHECK_FALSE(liftedLayersIntersect(s, r.normals, kHeights, 3));
  }
}

TEST_CASE("tight cylinder: active constraints are met, normals unit", "[lift]") {
  // Radius 6 mm, coarse: adjacent normals differ by ~0.33 rad; h_max = 3 mm allows less.
  Garment g = twoPanels(6, 6, 4, 2.0, cylinder(6.0));
  SeamedSurface s = buildSeamedSurface(g);
  NormalFieldOptions o;
  o.tolerance = 1e-5;
  const auto r = solveAll(s, 3.0, o);
  INFO(r.status.message);
  REQUIRE(r.status.ok());
  CHECK(r.violatedByReference > 0);
  CHECK(r.activeConstraints > 0);
  CHECK(r.worstViolation <= o.tolerance);
  checkUnit(r.normals);
  // Still close to the reference: nothing flipped.
  const auto ref = averagedVertexNormals(s);
  for (size_t i = 0; i < ref.size(); ++i) CHECK(OpenMesh::dot(ref[i], r.normals[i]) > 0.5);
}

TEST_CASE("triangles without lifted nodes leave their normals untouched", "[lift]") {
  Garment g = singlePiece(40, 6, 1.0, crease(20.0));
  SeamedSurface s = buildSeamedSurface(g);
  // Only triangles within 4 mm of the crease (pattern x in [16, 24]) carry nodes.
  std::vector<double> hmax(s.triangles.size(), 0.0);
  for (size_t t = 0; t < s.triangles.size(); ++t) {
    const auto& c = s.patternCorners[t];
    const double cx = (c[0][0] + c[1][0] + c[2][0]) / 3;
    if (std::abs(cx - 20) < 4) hmax[t] = 2.0;
  }
  const auto problem = prepareNormalField(s, hmax);
  const auto r = solveNormalField(problem, s);
  REQUIRE(r.status.ok());
  CHECK(r.worstViolation <= 1e-4);
  const auto ref = averagedVertexNormals(s);
  int untouched = 0, moved = 0;
  for (size_t v = 0; v < ref.size(); ++v) {
    if (problem.vertexVariable[v] < 0) {
      CHECK(r.normals[v] == ref[v]);  // exactly N̄
      ++untouched;
    } else if ((r.normals[v] - ref[v]).norm() > 1e-6) {
      ++moved;
    }
  }
  CHECK(untouched > 0);
  CHECK(moved > 0);
  CHECK(r.unknowns == int(ref.size()) - untouched);
}

TEST_CASE("normal field is scale invariant (x1e-3, x1e3)", "[lift]") {
  Garment g = singlePiece(30, 4, 1.0, crease(15.0));
  SeamedSurface s = buildSeamedSurface(g);
  const auto base = solveAll(s, 2.0);
  REQUIRE(base.status.ok());
  for (double k : {1e-3, 1e3}) {
    SeamedSurface sk = buildSeamedSurface(scaled(g, k));
    const auto r = solveAll(sk, 2.0 * k);
    REQUIRE(r.status.ok());
    CHECK(r.iterations == base.iterations);
    double worst = 0;
    for (size_t i = 0; i < base.normals.size(); ++i)
      worst = std::max(worst, (r.normals[i] - base.normals[i]).norm());
    // Within a tenth of the solver's tolerance (1e-4 rad): the scale rounds otherwise, and
    // the outer iterations carry it on (1.8e-6 at x1e3 since the L-BFGS pairs are kept from
    // one to the next, under 1e-6 before; exactly 0 at x1e-3).
    CAPTURE(k, worst);
    CHECK(worst < 1e-5);
  }
}

TEST_CASE("a warm start from the previous frame's field converges to the same field", "[lift]") {
  Garment g = singlePiece(30, 4, 1.0, crease(15.0));
  SeamedSurface s = buildSeamedSurface(g);
  const auto problem = prepareNormalField(s, std::vector<double>(s.triangles.size(), 2.0));
  const auto first = solveNormalField(problem, s);
  REQUIRE(first.status.ok());
  const auto again = solveNormalField(problem, s, {}, {}, first.normals);
  REQUIRE(again.status.ok());
  CHECK(again.evaluations <= first.evaluations);
  CHECK(again.worstViolation <= 1e-4);
}

// Measurement, not a test of correctness: run with "[lift-bench]".
TEST_CASE("normal field timing at about 10k and 50k constrained normals", "[.][lift-bench]") {
  // A sheet zigzag-folded by 90 degrees every 10 mm (1 mm grid): every normal is within
  // reach of a crease, so the solved region is the whole field. And a single crease, where
  // it is a band along the crease.
  auto zigzag = [](const Vec2d& q) {
    const double L = 10.0, c = std::sqrt(0.5);
    const double k = std::floor(q[0] / L), u = q[0] - k * L;
    const double z = (int(k) % 2 == 0) ? u * c : (L - u) * c;
    return Vec3d(q[0] * c, q[1], z);
  };
  for (int side : {100, 224}) {
    for (int shape = 0; shape < 2; ++shape)
      for (int rings : {3, 0}) {
        Garment g = singlePiece(side - 1, side - 1, 1.0,
                                shape == 0 ? Map3(zigzag) : crease(0.5 * (side - 1)));
        SeamedSurface s = buildSeamedSurface(g);
        const auto problem = prepareNormalField(s, std::vector<double>(s.triangles.size(), 2.0));
        NormalFieldOptions o;
        o.regionRings = rings;
        const auto r = solveNormalField(problem, s, o);
        std::printf("normal field, %s, %s: %d unknowns (region %d), %d constraints (%d violated by "
                    "N-bar, worst %.3f rad), %d active, worst violation %.2e rad, %d outer iterations, "
                    "%d evaluations, %.2f s (cpu %.2f s), %s\n",
                    shape == 0 ? "zigzag" : "one crease", rings > 0 ? "regions" : "whole field",
                    r.unknowns, r.regionUnknowns, r.constraints, r.violatedByReference,
                    r.worstReferenceViolation, r.activeConstraints, r.worstViolation, r.iterations,
                    r.evaluations, r.seconds, r.cpuSeconds,
                    r.status.ok() ? "ok" : r.status.message.c_str());
        CHECK(r.worstViolation >= 0);
      }
  }
}

TEST_CASE("solving around the violations gives the field of the whole problem", "[lift]") {
  Garment g = singlePiece(40, 6, 1.0, crease(20.0));
  SeamedSurface s = buildSeamedSurface(g);
  const auto problem = prepareNormalField(s, std::vector<double>(s.triangles.size(), 2.0));
  NormalFieldOptions whole;
  whole.regionRings = 0;
  whole.tolerance = 1e-6;
  NormalFieldOptions local = whole;
  local.regionRings = 1;
  const auto a = solveNormalField(problem, s, whole);
  const auto b = solveNormalField(problem, s, local);
  REQUIRE(a.status.ok());
  REQUIRE(b.status.ok());
  CHECK(a.regionUnknowns == a.unknowns);
  CHECK(b.regionUnknowns < b.unknowns);
  double worst = 0;
  for (size_t i = 0; i < a.normals.size(); ++i) worst = std::max(worst, (a.normals[i] - b.normals[i]).norm());
  CAPTURE(a.regionUnknowns, b.regionUnknowns, a.evaluations, b.evaluations);
  CHECK(worst < 1e-3);
}

TEST_CASE("the region's parts are solved apart: the same field on 1 and 2 threads, and as a whole", "[lift]") {
  // Two 90-degree creases 30 mm apart (a step): two parts of the region, one per crease.
  auto step = [](const Vec2d& q) {
    const double x1 = 15, x2 = 45;
    if (q[0] <= x1) return Vec3d(q[0], q[1], 0);
    if (q[0] <= x2) return Vec3d(x1, q[1], q[0] - x1);
    return Vec3d(x1 + q[0] - x2, q[1], x2 - x1);
  };
  Garment g = singlePiece(60, 6, 1.0, Map3(step));
  SeamedSurface s = buildSeamedSurface(g);
  const auto problem = prepareNormalField(s, std::vector<double>(s.triangles.size(), 2.0));
  NormalFieldOptions one;
  one.tolerance = 1e-6;
  one.threads = 1;
  NormalFieldOptions two = one;
  two.threads = 2;
  NormalFieldOptions whole = one;
  whole.regionRings = 0;
  const auto a = solveNormalField(problem, s, one);
  const auto b = solveNormalField(problem, s, two);
  const auto c = solveNormalField(problem, s, whole);
  REQUIRE(a.status.ok());
  REQUIRE(b.status.ok());
  REQUIRE(c.status.ok());
  CHECK(a.parts >= 2);
  CHECK(c.parts == 1);
  CHECK(a.iterations == b.iterations);
  CHECK(a.evaluations == b.evaluations);
  size_t differing = 0;
  double worst = 0;
  for (size_t i = 0; i < a.normals.size(); ++i) {
    if (a.normals[i] != b.normals[i]) ++differing;
    worst = std::max(worst, (a.normals[i] - c.normals[i]).norm());
  }
  CHECK(differing == 0);
  CAPTURE(a.parts, a.regionUnknowns, c.regionUnknowns);
  CHECK(worst < 1e-3);
  checkUnit(a.normals);
}
