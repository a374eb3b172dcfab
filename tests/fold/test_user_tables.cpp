// A user adds a seam type with a table of their own, no rebuild: $TRUESEAMS_SEAM_TYPES.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include "apps/cli_runner.h"
#include "trueseams/plan/catalog.h"
#include "trueseams/util/atomic_file.h"

using namespace trueseams;
using namespace trueseams::test;

namespace {

/// A lapped seam of the user's: side A turned under twice over a flat side B.
const char* kUserTable = R"json({
  "format": "trueseams/seam-types/1",
  "types": [
    {"code": "2.99.01", "names": ["LSx 2.99.01", "my lap"], "class": 2, "name": "a user's lapped seam",
     "sides": 2, "layers": 3, "rows": 1, "variations": ["a-over-b"],
     "profile": {
       "vars": {"R": "downA + c", "H": "upB + c + upA + 2*R"},
       "paths": {
         "up_and_under": {"start": "-(wB + 3*TA + 4*c + H)",
                          "then": [{"arc": "H/2", "angle": 90}, {"arc": "H/2", "angle": -90}, {"line": "wB + TA + c"},
                                   {"arc": "R", "angle": -180}],
                          "requires": [{"check": "wA - 2*pi*R", "message": "too short"}]}
       },
       "variations": {"a-over-b": {"A": "up_and_under", "B": "flat", "rows": ["-wB/2"], "top": "A"}}
     }}
  ]
})json";

std::string twoPanelPlan(const std::string& dir, const std::string& type, const std::string& variation) {
  const auto fx = runCli("fixture two_panels -o " + dir);
  REQUIRE(fx.exitCode == 0);
  std::string text;
  REQUIRE(readFileToString(dir + "/two_panels.json", text).ok());
  auto j = nlohmann::json::parse(text);
  j["operations"][0]["type"] = type;
  j["operations"][0]["variation"] = variation;
  REQUIRE(writeFileAtomic(dir + "/two_panels.json", j.dump(1)).ok());
  return dir + "/two_panels.json";
}

}  // namespace

TEST_CASE("a user's seam type table is used without rebuilding", "[fold][tables]") {
  const std::string dir = tempFolder("user_tables");
  REQUIRE(writeFileAtomic(dir + "/mine.json", kUserTable).ok());
  const std::string plan = twoPanelPlan(dir, "my lap", "a-over-b");
  const auto run = runTool("env TRUESEAMS_SEAM_TYPES=" + dir + "/mine.json " TRUESEAMS_CLI, "apply " + plan + " -o " + dir + "/out");
  INFO(run.out << run.err);
  REQUIRE(run.exitCode == 0);
  std::string report;
  REQUIRE(readFileToString(dir + "/out/report.json", report).ok());
  const auto r = nlohmann::json::parse(report);
  CHECK(r["operations"][0]["type"] == "2.99.01");
  CHECK(r["operations"][0]["max_layers"] == 3);
  // Without the table the plan names an unknown type.
  const auto without = runCli("apply " + plan + " -o " + dir + "/out2");
  CHECK(without.exitCode == 2);
  CHECK_THAT(without.err, Catch::Contains("my lap"));
}

TEST_CASE("a malformed user table is refused naming the file and the JSON path", "[fold][tables]") {
  const std::string dir = tempFolder("user_tables_bad");
  std::string bad = kUserTable;
  bad.replace(bad.find("\"H/2\", \"angle\": 90"), 5, "\"H/ \"");
  REQUIRE(writeFileAtomic(dir + "/bad.json", bad).ok());
  const std::string plan = twoPanelPlan(dir, "SSa 1.01", "open/inside");
  const auto run = runTool("env TRUESEAMS_SEAM_TYPES=" + dir + "/bad.json " TRUESEAMS_CLI, "apply " + plan + " -o " + dir + "/out");
  CHECK(run.exitCode == 2);
  CHECK_THAT(run.err, Catch::Contains("bad.json"));
  CHECK_THAT(run.err, Catch::Contains("/types/0/profile/paths/up_and_under/then/0/arc"));
  // A type whose name is taken is refused too.
  Catalog c = defaultCatalog();
  std::string clash = kUserTable;
  clash.replace(clash.find("\"my lap\""), 8, "\"SSa\"");
  REQUIRE(writeFileAtomic(dir + "/clash.json", clash).ok());
  const Status st = addSeamTypeTables({dir + "/clash.json"}, c);
  CHECK(st.code == ExitCode::BadInput);
  CHECK_THAT(st.message, Catch::Contains("clashes with the shipped type 1.01.01"));
  CHECK(c.seamTypes.size() == defaultCatalog().seamTypes.size());  // untouched
}
