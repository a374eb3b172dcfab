#include <catch2/catch.hpp>

#include "trueseams/fixtures/fixture_plan.h"
#include "trueseams/fixtures/fixtures.h"
#include "trueseams/plan/plan_reader.h"
#include "trueseams/plan/resolve.h"

using namespace trueseams;

namespace {
Plan planWith(const std::string& body) {
  auto r = parsePlan(R"({"format": "trueseams/1", "garment": {"mesh": "g.obj"}, )" + body + "}", "p.json");
  INFO(r.status.message);
  REQUIRE(r.status.ok());
  return r.plan;
}
}  // namespace

TEST_CASE("a default seam covers every detected seam the plan does not list, first", "[plan]") {
  const Garment g = makeTShape();
  REQUIRE(g.seams.size() == 3);
  const Plan plan = planWith(R"("defaults": {"seam": {"type": "SSa 1.01", "stitch": 101}},
    "operations": [{"op": "seam", "type": "SSa 1.01", "stitch": 304, "between": ["A", "B"]}])");
  const ResolvedPlan r = resolvePlan(plan, g);
  REQUIRE(r.status.ok());
  REQUIRE(r.operations.size() == 3);
  CHECK(r.operations[0].fromDefault);
  CHECK(r.operations[1].fromDefault);
  CHECK_FALSE(r.operations[2].fromDefault);
  CHECK(r.operations[2].op.stitchType == 304);
  CHECK(r.uncoveredSeams.empty());
  // Without a default, the two unlisted seams are reported, not sewn.
  const ResolvedPlan bare = resolvePlan(planWith(R"("operations": [{"op": "seam", "type": "SSa 1.01", "between": ["A", "B"]}])"), g);
  REQUIRE(bare.status.ok());
  CHECK(bare.operations.size() == 1);
  CHECK(bare.uncoveredSeams.size() == 2);
}

TEST_CASE("the fixture plans resolve to the fixtures' own construction", "[plan]") {
  for (const auto& name : fixtureNames()) {
    INFO(name);
    const auto fx = buildFixture(name);
    REQUIRE(fx);
    const Plan plan = fixturePlan(*fx, "g.obj");
    const ResolvedPlan r = resolvePlan(plan, fx->garment);
    INFO(r.status.message);
    REQUIRE(r.status.ok());
    REQUIRE(r.operations.size() == fx->construction.ops.size());
    for (size_t i = 0; i < r.operations.size(); ++i) {
      const auto& fo = fx->construction.ops[i];
      const auto& ro = r.operations[i];
      if (fo.kind == "fold") {
        CHECK(ro.op.kind == OperationKind::PieceFold);
        CHECK(ro.foldPiece == fx->garment.findPiece(fo.piece));
        continue;
      }
      REQUIRE(ro.sides.size() == 2);
      REQUIRE(ro.sides[0].size() == fo.sideA.size());
      for (size_t k = 0; k < fo.sideA.size(); ++k) CHECK(ro.sides[0][k] == *chunkRange(fx->garment, fo.sideA[k]));
      for (size_t k = 0; k < fo.sideB.size(); ++k) CHECK(ro.sides[1][k] == *chunkRange(fx->garment, fo.sideB[k]));
    }
  }
}

TEST_CASE("between a piece and itself gives the self seam's two sides", "[plan]") {
  const Garment g = makeTube();
  const ResolvedPlan r = resolvePlan(planWith(R"("operations": [{"op": "seam", "type": "SSa 1.01", "between": ["tube", "tube"]}])"), g);
  REQUIRE(r.status.ok());
  REQUIRE(r.operations.size() == 1);
  CHECK(r.operations[0].sides[0][0] == g.seams[0].a);
  CHECK(r.operations[0].sides[1][0] == g.seams[0].b);
}

TEST_CASE("point chunks snap to the boundary at any scale; from == to is the whole loop", "[plan]") {
  for (double scale : {1e-3, 1.0, 1e3}) {
    FixtureOptions fo;
    fo.scale = scale;
    const Garment g = makeTwoPanels(fo);
    const int a = g.findPiece("A");
    REQUIRE(a >= 0);
    Plan plan = planWith(R"("operations": [{"op": "hem", "type": "EFa 6.02.01", "side": {"piece": "A", "from": [0, 0], "to": [200, 0]}},
      {"op": "hem", "type": "EFa 6.02.01", "side": {"piece": "A", "from": [0, 300], "to": [0, 300]}}])");
    for (auto& op : plan.operations)
      for (auto& c : op.sides[0]) { c.from *= scale; c.to *= scale; }
    const ResolvedPlan r = resolvePlan(plan, g);
    INFO(r.status.message);
    REQUIRE(r.status.ok());
    const BoundaryRange& bottom = r.operations[0].sides[0][0];
    CHECK(rangeLength2d(g.pieces[a], bottom) == Approx(200.0 * scale));
    const BoundaryRange& whole = r.operations[1].sides[0][0];
    CHECK(whole.segments == static_cast<int>(g.pieces[a].boundary[whole.loop].vertices.size()));
    CHECK(rangeLength2d(g.pieces[a], whole) == Approx(1000.0 * scale));
  }
}
