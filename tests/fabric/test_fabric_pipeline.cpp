// Fabric meshing as `trueseams apply` runs it (refined supports, plan bands, fold lines),
// over the fixtures at several resolutions: every node must lie in its cut piece.
// Regressions: the T shape on a cylinder at 2 mm (a seam-line segment overlapping part of a
// cut segment made Delaunay_mesher_2 run away, nodes at 1e102) and the collar at 1 mm
// (hairline holes in the yoke's cut made the refinement hit its cap).
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "apps/cli_runner.h"
#include "trueseams/fixtures/fixtures.h"
#include "trueseams/pipeline/apply.h"

using namespace trueseams;

namespace {

const char* shapeName(FixtureShape shape) {
  return shape == FixtureShape::Flat ? "flat" : shape == FixtureShape::Cylinder ? "cylinder" : "sphere-cap";
}

/// The job of `trueseams fixture NAME --shape SHAPE -o DIR` as `trueseams apply` loads it.
/// Its plan resolution is then set by the caller: loadJob does not use it, so this is the
/// same as editing the plan file.
Job fixtureJobViaCli(const std::string& name, FixtureShape shape) {
  const std::string dir = test::tempFolder("fabric_pipeline");
  const auto run = test::runCli("fixture " + name + " --shape " + shapeName(shape) + " -o " + dir);
  INFO(run.err);
  REQUIRE(run.exitCode == 0);
  JobLoadResult jr = loadJob(dir + "/" + name + ".json");
  INFO(jr.status.message);
  REQUIRE(jr.status.ok());
  return jr.job;
}

double segmentDistance(const Vec2d& p, const Vec2d& a, const Vec2d& b) {
  const Vec2d d = b - a;
  const double l2 = d.sqrnorm();
  const double t = l2 > 0 ? std::clamp(((p - a) | d) / l2, 0.0, 1.0) : 0.0;
  return (p - (a + d * t)).norm();
}

/// Even-odd crossings of the rays from p over `ring`, and p's distance to it.
void ringTest(const Vec2d& p, const std::vector<Vec2d>& ring, bool& in, double& dist) {
  for (size_t i = 0; i < ring.size(); ++i) {
    const Vec2d& a = ring[i];
    const Vec2d& b = ring[(i + 1) % ring.size()];
    if ((a[1] > p[1]) != (b[1] > p[1]) && p[0] < (b[0] - a[0]) * (p[1] - a[1]) / (b[1] - a[1]) + a[0]) in = !in;
    dist = std::min(dist, segmentDistance(p, a, b));
  }
}

/// Number of nodes of `m` that are neither inside `o`'s cut piece (outer ring minus holes)
/// nor within `tol` of its cut line.
size_t nodesOutside(const FabricMesh& m, const AllowanceOutline& o, double tol) {
  size_t bad = 0;
  for (const auto& p : m.positions) {
    if (!std::isfinite(p[0]) || !std::isfinite(p[1])) {
      ++bad;
      continue;
    }
    bool in = false;
    double dist = std::numeric_limits<double>::max();
    ringTest(p, o.cut, in, dist);
    for (const auto& h : o.cutHoles) ringTest(p, h, in, dist);
    if (!in && dist > tol) ++bad;
  }
  return bad;
}

/// prepareFabric must succeed and keep every node in its cut piece, with band edges at
/// most the resolution.
void checkPrepared(Job job, double resolution) {
  job.plan.resolution = resolution;
  const PreparedFabric pf = prepareFabric(job);
  INFO(job.plan.path << " at " << resolution << " mm: " << pf.status.message);
  REQUIRE(pf.status.ok());
  REQUIRE(pf.fabric.size() == job.garment.pieces.size());
  for (size_t pi = 0; pi < pf.fabric.size(); ++pi) {
    const FabricMesh& m = pf.fabric[pi];
    const AllowanceOutline& o = pf.outlines[pi];
    INFO("piece " << job.garment.pieces[pi].name);
    REQUIRE(m.status.ok());
    // No hairline holes (the collar yoke's neckline allowance had ulp-wide slits that the
    // refinement chased without end at 1 mm).
    for (const auto& h : o.cutHoles) CHECK(std::abs(signedArea(h)) > 1e-9 * std::abs(o.area));
    CHECK(m.positions.size() > 3);
    CHECK(nodesOutside(m, o, 1e-9 * std::sqrt(std::abs(o.area)) + 1e-12) == 0);
    const FabricMeshStats st = fabricMeshStats(m);
    CHECK(st.area == Approx(o.area).epsilon(1e-6));
    CHECK(st.maxBandEdge <= resolution * (1 + 1e-9));
  }
}

}  // namespace

TEST_CASE("T shape on a cylinder at 2 mm: every fabric node stays in its cut piece (was: nodes at 1e102)",
          "[fabric][pipeline]") {
  checkPrepared(fixtureJobViaCli("t_shape", FixtureShape::Cylinder), 2.0);
}

TEST_CASE("T shape on a cylinder and a sphere cap: fabric meshing succeeds over a sweep of resolutions",
          "[fabric][pipeline]") {
  for (FixtureShape shape : {FixtureShape::Cylinder, FixtureShape::SphereCap}) {
    const Job job = fixtureJobViaCli("t_shape", shape);
    for (double r : {0.7, 1.0, 1.5, 2.0, 3.0, 4.0}) checkPrepared(job, r);
  }
}

TEST_CASE("collar at 1 mm: no hairline holes in the yoke's cut, fabric meshing succeeds", "[fabric][pipeline]") {
  checkPrepared(fixtureJobViaCli("collar", FixtureShape::Flat), 1.0);
}

TEST_CASE("every fixture and shape: fabric meshing succeeds at several resolutions", "[fabric][pipeline]") {
  for (const auto& name : fixtureNames())
    for (FixtureShape shape : {FixtureShape::Flat, FixtureShape::Cylinder, FixtureShape::SphereCap}) {
      const Job job = fixtureJobViaCli(name, shape);
      for (double r : {1.5, 3.0}) checkPrepared(job, r);
    }
}
