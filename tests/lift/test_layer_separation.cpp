#include <catch2/catch.hpp>

#include <cmath>

#include "lift/lift_test_support.h"
#include "trueseams/lift/layer_separation.h"
#include "trueseams/lift/lift.h"

using namespace trueseams;
using namespace trueseams::lift;
using namespace lifttest;

namespace {

struct LeaningCase {
  SeamedSurface surface;
  std::vector<Vec3d> normals;
  std::vector<FabricNodeSupport> nodes;  // the drape's layer (h 0), then the one under it
  std::vector<FabricMesh> fabric;
  std::vector<int> offset;
  std::vector<Vec3d> positions;
};

/// A flat 40 x 4 mm strip (×scale) with a field that swings from 85° one way to 85° the
/// other about x = 20 mm over a few mm (as a seam junction's field does, where the drape's
/// faces turn through nearly a half sphere), a layer at h 0 and one at h = −depth lifted
/// along it.
LeaningCase leaning(double scale, double swing, double depth) {
  LeaningCase c;
  const Garment g = scaled(singlePiece(40, 4, 1.0, [](const Vec2d& q) { return Vec3d(q[0], q[1], 0); }), scale);
  c.surface = buildSeamedSurface(g);
  for (const Vec3d& p : c.surface.points) {
    const double phi = swing * std::tanh((p[0] / scale - 20) / 2);
    c.normals.push_back(Vec3d(std::sin(phi), 0, std::cos(phi)));
  }
  c.offset.push_back(0);
  for (double h : {0.0, -depth * scale}) {
    const Layer L = sampleLayer(c.surface, 4, h);
    FabricMesh m;
    m.triangles = L.triangles;
    c.fabric.push_back(m);
    c.nodes.insert(c.nodes.end(), L.nodes.begin(), L.nodes.end());
    c.offset.push_back(c.offset.back() + static_cast<int>(L.nodes.size()));
  }
  c.offset.pop_back();
  c.positions = liftNodes(c.surface, c.normals, c.nodes).positions;
  return c;
}

/// Adds a layer of one triangle across the whole strip at h = +5 mm (×scale): above the
/// drape's layer, crossing nothing, over hundreds of the grid's cells.
void addHugeTriangle(LeaningCase& c, double scale) {
  const int n0 = static_cast<int>(c.nodes.size());
  auto corner = [&](double x, double y) {
    FabricNodeSupport best;
    double bestD = 1e300;
    for (size_t t = 0; t < c.surface.triangles.size(); ++t)
      for (int k = 0; k < 3; ++k) {
        const double d = (c.surface.points[c.surface.triangles[t][k]] - Vec3d(x, y, 0) * scale).norm();
        if (d < bestD) {
          bestD = d;
          best.piece = c.surface.trianglePiece[t];
          best.face = c.surface.triangleFace[t];
          best.bary = {k == 0 ? 1.0 : 0.0, k == 1 ? 1.0 : 0.0, k == 2 ? 1.0 : 0.0};
        }
      }
    best.h = 5 * scale;
    return best;
  };
  for (const auto& [x, y] : {std::pair<double, double>{0, 0}, {40, 0}, {40, 4}}) c.nodes.push_back(corner(x, y));
  FabricMesh m;
  m.triangles = {{0, 1, 2}};
  c.fabric.push_back(m);
  c.offset.push_back(n0);
  c.positions = liftNodes(c.surface, c.normals, c.nodes).positions;
}

bool crossing(const LeaningCase& c) {
  std::vector<std::array<int, 3>> tris;
  for (size_t m = 0; m < c.fabric.size(); ++m)
    for (const auto& t : c.fabric[m].triangles) tris.push_back({c.offset[m] + t[0], c.offset[m] + t[1], c.offset[m] + t[2]});
  return layersIntersect({c.positions}, tris);
}

}  // namespace

TEST_CASE("layer separation re-lifts a layer the field folds onto itself along one direction, at every scale, the "
          "drape's own layer stays where it is",
          "[lift]") {
  const double swing = 85 * M_PI / 180;
  std::vector<int> found, moved;
  for (double s : {1e-3, 1.0, 1e3}) {
    INFO("scale " << s);
    LeaningCase c = leaning(s, swing, 3);
    REQUIRE(c.positions.size() == c.nodes.size());
    // The field turns by ~0.74 rad/mm at x = 20 mm: at 3 mm under the drape the layer's
    // offsets cross (Eq. 11 would bound the turn by 0.5 d / h_max; this field ignores it).
    REQUIRE(crossing(c));
    const std::vector<Vec3d> lifted = c.positions;
    const LayerSeparationResult r = separateLayers(c.surface, c.normals, c.nodes, c.fabric, c.offset, c.positions);
    CHECK(r.found > 0);
    CHECK(r.left == 0);
    CHECK_FALSE(crossing(c));
    CHECK(r.rounds >= 1);
    REQUIRE_FALSE(r.moved.empty());
    for (size_t i = 0; i < c.offset[1]; ++i) CHECK(c.positions[i] == lifted[i]);  // h 0: on the drape
    double largest = 0;
    for (const auto& [node, d] : r.moved) {
      CHECK(node >= c.offset[1]);
      CHECK((c.positions[node] - lifted[node] - d).norm() <= 1e-12 * s);
      largest = std::max(largest, d.norm());
    }
    CHECK(largest == Approx(r.largestMove));
    CHECK(r.largestMove <= 2 * 3 * s);  // within |h| of the surface point, like the lift
    found.push_back(r.found);
    moved.push_back(static_cast<int>(r.moved.size()));
  }
  // Pairs that only touch come and go with rounding (measured 92, 94, 92); the re-lift
  // does not.
  CHECK(std::abs(found[0] - found[1]) * 20 <= found[1]);
  CHECK(std::abs(found[2] - found[1]) * 20 <= found[1]);
  CHECK(moved[0] == moved[1]);
  CHECK(moved[2] == moved[1]);
}

TEST_CASE("layer separation leaves a lift alone where it is clean: a field near the faces' normals, or a leaning one "
          "whose layers do not cross",
          "[lift]") {
  for (const auto& [swing, depth] : {std::pair<double, double>{30 * M_PI / 180, 3}, {85 * M_PI / 180, 0.05}}) {
    LeaningCase c = leaning(1, swing, depth);
    REQUIRE_FALSE(crossing(c));
    const std::vector<Vec3d> lifted = c.positions;
    const LayerSeparationResult r = separateLayers(c.surface, c.normals, c.nodes, c.fabric, c.offset, c.positions);
    CHECK(r.found == 0);
    CHECK(r.moved.empty());
    CHECK(c.positions == lifted);
    if (swing < 1) CHECK(r.tested == 0);  // nothing leans: nothing even looked at
  }
}

TEST_CASE("layer separation tests a triangle over hundreds of grid cells against every other, with the same result",
          "[lift]") {
  const double swing = 85 * M_PI / 180;
  for (double s : {1e-3, 1.0, 1e3}) {
    INFO("scale " << s);
    LeaningCase plain = leaning(s, swing, 3), huge = leaning(s, swing, 3);
    addHugeTriangle(huge, s);
    REQUIRE(crossing(huge));
    const LayerSeparationResult a =
        separateLayers(plain.surface, plain.normals, plain.nodes, plain.fabric, plain.offset, plain.positions);
    const LayerSeparationResult b =
        separateLayers(huge.surface, huge.normals, huge.nodes, huge.fabric, huge.offset, huge.positions);
    CHECK(b.found == a.found);
    CHECK(b.left == 0);
    CHECK_FALSE(crossing(huge));
    CHECK(b.moved.size() == a.moved.size());
    for (size_t i = 0; i < plain.positions.size(); ++i) CHECK(huge.positions[i] == plain.positions[i]);
  }
}
