// Fabric meshing of outlines as simulators' exports give them (issue 7): a GarmentCode tee
// ran 97 s and 3.9 GB before failing; tee-like panels must mesh at 1 mm like any other, and
// a refinement that does run away must stop at its budget and say where.
#include <catch2/catch.hpp>

#include <cmath>

#include "fabric/tee_panel.h"
#include "trueseams/allowance/allowance.h"
#include "trueseams/fabric/fabric_mesh.h"
#include "trueseams/garment/boundary_range.h"

using namespace trueseams;

namespace {

/// CCW non-degenerate triangles covering the cut area, every node used.
void checkCover(const FabricMesh& m, double cutArea) {
  REQUIRE(m.status.ok());
  std::vector<char> used(m.positions.size(), 0);
  double area = 0;
  size_t flipped = 0;
  for (const auto& t : m.triangles) {
    const double a = 0.5 * orient2d(m.positions[t[0]], m.positions[t[1]], m.positions[t[2]]);
    flipped += a <= 0;
    area += a;
    for (int v : t) used[v] = 1;
  }
  CHECK(flipped == 0);
  CHECK(area == Approx(cutArea).epsilon(1e-9));
  CHECK(std::count(used.begin(), used.end(), 0) == 0);
}

}  // namespace

TEST_CASE("tee-like panels turned and rounded like simulator islands mesh at 1 mm", "[fabric]") {
  for (double rot : {33.0, 54.4, 168.5})
    for (double quantum : {1e-4, 1e-3}) {
      test::TeePanelOptions to;
      to.rotationDeg = rot;
      to.quantum = quantum;
      to.dupDistance = rot == 54.4 ? 0.05 : 0.0;
      const auto tee = test::makeTeePanel(to);
      const auto in = test::teeAllowance(tee);
      const auto o = computeAllowanceOutline(tee.piece, 0, in);
      REQUIRE(o.status.ok());
      FabricMeshOptions mo;
      mo.resolution = 1;
      const auto m = meshFabric(tee.piece, o, bandsFromSpecs(tee.piece, in.specs, 10), mo);
      INFO("rotation " << rot << ", quantum " << quantum << ": " << m.status.message);
      checkCover(m, o.area);
      double bandArea = 0;
      for (const auto& r : tee.seams) bandArea += 20 * rangeLength2d(tee.piece, r);
      const auto st = fabricMeshStats(m);
      CHECK(st.nodes < 3 * referenceNodeCount(o.area, bandArea, 1, meanPatternEdgeLength(tee.piece)));
      CHECK(st.maxBandEdge <= 1 + 1e-9);
    }
}

TEST_CASE("a seam line a hair off the cut line is merged into it", "[fabric]") {
  // The bottom seam edge ends 0.5 µm above the cut's bottom edge: two constraints 300 mm
  // long and a hair apart, which Delaunay refinement resolves with millions of nodes.
  AllowanceOutline o;
  o.piece = 0;
  o.cut = {{0, 0}, {310, 0}, {310, 200}, {0, 200}};
  o.seamLine = {{0, 0}, {300, 5e-4}, {300, 200}, {0, 200}};
  o.area = 310 * 200;
  SeamBand b;
  b.operation = 0;
  b.seamLine = {{300, 5e-4}, {300, 200}};
  b.captureInside = 10;
  b.captureOutside = 10;
  FabricMeshOptions mo;
  mo.coarseSize = 20;
  const auto m = meshFabricOutline(o, {b}, mo);
  INFO(m.status.message);
  checkCover(m, o.area);
  CHECK(fabricMeshStats(m).nodes < 3 * referenceNodeCount(o.area, 200 * 20, 1, 20));
}

TEST_CASE("a runaway refinement stops at its work budget and names the corner", "[fabric]") {
  // A crack 100 mm long and 10 nm wide: no mesh of bounded size respects it.
  AllowanceOutline o;
  o.piece = 0;
  o.cut = {{0, 0}, {300, 0}, {300, 200}, {0, 200}};
  o.cutHoles = {{{100, 100}, {150, 100 + 1e-5}, {200, 100}}};
  o.seamLine = o.cut;
  o.area = 300 * 200;
  FabricMeshOptions mo;
  mo.coarseSize = 20;
  const auto m = meshFabricOutline(o, {}, mo);
  CHECK(m.status.code == ExitCode::BadInput);
  CHECK(m.positions.empty());
  INFO(m.status.message);
  CHECK(m.status.message.find("budget") != std::string::npos);
  CHECK(m.status.message.find("hole corner") != std::string::npos);
}
