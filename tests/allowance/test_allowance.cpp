#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "allowance/polygon_checks.h"
#include "trueseams/allowance/allowance.h"
#include "trueseams/garment/piece.h"

using namespace trueseams;
using test::distToPolygon;
using test::inside;

namespace {

std::vector<Vec2d> rectangle(double w, double h) { return {{0, 0}, {w, 0}, {w, h}, {0, h}}; }

PolygonAllowanceInput uniform(const std::vector<Vec2d>& poly, double w) {
  PolygonAllowanceInput in;
  in.polygon = poly;
  in.width.assign(poly.size(), w);
  return in;
}

double perimeter(const std::vector<Vec2d>& p) {
  double l = 0;
  for (size_t i = 0; i < p.size(); ++i) l += (p[(i + 1) % p.size()] - p[i]).norm();
  return l;
}

/// Area of the exact offset with mitred corners: A + P w + w² Σ tan(θ_i / 2), θ the signed
/// turning angle at each vertex (valid while no offset edge vanishes).
double mitreArea(const std::vector<Vec2d>& p, double w) {
  double t = 0;
  const size_t n = p.size();
  for (size_t i = 0; i < n; ++i) {
    const Vec2d d0 = (p[i] - p[(i + n - 1) % n]).normalized();
    const Vec2d d1 = (p[(i + 1) % n] - p[i]).normalized();
    const double th = std::atan2(d0[0] * d1[1] - d0[1] * d1[0], d0 | d1);
    t += std::tan(th / 2);
  }
  return signedArea(p) + perimeter(p) * w + w * w * t;
}

/// Every seam vertex is inside the cut or on it.
bool containsSeam(const AllowanceOutline& o, double tol) {
  for (const auto& p : o.seamLine)
    if (!inside(p, o.cut) && distToPolygon(p, o.cut) > tol) return false;
  return true;
}

std::vector<Vec2d> lShape(double s) {
  return {{0, 0}, {100 * s, 0}, {100 * s, 40 * s}, {40 * s, 40 * s}, {40 * s, 100 * s}, {0, 100 * s}};
}

}  // namespace

TEST_CASE("rectangle with mitred corners gains exactly perimeter x width + 4 w^2", "[allowance]") {
  const auto o = computePolygonAllowance(uniform(rectangle(200, 100), 10));
  REQUIRE(o.status.ok());
  CHECK(isSimplePolygon(o.cut));
  CHECK(signedArea(o.cut) > 0);
  CHECK(o.area == Approx(220.0 * 120.0).epsilon(1e-12));
  CHECK(o.cut.size() == 4);
  CHECK(signedArea(o.seamLine) == Approx(200.0 * 100.0));
}

TEST_CASE("corner treatments: bevel and round areas", "[allowance]") {
  const double w = 10;
  auto in = uniform(rectangle(200, 100), w);
  in.corner.assign(4, AllowanceCorner::Bevel);
  auto o = computePolygonAllowance(in);
  REQUIRE(o.status.ok());
  CHECK(isSimplePolygon(o.cut));
  CHECK(o.area == Approx(20000 + 600 * w + 4 * 0.5 * w * w).epsilon(1e-9));
  in.corner.assign(4, AllowanceCorner::Round);
  o = computePolygonAllowance(in);
  REQUIRE(o.status.ok());
  CHECK(isSimplePolygon(o.cut));
  CHECK(o.area == Approx(20000 + 600 * w + M_PI * w * w).epsilon(1e-3));
  CHECK(o.area < 20000 + 600 * w + M_PI * w * w);  // inscribed chords
}

TEST_CASE("L shape: reflex corner trimmed, area formula holds, at every scale", "[allowance]") {
  for (double s : {1e-3, 1.0, 1e3}) {
    const auto poly = lShape(s);
    const double w = 7 * s;
    const auto o = computePolygonAllowance(uniform(poly, w));
    REQUIRE(o.status.ok());
    CHECK(isSimplePolygon(o.cut));
    CHECK(o.area == Approx(mitreArea(poly, w)).epsilon(1e-9));
    // The reflex corner's trimmed point is at (40 + w, 40 + w).
    bool found = false;
    for (const auto& p : o.cut) found = found || (p - Vec2d(40 * s + w, 40 * s + w)).norm() < 1e-9 * s;
    CHECK(found);
  }
}

TEST_CASE("edges split at midpoints (refined supports) give the same outline as the unsplit piece", "[allowance]") {
  for (double s : {1e-3, 1.0, 1e3}) {
    const auto poly = lShape(s);
    std::vector<Vec2d> split;
    for (size_t i = 0; i < poly.size(); ++i) {
      // Three rounds of midpoint splits, as support refinement does (§9.3): 8 edges each.
      std::vector<Vec2d> edge = {poly[i], poly[(i + 1) % poly.size()]};
      for (int round = 0; round < 3; ++round) {
        std::vector<Vec2d> finer = {edge[0]};
        for (size_t k = 0; k + 1 < edge.size(); ++k) {
          finer.push_back(0.5 * (edge[k] + edge[k + 1]));
          finer.push_back(edge[k + 1]);
        }
        edge = finer;
      }
      split.insert(split.end(), edge.begin(), edge.end() - 1);
    }
    REQUIRE(split.size() == 8 * poly.size());
    const double w = 7 * s;
    // One range per original edge, as the plan gives them: only the original corners end a
    // range, so the split edges between them may be merged.
    auto ranged = [&](double width) {
      PolygonAllowanceInput in = uniform(split, width);
      in.endsRange.assign(split.size(), 0);
      for (size_t k = 7; k < split.size(); k += 8) in.endsRange[k] = 1;
      return in;
    };
    const auto plain = computePolygonAllowance(uniform(poly, w));
    const auto fine = computePolygonAllowance(ranged(w));
    REQUIRE(plain.status.ok());
    REQUIRE(fine.status.ok());
    CHECK(isSimplePolygon(fine.cut));
    CHECK(fine.cut.size() == plain.cut.size());
    CHECK(fine.area == Approx(plain.area).epsilon(1e-12));
    CHECK(fine.area == Approx(mitreArea(poly, w)).epsilon(1e-9));
    // A width change in the middle of a straight edge, even inside one range, is kept: the
    // cut steps there.
    auto stepped = ranged(w);
    for (size_t k = 4; k < 8; ++k) stepped.width[k] = 2 * w;  // second half of the bottom edge
    const auto st = computePolygonAllowance(stepped);
    REQUIRE(st.status.ok());
    CHECK(isSimplePolygon(st.cut));
    bool low = false, high = false;
    for (const auto& p : st.cut) {
      low = low || (p - Vec2d(50 * s, -w)).norm() < 1e-9 * s;
      high = high || (p - Vec2d(50 * s, -2 * w)).norm() < 1e-9 * s;
    }
    CHECK(low);
    CHECK(high);
  }
}

TEST_CASE("convex polygons: area within 1% of perimeter x width + corner terms", "[allowance]") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(0, 1);
  for (int k = 0; k < 20; ++k) {
    // A random convex polygon (sorted angles on an ellipse), no very sharp corners.
    const int n = 5 + k % 6;
    std::vector<double> ang;
    for (int i = 0; i < n; ++i) ang.push_back((i + 0.3 + 0.4 * U(rng)) * 2 * M_PI / n);
    std::vector<Vec2d> p;
    for (double a : ang) p.emplace_back(300 * std::cos(a), 180 * std::sin(a));
    const double w = 5 + 20 * U(rng);
    AllowanceOptions opt;
    opt.mitreLimit = 100;  // unlimited mitres: the formula is exact
    const auto o = computePolygonAllowance(uniform(p, w), opt);
    REQUIRE(o.status.ok());
    CHECK(isSimplePolygon(o.cut));
    CHECK(o.area == Approx(mitreArea(p, w)).epsilon(0.01));
  }
}

TEST_CASE("sharp convex corner is cut square at the mitre limit", "[allowance]") {
  // A 10° spike: the mitre would reach w / sin(5°) ≈ 11.5 w from the tip.
  const double w = 10;
  const std::vector<Vec2d> p = {{0, 0}, {200, 0}, {200 - 200 * std::cos(M_PI / 18), 200 * std::sin(M_PI / 18)}};
  std::vector<Vec2d> spike = {{0, 0}, {300, 0}, {0, 300 * std::tan(M_PI / 18)}};
  AllowanceOptions opt;
  opt.mitreLimit = 4;
  const auto o = computePolygonAllowance(uniform(spike, w), opt);
  REQUIRE(o.status.ok());
  CHECK(isSimplePolygon(o.cut));
  double far = 0;
  for (const auto& q : o.cut) far = std::max(far, distToPolygon(q, spike));
  CHECK(far <= 4.1 * w);  // cut at 4 w along the bisector
  CHECK(far > w);
  (void)p;
}

TEST_CASE("tight concave curve narrower than the allowance: no loops", "[allowance]") {
  // A 100 x 60 rectangle with a semicircular bite of radius 5 in its top edge, allowance 15.
  std::vector<Vec2d> p = {{0, 0}, {100, 0}, {100, 60}, {55, 60}};
  for (int i = 1; i < 32; ++i) {
    const double a = M_PI * i / 32;
    p.emplace_back(50 + 5 * std::cos(a), 60 - 5 * std::sin(a));
  }
  p.emplace_back(45, 60);
  p.emplace_back(0, 60);
  const double w = 15;
  const auto o = computePolygonAllowance(uniform(p, w));
  REQUIRE(o.status.ok());
  CHECK(isSimplePolygon(o.cut));
  CHECK(containsSeam(o, 1e-9));
  // Over the bite the cut line is flat at y = 60 + w (the raw offset's loop is gone).
  for (const auto& q : o.cut) {
    CHECK(distToPolygon(q, p) >= w - 1e-6);
    if (q[0] > 30 && q[0] < 70) CHECK(q[1] == Approx(60 + w));
  }
}

TEST_CASE("allowance wider than the edges and than the piece", "[allowance]") {
  const std::vector<Vec2d> tri = {{0, 0}, {2, 0}, {1, 1.5}};
  const auto o = computePolygonAllowance(uniform(tri, 20));
  REQUIRE(o.status.ok());
  CHECK(isSimplePolygon(o.cut));
  CHECK(containsSeam(o, 1e-12));
  CHECK(o.area > M_PI * 20 * 20 * 0.9);
}

TEST_CASE("random star polygons with random widths and corners are simple", "[allowance]") {
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> U(0, 1);
  for (int k = 0; k < 40; ++k) {
    const int n = 6 + static_cast<int>(U(rng) * 30);
    std::vector<Vec2d> p;
    for (int i = 0; i < n; ++i) {
      const double a = 2 * M_PI * i / n;
      const double r = 20 + 80 * U(rng);
      p.emplace_back(r * std::cos(a), r * std::sin(a));
    }
    PolygonAllowanceInput in;
    in.polygon = p;
    for (int i = 0; i < n; ++i) {
      in.width.push_back(U(rng) < 0.2 ? 0.0 : 40 * U(rng) * U(rng));
      in.corner.push_back(static_cast<AllowanceCorner>(static_cast<int>(U(rng) * 3) % 3));
      in.foldsBack.push_back(U(rng) < 0.3);
      in.endsRange.push_back(U(rng) < 0.5);
      in.order.push_back(static_cast<int>(U(rng) * 3));
    }
    const auto o = computePolygonAllowance(in);
    INFO(o.status.message);
    REQUIRE(o.status.ok());
    CHECK(isSimplePolygon(o.cut));
    CHECK(containsSeam(o, 1e-9));
    // No antenna: a spike out and back (the crack two shapes leave when they compute their
    // common corner a rounding apart) is simple in doubles but no cutter can follow it.
    const size_t m = o.cut.size();
    for (size_t i = 0; i < m; ++i) {
      INFO("star " << k << ", cut vertex " << i << " at (" << o.cut[i][0] << ", " << o.cut[i][1] << ")");
      CHECK((o.cut[(i + m - 1) % m] - o.cut[(i + 1) % m]).norm() > 1e-6);
    }
  }
}

TEST_CASE("a seam pressed open before a hem crosses it ends on the hem's cut line, at any scale", "[allowance]") {
  // A-line panel: hem along the bottom (30 mm), sides pressed open (10 mm), both folding
  // back. Construction order decides the corner: the allowance pressed first is mirrored
  // about its own seam line against the other's cut line, so that pressed it lies flush.
  for (const double s : {1e-3, 1.0, 1e3}) {
    INFO("scale " << s);
    const std::vector<Vec2d> p = {{0, 0}, {400 * s, 0}, {320 * s, 500 * s}, {80 * s, 500 * s}};
    const Vec2d a(400 * s, 0), b(320 * s, 500 * s);
    const Vec2d d = (b - a).normalized(), n(d[1], -d[0]);  // the right side's outward normal
    PolygonAllowanceInput in;
    in.polygon = p;
    in.width = {30 * s, 10 * s, 10 * s, 10 * s};
    in.foldsBack = {1, 1, 0, 1};
    SECTION("sides sewn first") {
      in.order = {1, 0, 2, 0};
      const auto o = computePolygonAllowance(in);
      REQUIRE(o.status.ok());
      CHECK(isSimplePolygon(o.cut));
      int pressed = 0, onHemCut = 0;
      for (const auto& q : o.cut) {
        if (q[0] < 200 * s || q[1] > -1e-9 * s) continue;
        const double out = (q - a) | n;
        if (out > 1e-6 * s) {  // the side's allowance below the hem line, pressed open
          CHECK(reflectAcross(q, a, b)[1] == Approx(-30 * s).epsilon(1e-9));
          CHECK(out == Approx(10 * s).epsilon(1e-9));
          ++pressed;
        } else if (std::abs(out) <= 1e-6 * s && q[1] == Approx(-30 * s).epsilon(1e-9)) {
          ++onHemCut;  // the hem stops on the side's seam line
        }
      }
      CHECK(pressed == 1);
      CHECK(onHemCut == 1);
    }
    SECTION("hem sewn first: the hem's side is the mirror of the side's cut line") {
      in.order = {0, 1, 2, 1};
      const auto o = computePolygonAllowance(in);
      REQUIRE(o.status.ok());
      CHECK(isSimplePolygon(o.cut));
      int mirrored = 0;
      for (const auto& q : o.cut)
        if (q[1] < -1e-9 * s && q[0] > 200 * s) {
          const Vec2d r(q[0], -q[1]);  // folded up across the hem's seam line y = 0
          if (((r - a) | n) > 1e-6 * s) {
            CHECK(((r - a) | n) == Approx(10 * s).epsilon(1e-9));
            ++mirrored;
          }
        }
      CHECK(mirrored == 1);
    }
    SECTION("sewn together: mitred") {
      in.order = {0, 0, 0, 0};
      const auto o = computePolygonAllowance(in);
      REQUIRE(o.status.ok());
      // The mitre point: the hem's cut line y = -30 meets the side's cut line.
      const double t = (-30 * s - a[1] - 10 * s * n[1]) / d[1];
      const Vec2d M = a + n * (10 * s) + d * t;
      bool found = false;
      for (const auto& q : o.cut) found = found || (q - M).norm() < 1e-9 * s + 1e-12;
      CHECK(found);
    }
  }
}

TEST_CASE("fold-back corner: the hem's side is the mirror of the neighbour's cut line", "[allowance]") {
  // A-line panel: hem along the bottom (folds back, 30 mm), sides with 10 mm seams.
  const std::vector<Vec2d> p = {{0, 0}, {400, 0}, {320, 500}, {80, 500}};
  PolygonAllowanceInput in;
  in.polygon = p;
  in.width = {30, 10, 10, 10};
  in.foldsBack = {1, 0, 0, 0};
  const auto o = computePolygonAllowance(in);
  REQUIRE(o.status.ok());
  CHECK(isSimplePolygon(o.cut));
  // Right side edge f from (400,0) to (320,500); its cut line at distance 10 outward.
  const Vec2d a(400, 0), b(320, 500);
  const Vec2d d = (b - a).normalized(), n(d[1], -d[0]);
  int mirrored = 0;
  for (const auto& q : o.cut) {
    if (q[1] < -1e-9 && q[0] > 200) {  // in the hem band, right half
      const Vec2d r(q[0], -q[1]);       // folded up across the hem's seam line y = 0
      CHECK(((r - a) | n) == Approx(10).margin(1e-9));
      ++mirrored;
    }
  }
  CHECK(mirrored == 1);  // the hem-band corner P
  // Q: where the side's cut line crosses the hem's seam line.
  bool q = false;
  for (const auto& c : o.cut) q = q || (std::abs(c[1]) < 1e-9 && std::abs(((c - a) | n) - 10) < 1e-9 && c[0] > 200);
  CHECK(q);
  // Folded hem lies flush: the 90° case gives the plain rectangle.
  PolygonAllowanceInput r;
  r.polygon = rectangle(200, 100);
  r.width = {30, 10, 10, 10};
  r.foldsBack = {1, 0, 0, 0};
  const auto orect = computePolygonAllowance(r);
  REQUIRE(orect.status.ok());
  CHECK(orect.area == Approx(220.0 * 140.0).epsilon(1e-12));
}

TEST_CASE("a mirrored corner copies its neighbour's cut line only as far as the neighbour runs straight",
          "[allowance]") {
  // A shoulder (10 mm, pressed open, sewn first) and a neckline turning 43° on from it
  // (10 mm, a hem sewn later). The mirrored end of the shoulder's allowance reaches 25.4 mm
  // along it: along a 100 mm straight neckline it is cut mirrored, along a 10 mm first
  // segment of a curve it is mitred (the mirror of a line the curve leaves at once).
  for (const double s : {1e-3, 1.0, 1e3}) {
    for (const double len : {100.0, 10.0}) {
      INFO("scale " << s << ", neighbour " << len << " mm");
      const double a = 43 * M_PI / 180, c = std::cos(a), sn = std::sin(a);
      const Vec2d v(100 * s, 0), p2 = v + Vec2d(c, sn) * (len * s);
      PolygonAllowanceInput in;
      in.polygon = {{0, 0}, v, p2, {p2[0], 80 * s}, {0, 80 * s}};
      in.width = {10 * s, 10 * s, 0, 0, 0};
      in.foldsBack = {1, 1, 0, 0, 0};
      in.order = {0, 1, 0, 0, 0};
      const auto o = computePolygonAllowance(in);
      REQUIRE(o.status.ok());
      CHECK(isSimplePolygon(o.cut));
      // On the shoulder's cut line y = -10: the mitre point, or the mirrored end.
      const Vec2d mitre(v[0] + 10 * s * (1 - c) / sn, -10 * s), mirrored(v[0] + 10 * s * (1 + c) / sn, -10 * s);
      bool hasMitre = false, hasMirror = false;
      for (const auto& q : o.cut) {
        hasMitre = hasMitre || (q - mitre).norm() < 1e-9 * s;
        hasMirror = hasMirror || (q - mirrored).norm() < 1e-9 * s;
      }
      CHECK(hasMirror == (len == 100.0));
      CHECK(hasMitre == (len == 10.0));
    }
  }
}

TEST_CASE("cut on fold mirrors the half piece", "[allowance]") {
  // Half front: fold along x = 0 (the left edge, edge 3 from (0,100) to (0,0)).
  PolygonAllowanceInput in;
  in.polygon = rectangle(100, 200);
  in.width = {10, 10, 10, 0};
  in.fold = std::array<Vec2d, 2>{Vec2d(0, 100), Vec2d(0, 0)};
  const auto o = computePolygonAllowance(in);
  REQUIRE(o.status.ok());
  CHECK(isSimplePolygon(o.cut));
  CHECK(o.area == Approx(220.0 * 220.0).epsilon(1e-12));
  CHECK(signedArea(o.seamLine) == Approx(200.0 * 200.0).epsilon(1e-12));
  CHECK(o.cut.size() == 4);
}

TEST_CASE("degenerate input: zero-length edges, zero allowance, bad widths", "[allowance]") {
  // A repeated vertex changes nothing.
  auto in = uniform({{0, 0}, {100, 0}, {100, 0}, {100, 50}, {0, 50}}, 5);
  auto o = computePolygonAllowance(in);
  REQUIRE(o.status.ok());
  CHECK(isSimplePolygon(o.cut));
  CHECK(o.area == Approx(110.0 * 60.0).epsilon(1e-12));
  // Zero allowance cuts on the seam line.
  o = computePolygonAllowance(uniform(lShape(1), 0));
  REQUIRE(o.status.ok());
  CHECK(o.area == Approx(signedArea(lShape(1))).epsilon(1e-12));
  CHECK(o.cut.size() == 6);
  // Negative or NaN widths, and degenerate pieces, are bad input.
  CHECK(computePolygonAllowance(uniform(rectangle(1, 1), -1)).status.code == ExitCode::BadInput);
  CHECK(computePolygonAllowance(uniform(rectangle(1, 1), std::nan(""))).status.code == ExitCode::BadInput);
  CHECK(computePolygonAllowance(uniform({{0, 0}, {1, 0}, {2, 0}}, 1)).status.code == ExitCode::BadInput);
  CHECK(computePolygonAllowance(uniform({{0, 0}, {0, 0}}, 1)).status.code == ExitCode::BadInput);
  CHECK(computePolygonAllowance(uniform({{0, 0}, {1, 1}, {1, 0}, {0, 1}}, 1)).status.code == ExitCode::BadInput);
}

namespace {
Piece squarePiece(double s) {
  // A 4 x 4 grid of quads over [0, 100s]², pattern = world xy.
  Piece p;
  p.name = "square";
  const int n = 4;
  std::vector<VertexHandle> v;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const Vec2d q(100.0 * s * i / n, 100.0 * s * j / n);
      v.push_back(p.addVertex(Vec3d(q[0], q[1], 0), q));
    }
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int a = j * (n + 1) + i;
      p.mesh.add_face(v[a], v[a + 1], v[a + n + 2]);
      p.mesh.add_face(v[a], v[a + n + 2], v[a + n + 1]);
    }
  computeBoundaryLoops(p);
  return p;
}
}  // namespace

TEST_CASE("piece outline from boundary ranges, notches, fold and errors", "[allowance]") {
  const Piece p = squarePiece(1);
  REQUIRE(p.boundary.size() == 1);
  REQUIRE(p.boundary[0].vertices.size() == 16);
  int k0 = -1;
  for (int k = 0; k < 16; ++k)
    if (p.pattern(p.boundary[0].vertices[k]).norm() == 0) k0 = k;
  REQUIRE(k0 >= 0);
  PieceAllowanceInput in;
  in.defaultWidth = 0;
  // A seam over the 4 edges of the bottom side.
  AllowanceSpec sp;
  sp.range = {0, 0, k0, 4};
  sp.width = 10;
  in.specs.push_back(sp);
  auto o = computeAllowanceOutline(p, 0, in);
  REQUIRE(o.status.ok());
  CHECK(isSimplePolygon(o.cut));
  // One side with 10 mm, the others cut on the line; both corners extend-and-cut to the
  // neighbour lines: a 100 x 110 rectangle.
  CHECK(o.area == Approx(100.0 * 110.0).epsilon(1e-12));
  REQUIRE(o.notches.size() == 2);
  for (const auto& nt : o.notches) {
    CHECK(nt.length == Approx(5));
    CHECK((nt.cutPoint - nt.seamPoint).norm() == Approx(10));
  }
  // Cut on fold along the range opposite to the seam.
  in.folds.push_back({0, 0, (k0 + 8) % 16, 4});
  o = computeAllowanceOutline(p, 0, in);
  REQUIRE(o.status.ok());
  CHECK(isSimplePolygon(o.cut));
  CHECK(o.area == Approx(2 * 100.0 * 110.0).epsilon(1e-12));
  CHECK(o.notches.size() == 4);
  REQUIRE(o.foldLine);
  // A fold over a bent range is refused.
  in.folds = {{0, 0, (k0 + 2) % 16, 4}};
  CHECK(computeAllowanceOutline(p, 0, in).status.code == ExitCode::BadInput);
  in.folds.clear();
  // Ranges outside the loop are refused with a message naming the piece.
  in.specs[0].range = {0, 3, 0, 4};
  auto bad = computeAllowanceOutline(p, 0, in);
  CHECK(bad.status.code == ExitCode::BadInput);
  CHECK(bad.status.message.find("square") != std::string::npos);
  in.specs[0].range = {0, 0, 0, 40};
  CHECK(computeAllowanceOutline(p, 0, in).status.code == ExitCode::BadInput);
}

TEST_CASE("piece outline scale robustness", "[allowance]") {
  for (double s : {1e-3, 1e3}) {
    const Piece p = squarePiece(s);
    PieceAllowanceInput in;
    in.defaultWidth = 10 * s;
    const auto o = computeAllowanceOutline(p, 0, in);
    REQUIRE(o.status.ok());
    CHECK(isSimplePolygon(o.cut));
    CHECK(o.area == Approx(120.0 * 120.0 * s * s).epsilon(1e-9));
  }
}
