// The real GarmentCode skirt (read from the shared data folder): support refinement at its
// side seams, the §7.1 normal field, and layers at +-k thickness lifted intersection-free.
#include <catch2/catch.hpp>

#include <cstdio>

#include "lift/lift_test_support.h"
#include "trueseams/io/garment_reader.h"
#include "trueseams/lift/normal_field.h"
#include "trueseams/lift/support_refinement.h"

using namespace trueseams;
using namespace trueseams::lift;
using namespace lifttest;

TEST_CASE("the skirt refined at its seams lifts to intersection-free layers", "[lift]") {
  auto read = io::readGarment(std::string(TRUESEAMS_SHARED_DATA_DIR) +
                              "/garmentcode-skirt/skirt_maya_coords_sim.obj");
  REQUIRE(read.status.ok());
  Garment& g = read.garment;
  REQUIRE(g.seams.size() == 2);
  std::vector<RefinementBand> bands;
  for (const auto& s : g.seams) {
    bands.push_back({s.a, 6.0});
    bands.push_back({s.b, 6.0});
  }
  double areaBefore = 0;
  for (const auto& p : g.pieces) areaBefore += p.patternArea();
  SupportRefinementOptions ro;
  ro.targetEdgeLength = 3.0;  // coarser than the paper's 1 mm to keep the CGAL check quick
  ro.grading = 1.0;
  const auto rr = refineSupports(g, bands, ro);
  INFO(rr.status.message);
  REQUIRE(rr.status.ok());
  double areaAfter = 0;
  for (const auto& p : g.pieces) areaAfter += p.patternArea();
  CHECK(areaAfter == Approx(areaBefore).epsilon(1e-12));
  CHECK(rr.maxBandEdgeLength <= 3.0);
  REQUIRE(g.seams.size() == 2);
  for (const auto& s : g.seams) CHECK(s.a.segments == s.b.segments);

  SeamedSurface surf = buildSeamedSurface(g);
  const double t = 0.5;
  const auto problem = prepareNormalField(surf, std::vector<double>(surf.triangles.size(), 4 * t));
  const auto field = solveNormalField(problem, surf);
  INFO(field.status.message);
  REQUIRE(field.status.ok());
  CHECK(field.worstViolation <= 1e-4);
  std::vector<double> heights = {0};
  for (int k = 1; k <= 4; ++k) {
    heights.push_back(k * t);
    heights.push_back(-k * t);
  }
  const bool naive = liftedLayersIntersect(surf, averagedVertexNormals(surf), heights, 1);
  CHECK_FALSE(liftedLayersIntersect(surf, field.normals, heights, 1));
  std::printf("[lift] skirt: refinement %d -> %d triangles in %d rounds, %.2f s, min angle %.1f deg; "
              "normal field %d unknowns, %d constraints, %d violated by N-bar (worst %.3f rad), "
              "%d active, worst %.1e rad, %d iterations, %.2f s; naive layers %s\n",
              rr.trianglesBefore, rr.trianglesAfter, rr.rounds, rr.seconds, rr.minAngleDegrees,
              field.unknowns, field.constraints, field.violatedByReference,
              field.worstReferenceViolation, field.activeConstraints, field.worstViolation,
              field.iterations, field.seconds, naive ? "INTERSECT" : "clear");
}
