// Allowance outlines of pieces as simulators export them (issue 7): rotated islands with
// rounded coordinates, near-duplicate vertices, free edges meeting folded-back seams.
#include <catch2/catch.hpp>

#include <cmath>

#include "allowance/polygon_checks.h"
#include "fabric/tee_panel.h"
#include "trueseams/allowance/allowance.h"

using namespace trueseams;
using test::distToPolygon;

namespace {

bool isVertexOf(const Vec2d& p, const std::vector<Vec2d>& poly) {
  for (const auto& q : poly)
    if (q == p) return true;
  return false;
}

/// Largest distance from a vertex of either polygon to the other.
double hausdorff(const std::vector<Vec2d>& a, const std::vector<Vec2d>& b) {
  double h = 0;
  for (const auto& p : a) h = std::max(h, distToPolygon(p, b));
  for (const auto& p : b) h = std::max(h, distToPolygon(p, a));
  return h;
}

}  // namespace

TEST_CASE("free edges: cut line and seam line share their vertices exactly", "[allowance]") {
  // Cleaned independently, they differed by up to a micron where the cut runs on the seam
  // line, and fabric meshing ran away resolving the hair between them.
  for (double rot : {0.0, 33.0, 54.4, 168.5})
    for (double quantum : {0.0, 1e-4, 1e-3}) {
      test::TeePanelOptions to;
      to.rotationDeg = rot;
      to.quantum = quantum;
      const auto tee = test::makeTeePanel(to);
      const auto o = computeAllowanceOutline(tee.piece, 0, test::teeAllowance(tee));
      INFO("rotation " << rot << ", quantum " << quantum << ": " << o.status.message);
      REQUIRE(o.status.ok());
      CHECK(isSimplePolygon(o.cut));
      size_t shared = 0, hairs = 0;
      for (const auto& p : o.seamLine) {
        const double d = distToPolygon(p, o.cut);
        if (d > 1e-2) continue;
        if (isVertexOf(p, o.cut)) ++shared;
        else if (d > 1e-9) ++hairs;
      }
      for (const auto& p : o.cut) {
        const double d = distToPolygon(p, o.seamLine);
        if (d <= 1e-2 && !isVertexOf(p, o.seamLine) && d > 1e-9) ++hairs;
      }
      CHECK(hairs == 0);
      CHECK(shared >= 10);  // corners and the neckline
    }
}

TEST_CASE("a near-duplicate vertex at a corner does not bend the cut into a hook", "[allowance]") {
  // A 0.05 mm edge pointing anywhere used to set the mirrored corner's direction where the
  // shoulder's folded allowance meets the free neckline.
  test::TeePanelOptions to;
  to.rotationDeg = 33;
  const auto plain = test::makeTeePanel(to);
  const auto ref = computeAllowanceOutline(plain.piece, 0, test::teeAllowance(plain));
  REQUIRE(ref.status.ok());
  for (double angle : {120.0, 200.0, 250.0, 300.0}) {
    to.dupDistance = 0.05;
    to.dupAngleDeg = angle;
    const auto tee = test::makeTeePanel(to);
    const auto o = computeAllowanceOutline(tee.piece, 0, test::teeAllowance(tee));
    INFO("angle " << angle << ": " << o.status.message);
    REQUIRE(o.status.ok());
    CHECK(isSimplePolygon(o.cut));
    CHECK(hausdorff(o.cut, ref.cut) < 0.3);
  }
}

TEST_CASE("a mirrored corner is cut square at the mitre limit", "[allowance]") {
  // The top edge (a hem, folded back) meets a free edge that goes on almost straight (5°):
  // the mirror of that edge would make a spur w / tan 5° = 114 mm long.
  PolygonAllowanceInput in;
  const double t = 5 * M_PI / 180;
  in.polygon = {{0, 0}, {200, 0}, {200, 100}, {0, 100}, {-200 * std::cos(t), 100 - 200 * std::sin(t)}};
  in.width = {0, 0, 10, 0, 0};
  in.foldsBack = {0, 0, 1, 0, 0};
  AllowanceOptions opt;
  for (double limit : {2.0, 4.0}) {
    opt.mitreLimit = limit;
    const auto o = computePolygonAllowance(in, opt);
    REQUIRE(o.status.ok());
    CHECK(isSimplePolygon(o.cut));
    double beyond = 0;  // how far the hem's allowance (y > 100) reaches past the corner (0, 100)
    for (const auto& p : o.cut)
      if (p[1] > 100 + 1e-6) beyond = std::max(beyond, -p[0]);
    CHECK(beyond <= limit * 10 * (1 + 1e-9));
    CHECK(beyond > 0.99 * limit * 10);
  }
}
