// SeamlineSide's geometry: the skew of its normals against the seamline's own normal,
// which the fold takes out of Eq. 6 (fold/sew.cpp).
#include <catch2/catch.hpp>

#include <cmath>

#include "seamline/seamline_test_support.h"
#include "trueseams/seamline/seamline.h"

using namespace trueseams;
using namespace trueseams::seamline;

namespace {

Vec2d unit(double degrees) { return Vec2d(std::cos(degrees * M_PI / 180), std::sin(degrees * M_PI / 180)); }

}  // namespace

TEST_CASE("a seamline's normals are unskewed where they are its own, skewed by the pinned angle at a pinned end",
          "[seamline]") {
  for (double scale : {1e-3, 1.0, 1e3}) {
    INFO("scale " << scale);
    const std::vector<Vec2d> line{{0, 0}, {10 * scale, 0}, {20 * scale, 0}, {30 * scale, 0}};
    // Normals along +y, the last one pinned 40° towards +x (along an earlier seam).
    SeamlineSide s = test::oneChunkSide(line, {unit(90), unit(90), unit(90), unit(50)});
    CHECK(s.normalCosine(0, 0.5) == Approx(1.0));
    CHECK(s.normalCosine(1, 0.0) == Approx(1.0));
    CHECK(s.normalCosine(2, 0.0) == Approx(1.0));
    CHECK(s.normalCosine(2, 1.0) == Approx(std::cos(40 * M_PI / 180)));
    CHECK(s.normalCosine(2, 0.5) == Approx(std::cos(20 * M_PI / 180)));  // the blend bisects
    CHECK(s.normalCosine(2, 3.0) == Approx(std::cos(40 * M_PI / 180)));  // an extension keeps the end normal
    // The same with the normals pointing the other way (a side running the other way).
    SeamlineSide t = test::oneChunkSide(line, {unit(-90), unit(-90), unit(-90), unit(-50)});
    CHECK(t.normalCosine(2, 1.0) == Approx(std::cos(40 * M_PI / 180)));
  }
}

TEST_CASE("a curved or closed seamline's bisector normals are its own: no skew at its corners", "[seamline]") {
  // A regular polygon around the origin, normals out along the bisectors, open and closed.
  const int n = 12;
  std::vector<Vec2d> pts, nrm;
  for (int k = 0; k <= n; ++k) {
    const double a = 360.0 * k / n;
    pts.push_back(100.0 * unit(a));
    nrm.push_back(unit(a));
  }
  for (bool closed : {false, true}) {
    INFO("closed " << closed);
    const SeamlineSide s = test::oneChunkSide(pts, nrm, closed);
    for (int seg = 0; seg < s.segments(); ++seg)
      for (double a : {0.0, 0.5, 1.0}) {
        // An open end has only its segment, whose perpendicular is half a corner (15°) off
        // the bisector there, and half that halfway along.
        const bool endSegment = !closed && (seg == 0 || seg == s.segments() - 1);
        const double fromEnd = seg == 0 ? a : 1 - a;
        const double skew = endSegment ? 15.0 * (1 - fromEnd) : 0.0;
        CHECK(s.normalCosine(seg, a) == Approx(std::cos(skew * M_PI / 180)).epsilon(1e-9));
      }
  }
}
