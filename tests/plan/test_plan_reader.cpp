#include <catch2/catch.hpp>

#include "trueseams/plan/plan_reader.h"

using namespace trueseams;

namespace {

PlanReadResult parse(const std::string& text) { return parsePlan(text, "/plans/p.json"); }

// A message must name the file and the JSON path, on one line.
void requireError(const std::string& text, const std::string& path, const std::string& fragment) {
  const auto r = parse(text);
  INFO(r.status.message);
  REQUIRE_FALSE(r.status.ok());
  CHECK(r.status.code == ExitCode::BadInput);
  CHECK(r.status.message.find("/plans/p.json: ") == 0);
  CHECK(r.status.message.find(path) != std::string::npos);
  CHECK(r.status.message.find(fragment) != std::string::npos);
  CHECK(r.status.message.find('\n') == std::string::npos);
}

const char* kMinimal = R"({"format": "trueseams/1", "garment": {"mesh": "g.obj"},
  "defaults": {"seam": {"type": "SSa 1.01"}}})";

}  // namespace

TEST_CASE("a three-line plan with a default seam parses with documented defaults", "[plan]") {
  const auto r = parse(kMinimal);
  REQUIRE(r.status.ok());
  CHECK(r.plan.meshPath == "/plans/g.obj");
  CHECK(r.plan.unit == Unit::Millimetre);
  CHECK(r.plan.resolution == 1.0);
  REQUIRE(r.plan.fabrics.size() == 1);
  REQUIRE(r.plan.defaultSeam);
  CHECK(r.plan.defaultSeam->seamType == "1.01.01");
  CHECK(r.plan.defaultSeam->variation == "open/inside");
  CHECK(r.plan.defaultSeam->stitchType == 301);
  CHECK(r.plan.defaultSeam->allowance[0] == 10.0);
}

TEST_CASE("plan lengths are converted from the plan's units to mm", "[plan]") {
  const auto r = parse(R"({"format": "trueseams/1", "units": "cm", "garment": {"mesh": "/abs/g.obj", "mesh_units": "cm"},
    "resolution": 0.1, "fabrics": [{"name": "denim", "thickness": 0.08, "right": "#ff0000", "wrong": [0, 0.5, 1]}],
    "pieces": {"front": {"fabric": "denim"}},
    "operations": [
      {"op": "seam", "type": "LSc 2.04.06", "stitch": 301, "allowance": [1.5, 1], "between": ["front", "back"]},
      {"op": "hem", "type": "EFb 6.03.01", "variation": "inside", "allowance": 2,
       "side": {"piece": "front", "from": [0, 0], "to": [10, 0]}},
      {"op": "fold", "piece": "collar", "line": [[0, 0], [0, 5]], "cut_on_fold": true}]})");
  INFO(r.status.message);
  REQUIRE(r.status.ok());
  CHECK(r.plan.meshPath == "/abs/g.obj");
  CHECK(r.plan.resolution == Approx(1.0));
  CHECK(r.plan.fabrics[0].thickness == Approx(0.8));
  CHECK(r.plan.fabrics[0].right[0] == Approx(1.0));
  CHECK(r.plan.pieceFabric.at("front") == 0);
  REQUIRE(r.plan.operations.size() == 3);
  const auto& seam = r.plan.operations[0];
  CHECK(seam.seamType == "2.04.06");
  CHECK(seam.allowance[0] == Approx(15.0));
  CHECK(seam.allowance[1] == Approx(10.0));
  REQUIRE(seam.sides.size() == 2);
  CHECK(seam.sides[0][0].piece == "front");
  CHECK(seam.sides[1][0].piece == "back");
  const auto& hem = r.plan.operations[1];
  CHECK(hem.kind == OperationKind::EdgeFinish);
  CHECK(hem.sides[0][0].to[0] == Approx(100.0));
  const auto& fold = r.plan.operations[2];
  CHECK(fold.kind == OperationKind::PieceFold);
  CHECK(fold.cutOnFold);
  CHECK(fold.foldTo[1] == Approx(50.0));
}

TEST_CASE("malformed plans fail with the file and JSON path", "[plan]") {
  SECTION("not JSON, with line and column") {
    const auto r = parse("{\n  \"format\": \"trueseams/1\",\n  oops\n}");
    REQUIRE_FALSE(r.status.ok());
    CHECK(r.status.message.find("line 3") != std::string::npos);
  }
  SECTION("truncated") { requireError(R"({"format": "trueseams/1", "garment": {"mesh": )", "line 1", "not valid JSON"); }
  SECTION("wrong format tag") { requireError(R"({"format": "trueseams/2", "garment": {"mesh": "g"}})", "/format", "trueseams/1"); }
  SECTION("wrong type") {
    requireError(R"({"format": "trueseams/1", "garment": {"mesh": 3}, "defaults": {"seam": {"type": "SSa"}}})",
                 "/garment/mesh", "expected a string");
  }
  SECTION("unknown seam type") {
    requireError(R"({"format": "trueseams/1", "garment": {"mesh": "g"}, "operations": [
      {"op": "seam", "type": "XX 9.99", "between": ["a", "b"]}]})", "/operations/0/type", "unknown seam type");
  }
  SECTION("unknown variation") {
    requireError(R"({"format": "trueseams/1", "garment": {"mesh": "g"}, "defaults": {"seam": {"type": "SSa 1.01", "variation": "sideways"}}})",
                 "/defaults/seam/variation", "open/inside");
  }
  SECTION("unknown stitch") {
    requireError(R"({"format": "trueseams/1", "garment": {"mesh": "g"}, "defaults": {"seam": {"type": "SSa 1.01", "stitch": 999}}})",
                 "/defaults/seam/stitch", "unknown ISO 4915");
  }
  SECTION("hem type used as a seam") {
    requireError(R"({"format": "trueseams/1", "garment": {"mesh": "g"}, "operations": [
      {"op": "seam", "type": "EFa 6.02.01", "between": ["a", "b"]}]})", "/operations/0/type", "not a two-sided");
  }
  SECTION("negative allowance") {
    requireError(R"({"format": "trueseams/1", "garment": {"mesh": "g"}, "defaults": {"seam": {"type": "SSa 1.01", "allowance": -1}}})",
                 "/defaults/seam/allowance", ">= 0");
  }
  SECTION("zero thickness") {
    requireError(R"({"format": "trueseams/1", "garment": {"mesh": "g"}, "fabrics": [{"name": "f", "thickness": 0}],
      "defaults": {"seam": {"type": "SSa 1.01"}}})", "/fabrics/0/thickness", "> 0");
  }
  SECTION("a fabric thicker than any sewn fabric (10 m)") {
    requireError(R"({"format": "trueseams/1", "units": "m", "garment": {"mesh": "g"}, "fabrics": [{"name": "wall", "thickness": 10}],
      "defaults": {"seam": {"type": "SSa 1.01"}}})", "/fabrics/0/thickness", "\"wall\" would be 10000 mm thick");
  }
  SECTION("a number beyond double's range (found by fuzz_plan)") {
    requireError(R"({"format": "trueseams/1", "garment": {"mesh": "g"}, "resolution": 0.1e3082,
      "defaults": {"seam": {"type": "SSa 1.01"}}})", "", "not valid JSON");
  }
  SECTION("a seam with one side") {
    requireError(R"({"format": "trueseams/1", "garment": {"mesh": "g"}, "operations": [
      {"op": "seam", "type": "SSa 1.01", "sides": [[{"piece": "a", "loop": 0}]]}]})", "/operations/0/sides", "two sides");
  }
  SECTION("a side repeating a chunk") {
    requireError(R"({"format": "trueseams/1", "garment": {"mesh": "g"}, "operations": [
      {"op": "seam", "type": "SSa 1.01", "sides": [[{"piece": "a", "loop": 0}, {"piece": "a", "loop": 0}], [{"piece": "b", "loop": 0}]]}]})",
                 "/operations/0/sides/0/1", "repeats chunk");
  }
  SECTION("unknown key (a typo)") {
    requireError(R"({"format": "trueseams/1", "garment": {"mesh": "g"}, "defaults": {"seam": {"type": "SSa 1.01", "alowance": 3}}})",
                 "/defaults/seam/alowance", "unknown key");
  }
  SECTION("a fold line of one point") {
    requireError(R"({"format": "trueseams/1", "garment": {"mesh": "g"}, "operations": [
      {"op": "fold", "piece": "c", "line": [[1, 1], [1, 1]]}]})", "/operations/0/line", "coincide");
  }
  SECTION("nothing to do") { requireError(R"({"format": "trueseams/1", "garment": {"mesh": "g"}})", "/operations", "nothing to sew"); }
  SECTION("unknown unit") {
    requireError(R"({"format": "trueseams/1", "units": "inch", "garment": {"mesh": "g"}, "defaults": {"seam": {"type": "SSa"}}})",
                 "/units", "unknown unit");
  }
}

TEST_CASE("readPlan reports a missing file by name", "[plan]") {
  const auto r = readPlan("/nonexistent/plan.json");
  REQUIRE_FALSE(r.status.ok());
  CHECK(r.status.code == ExitCode::BadInput);
  CHECK(r.status.message.find("/nonexistent/plan.json") == 0);
}

TEST_CASE("a garment mesh or a GarmentCode pattern given for the plan is told for what it is", "[plan]") {
  const auto mesh = parsePlan("# Written by Maya\nv 0 0 0\nvt 0 0\nf 1/1 1/1 1/1\n", "skirt_sim.OBJ");
  CHECK(mesh.status.code == ExitCode::BadInput);
  CHECK(mesh.status.message.find("skirt_sim.OBJ: a garment mesh, not a plan") == 0);
  CHECK(mesh.status.message.find("\"mesh\": \"skirt_sim.OBJ\"") != std::string::npos);
  const auto pattern = parsePlan(R"({"pattern": {"panels": {"front": {}}}, "parameters": {}})", "skirt.json");
  CHECK(pattern.status.code == ExitCode::BadInput);
  CHECK(pattern.status.message.find("skirt.json: a GarmentCode pattern, not a plan") == 0);
  // Not JSON in a .json: where it breaks, as before.
  CHECK(parsePlan("v 0 0 0\n", "plan.json").status.message.find("plan.json: line 1, column 1: not valid JSON") == 0);
}

TEST_CASE("the bundled seam and stitch tables cover the types the paper uses", "[plan]") {
  const Catalog& c = defaultCatalog();
  for (const char* t : {"SSa 1.01", "LSb 2.02.01", "LSq 2.02.03", "LSc1 2.04.01", "LSc 2.04.06", "EFa 6.02.01", "EFb 6.03.01", "fold"})
    CHECK(c.findSeamType(t) != nullptr);
  for (int s : {101, 301, 304, 401, 406, 504, 605}) CHECK(c.findStitchType(s) != nullptr);
  CHECK(c.findSeamType("ssa 1.01") == c.findSeamType("1.01.01"));
  // Every type's sides agree with its class: edge finishes take one side, folds none.
  for (const auto& s : c.seamTypes) {
    if (s.isoClass == 6) CHECK(s.sides == 1);
    else if (s.isoClass == 0) CHECK(s.sides == 0);
    else CHECK(s.sides == 2);
  }
}
