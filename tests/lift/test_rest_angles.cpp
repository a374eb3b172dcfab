#include <catch2/catch.hpp>

#include <cmath>

#include "trueseams/lift/rest_angles.h"

using namespace trueseams;
using namespace trueseams::lift;

namespace {

/// Two triangles on edge 0-1 (along x), (0, 1, 2) on +y and (1, 0, 3) on −y, both
/// counter-clockwise seen from +z. Folded: node 3 turned about the edge by `phi` towards +z
/// (the faces' normal side). `reversed` lists each triangle's corners starting elsewhere and
/// the edge's nodes swapped, so that the edge runs the other way in its first half-edge.
struct Hinge {
  std::vector<std::array<int, 3>> triangles;
  std::vector<Vec3d> folded, unfolded;
};

Hinge hinge(double phi, double scale, bool reversed) {
  Hinge h;
  const int a = reversed ? 1 : 0, b = reversed ? 0 : 1;  // node numbers of x = 0 and x = 1
  h.unfolded.resize(4);
  h.unfolded[a] = Vec3d(0, 0, 0) * scale;
  h.unfolded[b] = Vec3d(1, 0, 0) * scale;
  h.unfolded[2] = Vec3d(0.5, 1, 0) * scale;
  h.unfolded[3] = Vec3d(0.5, -1, 0) * scale;
  h.folded = h.unfolded;
  h.folded[3] = Vec3d(0.5, -std::cos(phi), std::sin(phi)) * scale;
  if (reversed) h.triangles = {{{2, a, b}}, {{3, b, a}}};
  else h.triangles = {{{a, b, 2}}, {{b, a, 3}}};
  return h;
}

}  // namespace

TEST_CASE("a hinge folded by phi rests at phi on its one interior edge, at any scale and corner order", "[lift]") {
  for (const double scale : {1e-3, 1.0, 1e3})
    for (const bool reversed : {false, true})
      for (const double phi : {0.3, -0.7, 2.5}) {
        CAPTURE(scale, reversed, phi);
        const Hinge h = hinge(phi, scale, reversed);
        const std::vector<RestAngle> r = ironingRestAngles(h.triangles, h.folded, h.unfolded);
        REQUIRE(r.size() == 1);  // the boundary edges have one face each
        CHECK(r[0].a == 0);
        CHECK(r[0].b == 1);
        CHECK(r[0].angle == Approx(phi).margin(1e-12));
        // The raw-range form over the same arrays says the same.
        const std::vector<RestAngle> p =
            ironingRestAngles(h.triangles, h.folded.data(), h.unfolded.data(), h.folded.size());
        REQUIRE(p.size() == 1);
        CHECK((p[0].a == r[0].a && p[0].b == r[0].b && p[0].angle == r[0].angle));
      }
}

TEST_CASE("rest angles skip folds under the threshold and edges of three faces", "[lift]") {
  const Hinge slight = hinge(1e-5, 1.0, false);
  CHECK(ironingRestAngles(slight.triangles, slight.folded, slight.unfolded).empty());
  CHECK(ironingRestAngles(slight.triangles, slight.folded, slight.unfolded, 1e-6).size() == 1);

  Hinge three = hinge(0.5, 1.0, false);
  three.unfolded.push_back(Vec3d(0.5, 0.5, 1));
  three.folded.push_back(Vec3d(0.5, 0.5, 1));
  three.triangles.push_back({{0, 1, 4}});  // a third face on edge 0-1: not a manifold edge
  CHECK(ironingRestAngles(three.triangles, three.folded, three.unfolded).empty());
}
