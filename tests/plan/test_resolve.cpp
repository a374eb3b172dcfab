#include <catch2/catch.hpp>

#include <cstdio>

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
      CHECK(ro.op.kind == (fo.kind == "hem" ? OperationKind::EdgeFinish : OperationKind::Seam));
      REQUIRE(ro.sides.size() == (fo.kind == "hem" ? 1u : 2u));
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

TEST_CASE("point chunks snap to the boundary at any scale, from == to is the whole loop", "[plan]") {
  for (double scale : {1e-3, 1.0, 1e3}) {
    FixtureOptions fo;
    fo.scale = scale;
    const Garment g = makeTwoPanels(fo);
    const int a = g.findPiece("A");
    REQUIRE(a >= 0);
    // Two plans: the hems overlap, and an edge takes one operation.
    auto resolveScaled = [&](const std::string& ops) {
      Plan plan = planWith(ops);
      for (auto& op : plan.operations)
        for (auto& c : op.sides[0]) { c.from *= scale; c.to *= scale; }
      ResolvedPlan r = resolvePlan(plan, g);
      INFO(r.status.message);
      REQUIRE(r.status.ok());
      return r;
    };
    const ResolvedPlan r0 = resolveScaled(
        R"("operations": [{"op": "hem", "type": "EFa 6.02.01", "side": {"piece": "A", "from": [0, 0], "to": [200, 0]}}])");
    const BoundaryRange& bottom = r0.operations[0].sides[0][0];
    CHECK(rangeLength2d(g.pieces[a], bottom) == Approx(200.0 * scale));
    const ResolvedPlan r1 = resolveScaled(
        R"("operations": [{"op": "hem", "type": "EFa 6.02.01", "side": {"piece": "A", "from": [0, 300], "to": [0, 300]}}])");
    const BoundaryRange& whole = r1.operations[0].sides[0][0];
    CHECK(whole.segments == static_cast<int>(g.pieces[a].boundary[whole.loop].vertices.size()));
    CHECK(rangeLength2d(g.pieces[a], whole) == Approx(1000.0 * scale));
  }
}

TEST_CASE("a boundary edge sewn by two operations is refused naming both", "[plan]") {
  const Garment g = makeTShape();
  // The same operation twice.
  auto twice = resolvePlan(planWith(R"("operations": [
    {"op": "seam", "name": "bar", "type": "SSa 1.01", "between": ["A", "B"]},
    {"op": "seam", "name": "bar again", "type": "SSa 1.01", "between": ["A", "B"]}])"), g);
  CHECK(twice.status.code == ExitCode::BadInput);
  INFO(twice.status.message);
  CHECK(twice.status.message.find("/operations/1") != std::string::npos);
  CHECK(twice.status.message.find("/operations/0 (\"bar\")") != std::string::npos);
  CHECK(twice.status.message.find("piece \"") != std::string::npos);
  // A hem on a sewn edge.
  const int a = g.findPiece("A");
  REQUIRE(a >= 0);
  const auto& r = g.seams[0].a.piece == a ? g.seams[0].a : g.seams[0].b;
  const auto vs = rangeVertices(g.pieces[a], r);
  const Vec2d p0 = g.pieces[a].pattern(vs.front()), p1 = g.pieces[a].pattern(vs.back());
  char hem[512];
  std::snprintf(hem, sizeof hem,
                R"("operations": [{"op": "seam", "type": "SSa 1.01", "between": ["%s", "%s"]},
                   {"op": "hem", "type": "EFa 6.02.01", "side": {"piece": "A", "from": [%.17g, %.17g], "to": [%.17g, %.17g]}}])",
                g.pieces[g.seams[0].a.piece].name.c_str(), g.pieces[g.seams[0].b.piece].name.c_str(), p0[0], p0[1], p1[0], p1[1]);
  auto hemmed = resolvePlan(planWith(hem), g);
  INFO(hemmed.status.message);
  CHECK(hemmed.status.code == ExitCode::BadInput);
  CHECK(hemmed.status.message.find("/operations/1") != std::string::npos);
  CHECK(hemmed.status.message.find("/operations/0") != std::string::npos);
  // A listed hem keeps the default seam off its edges instead.
  std::snprintf(hem, sizeof hem,
                R"("defaults": {"seam": {"type": "SSa 1.01"}},
                   "operations": [{"op": "hem", "type": "EFa 6.02.01", "side": {"piece": "A", "from": [%.17g, %.17g], "to": [%.17g, %.17g]}}])",
                p0[0], p0[1], p1[0], p1[1]);
  auto defaulted = resolvePlan(planWith(hem), g);
  INFO(defaulted.status.message);
  REQUIRE(defaulted.status.ok());
  CHECK(defaulted.operations.size() == g.seams.size());  // one default seam fewer, plus the hem
}

TEST_CASE("a fabric no seam can fold is refused naming it", "[plan]") {
  const Garment g = makeTwoPanels();
  // 10 mm allowance: a turn of T takes π T / 2, so up to 6.36 mm folds.
  auto ok = resolvePlan(planWith(R"("fabrics": [{"name": "felt", "thickness": 6}],
    "defaults": {"seam": {"type": "SSa 1.01", "allowance": 10}})"), g);
  INFO(ok.status.message);
  CHECK(ok.status.ok());
  auto thick = resolvePlan(planWith(R"("fabrics": [{"name": "felt", "thickness": 7}],
    "defaults": {"seam": {"type": "SSa 1.01", "allowance": 10}})"), g);
  INFO(thick.status.message);
  CHECK(thick.status.code == ExitCode::BadInput);
  CHECK(thick.status.message.find("/fabrics/0/thickness") != std::string::npos);
  CHECK(thick.status.message.find("\"felt\"") != std::string::npos);
  // Only the pieces that use the fabric count: a thick fabric on no sewn piece is fine.
  auto unused = resolvePlan(planWith(R"("fabrics": [{"name": "thin", "thickness": 0.5}, {"name": "felt", "thickness": 40}],
    "defaults": {"seam": {"type": "SSa 1.01"}})"), g);
  INFO(unused.status.message);
  CHECK(unused.status.ok());
  auto used = resolvePlan(planWith(R"("fabrics": [{"name": "thin", "thickness": 0.5}, {"name": "felt", "thickness": 40}],
    "pieces": {"B": {"fabric": "felt"}}, "defaults": {"seam": {"type": "SSa 1.01"}})"), g);
  CHECK(used.status.code == ExitCode::BadInput);
  CHECK(used.status.message.find("/fabrics/1/thickness") != std::string::npos);
}
