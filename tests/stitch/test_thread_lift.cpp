#include <catch2/catch.hpp>

#include <cmath>

#include "lift/lift_test_support.h"
#include "trueseams/stitch/thread_lift.h"

using namespace trueseams;
using namespace lifttest;

TEST_CASE("thread points ride a layer separation's re-lift as the fabric nodes around them do, at every scale",
          "[stitch][lift]") {
  for (double s : {1e-3, 1.0, 1e3}) {
    INFO("scale " << s);
    // A flat 4 x 4 mm piece, field +z; one fabric triangle over its first surface triangle,
    // one thread point on it at h = -0.5 mm.
    const Garment g = scaled(singlePiece(4, 4, 1.0, [](const Vec2d& q) { return Vec3d(q[0], q[1], 0); }), s);
    const lift::SeamedSurface surface = lift::buildSeamedSurface(g);
    const std::vector<Vec3d> normals(surface.points.size(), Vec3d(0, 0, 1));
    FabricMesh m;
    m.triangles = {{0, 1, 2}};
    const std::vector<FabricMesh> fabric{m};
    const std::vector<int> offset{0};
    stitch::StitchResult result;
    result.threads.resize(1);
    stitch::ThreadPoint p;
    p.anchor.mesh = 0;
    p.anchor.triangle = 0;
    p.anchor.bary = Vec3d(0.5, 0.25, 0.25);
    result.threads[0].points = {p};
    lift::FabricNodeSupport sp;
    sp.piece = 0;
    sp.face = 0;
    sp.bary = {1.0 / 3, 1.0 / 3, 1.0 / 3};
    sp.h = -0.5 * s;
    const std::vector<std::vector<lift::FabricNodeSupport>> supports{{sp}};
    const lift::LiftResult lifted = lift::liftNodes(surface, normals, supports[0]);
    REQUIRE(lifted.status.ok());
    const Vec3d base = lifted.positions[0] - sp.h * Vec3d(0, 0, 1);
    const Vec3d tilted = Vec3d(1, 0, 1) / std::sqrt(2.0);

    // Corners fully re-lifted along `tilted`: the point goes along it too.
    std::vector<std::vector<Vec3d>> world{{lifted.positions[0]}};
    std::vector<lift::LayerBlend> blends{{0, 1.0, tilted}, {1, 1.0, tilted}, {2, 1.0, tilted}};
    stitch::moveThreadsWithFabric(result, supports, surface, normals, fabric, offset, blends, world);
    CHECK((world[0][0] - (base + sp.h * tilted)).norm() <= 1e-12 * s);

    // Half way into the blend on every corner: half way between the field and `tilted`.
    world = {{lifted.positions[0]}};
    for (auto& b : blends) b.weight = 0.5;
    stitch::moveThreadsWithFabric(result, supports, surface, normals, fabric, offset, blends, world);
    const Vec3d half = (Vec3d(0, 0, 1) + tilted).normalize();
    CHECK((world[0][0] - (base + sp.h * half)).norm() <= 1e-12 * s);

    // No corner reached by a re-lift: the point stays where Eq. 8 put it.
    world = {{lifted.positions[0]}};
    const std::vector<lift::LayerBlend> elsewhere{{7, 1.0, tilted}};
    stitch::moveThreadsWithFabric(result, supports, surface, normals, fabric, offset, elsewhere, world);
    CHECK(world[0][0] == lifted.positions[0]);
  }
}
