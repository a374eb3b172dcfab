// Seamline normal optimisation (§4.2, Eq. 3; A.1, Eq. 10): consecutive normals turn by at
// most θ_max = 0.5 d / μ_max, so that capture lines of neighbouring vertices do not cross
// within the capture distance; a closed loop too short for the 0.5 turns them faster, at
// most NormalOptions::closedAngleFactor d / μ_max, or is refused.
#include <catch2/catch.hpp>

#include <cmath>

#include "seamline/seamline_test_support.h"
#include "trueseams/seamline/seamline_normals.h"

using namespace trueseams;
using namespace trueseams::seamline;

namespace {

/// A circle of radius r about the origin, n segments, counter-clockwise: the piece lies on
/// the left, inside, so the normals point out of the circle; `hole`: clockwise, the piece
/// outside (a neckline), the normals point into it.
SeamlineSide circle(double r, int n, bool hole) {
  std::vector<Vec2d> p;
  for (int k = 0; k <= n; ++k) {
    const double a = 2 * M_PI * (hole ? -k : k) / n;
    p.push_back(Vec2d(r * std::cos(a), r * std::sin(a)));
  }
  p.back() = p.front();
  return test::oneChunkSide(p, {}, true);
}

double angle(const Vec2d& a, const Vec2d& b) { return std::acos(std::clamp(a | b, -1.0, 1.0)); }

bool segmentsCross(const Vec2d& a0, const Vec2d& a1, const Vec2d& b0, const Vec2d& b1) {
  auto orient = [](const Vec2d& p, const Vec2d& q, const Vec2d& r) {
    return (q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0]);
  };
  const double d1 = orient(a0, a1, b0), d2 = orient(a0, a1, b1), d3 = orient(b0, b1, a0), d4 = orient(b0, b1, a1);
  return d1 * d2 < 0 && d3 * d4 < 0;
}

struct Checked {
  double worstExcess = -1e300;  ///< max over pairs of angle − factor·d/μ, radians
  int crossings = 0;            ///< consecutive capture lines [p − μN, p + μN] that cross
};

Checked check(const SeamlineSide& s, double mu, double factor) {
  Checked c;
  const int pairs = static_cast<int>(s.points.size()) - 1;
  for (int v = 0; v < pairs; ++v) {
    const int w = v + 1;
    const double d = (s.points[w] - s.points[v]).norm();
    c.worstExcess = std::max(c.worstExcess, angle(s.normals[v], s.normals[w]) - factor * d / mu);
    if (segmentsCross(s.points[v] - mu * s.normals[v], s.points[v] + mu * s.normals[v], s.points[w] - mu * s.normals[w],
                      s.points[w] + mu * s.normals[w]))
      ++c.crossings;
  }
  return c;
}

}  // namespace

TEST_CASE("seamline normals: a tight open bend is spread so that capture lines do not cross, at every scale",
          "[seamline][normals]") {
  for (double scale : {1e-3, 1.0, 1e3}) {
    CAPTURE(scale);
    // A straight run, a 90° corner, a straight run, 1 mm apart; μ = 10 mm: the averaged
    // normals turn 45° in one step where 0.5 d / μ allows 2.9°.
    std::vector<Vec2d> p;
    for (int k = 0; k <= 40; ++k) p.push_back(scale * Vec2d(k, 0));
    for (int k = 1; k <= 40; ++k) p.push_back(scale * Vec2d(40, -k));
    SeamlineSide s = test::oneChunkSide(p, {}, false);
    const double mu = 10 * scale;
    const NormalResult r = optimizeSeamlineNormals(s, mu);
    INFO(r.status.message);
    REQUIRE(r.status.ok());
    CHECK(r.angleFactor == 0.5);
    CHECK(r.violatedByReference > 0);
    CHECK(r.worstReferenceViolation > 0.5);
    const Checked c = check(s, mu, 0.5);
    CHECK(c.worstExcess <= 1e-6);
    CHECK(c.crossings == 0);
    // Far from the corner the normals are the seamline's own (the objective keeps them).
    CHECK(angle(s.normals.front(), Vec2d(0, -1)) < 1e-3);
    CHECK(angle(s.normals.back(), Vec2d(-1, 0)) < 1e-3);
  }
}

TEST_CASE("seamline normals: a closed loop turns them as it needs, up to the closed-side factor, or is refused",
          "[seamline][normals]") {
  for (double scale : {1e-3, 1.0, 1e3})
    for (bool hole : {false, true}) {
      CAPTURE(scale, hole);
      const double r = 400 * scale / (2 * M_PI);  // a 400 mm loop, 1.25 mm segments
      const int n = 320;
      // μ = 25 mm: 400 mm >= 4π μ = 314 mm, Eq. 10 as it is.
      {
        SeamlineSide s = circle(r, n, hole);
        const NormalResult res = optimizeSeamlineNormals(s, 25 * scale);
        INFO(res.status.message);
        REQUIRE(res.status.ok());
        CHECK(res.angleFactor == 0.5);
        CHECK(check(s, 25 * scale, 0.5).worstExcess <= 1e-6);
      }
      // μ = 40 mm (the collar's neck at 2 mm, 17 mm allowance): the loop needs
      // 2π·40/400 = 0.628 d/μ; solved at 1.2 times that, its capture lines uncrossed.
      {
        SeamlineSide s = circle(r, n, hole);
        const double mu = 40 * scale;
        const NormalResult res = optimizeSeamlineNormals(s, mu);
        INFO(res.status.message);
        REQUIRE(res.status.ok());
        const double need = 2 * M_PI * mu / s.length();  // the polygon is a little shorter than the circle
        CHECK(res.angleFactor == Approx(1.2 * need));
        const Checked c = check(s, mu, res.angleFactor);
        CHECK(c.worstExcess <= 1e-6);
        CHECK(c.crossings == 0);
        CHECK(check(s, mu, 0.5).worstExcess > 0);  // Eq. 10's own 0.5 is not met: it cannot be
      }
      // μ = 60 mm: 0.94 d/μ needed, past the 0.9 a closed side may turn at.
      {
        SeamlineSide s = circle(r, n, hole);
        const NormalResult res = optimizeSeamlineNormals(s, 60 * scale);
        CHECK(res.status.code == ExitCode::BadInput);
        CHECK_THAT(res.status.message, Catch::Contains("closed seamline of") && Catch::Contains("too short"));
        CHECK(s.normals.size() == s.points.size());  // never unset
      }
      // With the factor lowered to the paper's, the 40 mm capture is refused as before.
      {
        SeamlineSide s = circle(r, n, hole);
        NormalOptions o;
        o.closedAngleFactor = 0.5;
        const NormalResult res = optimizeSeamlineNormals(s, 40 * scale, o);
        CHECK(res.status.code == ExitCode::BadInput);
        CHECK_THAT(res.status.message, Catch::Contains("Eq. 10 needs a loop of at least"));
      }
    }
}
