#include <catch2/catch.hpp>

#include "trueseams/plan/plan_reader.h"
#include "trueseams/plan/plan_writer.h"

using namespace trueseams;

TEST_CASE("a plan written and read back is the same plan", "[plan]") {
  const char* text = R"({"format": "trueseams/1", "units": "cm", "garment": {"mesh": "g.obj", "mesh_units": "m",
    "layout": "pieces", "weld_tolerance": 0.05, "pattern": "p.json"},
    "resolution": 0.2, "fabrics": [{"name": "a", "thickness": 0.05}, {"name": "b", "thickness": 0.1, "right": "#102030"}],
    "pieces": {"front": {"fabric": "b"}},
    "defaults": {"seam": {"type": "LSb 2.02.01", "variation": "b-over-a", "allowance": [1, 2]}},
    "operations": [
      {"op": "seam", "type": "SSa 1.01", "variation": "side-b/outside", "stitch": 504,
       "sides": [[{"piece": "front", "from": [0, 0], "to": [0, 30]}, {"pattern_stitch": 1, "side": 1}], {"between": ["back", "front"], "index": 1}]},
      {"op": "hem", "type": "EFa 6.02.01", "allowance": 3, "side": {"piece": "back", "loop": 1}},
      {"op": "fold", "piece": "collar", "line": [[0, 4], [40, 4]], "cut_on_fold": true}]})";
  const auto a = parsePlan(text, "/x/plan.json");
  REQUIRE(a.status.ok());
  const std::string written = planToJson(a.plan, "/x");
  const auto b = parsePlan(written, "/x/plan.json");
  INFO(written);
  REQUIRE(b.status.ok());
  CHECK(b.plan.meshPath == a.plan.meshPath);
  CHECK(b.plan.patternPath == a.plan.patternPath);
  CHECK(b.plan.meshUnit == a.plan.meshUnit);
  CHECK(b.plan.layout == a.plan.layout);
  CHECK(b.plan.weldTolerance == Approx(a.plan.weldTolerance));
  CHECK(b.plan.resolution == Approx(a.plan.resolution));
  REQUIRE(b.plan.fabrics.size() == 2);
  CHECK(b.plan.fabrics[1].thickness == Approx(1.0));
  CHECK(b.plan.fabrics[1].right[1] == Approx(a.plan.fabrics[1].right[1]));
  CHECK(b.plan.pieceFabric == a.plan.pieceFabric);
  REQUIRE(b.plan.defaultSeam);
  CHECK(b.plan.defaultSeam->variation == "b-over-a");
  CHECK(b.plan.defaultSeam->allowance[1] == Approx(20.0));
  REQUIRE(b.plan.operations.size() == 3);
  for (size_t i = 0; i < 3; ++i) {
    const auto& x = a.plan.operations[i];
    const auto& y = b.plan.operations[i];
    CHECK(y.kind == x.kind);
    CHECK(y.seamType == x.seamType);
    CHECK(y.variation == x.variation);
    CHECK(y.stitchType == x.stitchType);
    CHECK(y.allowance[0] == Approx(x.allowance[0]));
    REQUIRE(y.sides.size() == x.sides.size());
    for (size_t s = 0; s < x.sides.size(); ++s) {
      REQUIRE(y.sides[s].size() == x.sides[s].size());
      for (size_t c = 0; c < x.sides[s].size(); ++c) {
        CHECK(y.sides[s][c].kind == x.sides[s][c].kind);
        CHECK(y.sides[s][c].piece == x.sides[s][c].piece);
        CHECK((y.sides[s][c].to - x.sides[s][c].to).norm() == Approx(0.0).margin(1e-12));
        CHECK(y.sides[s][c].stitch == x.sides[s][c].stitch);
        CHECK(y.sides[s][c].index == x.sides[s][c].index);
      }
    }
  }
  CHECK(b.plan.operations[2].cutOnFold);
  CHECK(b.plan.operations[2].foldTo[0] == Approx(400.0));
}
