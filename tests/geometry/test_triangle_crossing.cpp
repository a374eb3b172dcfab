#include <catch2/catch.hpp>

#include "trueseams/geometry/triangle_crossing.h"

using namespace trueseams;
using geometry::trianglesCross;

namespace {

using Corners = std::array<Vec3d, 3>;

Corners scaled(Corners c, double s) {
  for (auto& p : c) p *= s;
  return c;
}

}  // namespace

TEST_CASE("triangles cross as CGAL's self-intersection test decides, at every scale", "[geometry]") {
  const std::array<int, 3> a{{0, 1, 2}}, b{{3, 4, 5}};
  for (double s : {1e-3, 1.0, 1e3}) {
    INFO("scale " << s);
    const Corners flat{{Vec3d(0, 0, 0), Vec3d(1, 0, 0), Vec3d(0, 1, 0)}};
    // Through it, apart above it, touching it at one point, lying in its plane beside it.
    const Corners through{{Vec3d(0.2, 0.2, -1), Vec3d(0.2, 0.2, 1), Vec3d(0.3, -1, 0)}};
    const Corners above{{Vec3d(0, 0, 1e-6), Vec3d(1, 0, 1e-6), Vec3d(0, 1, 1e-6)}};
    const Corners touching{{Vec3d(0.25, 0.25, 0), Vec3d(0.25, 0.25, 1), Vec3d(1, 1, 1)}};
    const Corners beside{{Vec3d(1, 1, 0), Vec3d(2, 1, 0), Vec3d(1, 2, 0)}};
    CHECK(trianglesCross(a, scaled(flat, s), b, scaled(through, s)));
    CHECK(trianglesCross(b, scaled(through, s), a, scaled(flat, s)));
    CHECK_FALSE(trianglesCross(a, scaled(flat, s), b, scaled(above, s)));
    CHECK(trianglesCross(a, scaled(flat, s), b, scaled(touching, s)));
    CHECK_FALSE(trianglesCross(a, scaled(flat, s), b, scaled(beside, s)));

    // Sharing corner 0: meeting there only, or its opposite edge piercing the other.
    const std::array<int, 3> c{{0, 6, 7}};
    const Corners fan{{Vec3d(0, 0, 0), Vec3d(1, 1, 1), Vec3d(-1, 1, 1)}};
    const Corners pierce{{Vec3d(0, 0, 0), Vec3d(0.3, 0.3, -1), Vec3d(0.3, 0.3, 1)}};
    CHECK_FALSE(trianglesCross(a, scaled(flat, s), c, scaled(fan, s)));
    CHECK(trianglesCross(a, scaled(flat, s), c, scaled(pierce, s)));

    // Sharing edge 0-1: a fold of any angle is not a crossing, folded flat onto it is.
    const std::array<int, 3> d{{1, 0, 8}};
    const Corners folded{{Vec3d(1, 0, 0), Vec3d(0, 0, 0), Vec3d(0.5, -1, 0.3)}};
    const Corners unfolded{{Vec3d(1, 0, 0), Vec3d(0, 0, 0), Vec3d(0.5, -1, 0)}};
    const Corners ontoIt{{Vec3d(1, 0, 0), Vec3d(0, 0, 0), Vec3d(0.5, 0.5, 0)}};
    CHECK_FALSE(trianglesCross(a, scaled(flat, s), d, scaled(folded, s)));
    CHECK_FALSE(trianglesCross(a, scaled(flat, s), d, scaled(unfolded, s)));
    CHECK(trianglesCross(a, scaled(flat, s), d, scaled(ontoIt, s)));

    // The same triangle twice.
    CHECK(trianglesCross(a, scaled(flat, s), a, scaled(flat, s)));
  }
}
