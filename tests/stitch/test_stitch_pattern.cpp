// Stitch tables (§8; docs/stitch-types.md): the shipped ISO 4915 types, users' own tables
// ($TRUESEAMS_STITCH_TYPES, no rebuild) and malformed tables refused with file, JSON path
// and what was expected.
#include <catch2/catch.hpp>

#include <set>

#include <nlohmann/json.hpp>

#include "apps/cli_runner.h"
#include "trueseams/plan/catalog.h"
#include "trueseams/util/atomic_file.h"

using namespace trueseams;
using namespace trueseams::test;

namespace {

/// A user's lockstitch: 301's paths under code 399, red.
const char* kUserStitch = R"json({
  "format": "trueseams/stitch-types/1",
  "types": [
    {"code": 399, "name": "a user's red lockstitch", "threads": 2, "needles": 1, "length": 3, "thread": 0.15,
     "vars": {"D": "1.25*d", "e": "0.6*d"},
     "paths": {
       "needle": {"colour": "#cc0000", "path": [
         {"at": "top", "along": "-D"}, {"at": "pierce", "along": "-D"},
         {"at": "interlock", "along": "-D", "lift": "-e"}, {"at": "interlock", "along": "D", "lift": "-e"},
         {"at": "pierce", "along": "D"}, {"at": "top", "along": "D"}]},
       "bobbin": {"colour": "#aa0000", "path": [
         {"at": "bottom", "across": "-D"}, {"at": "pierce", "across": "-D"},
         {"at": "interlock", "across": "-D", "lift": "e"}, {"at": "interlock", "across": "D", "lift": "e"},
         {"at": "pierce", "across": "D"}, {"at": "bottom", "across": "D"}]}
     }}
  ]
})json";

/// `kUserStitch` with `from` replaced by `to` (once), written to dir/name.
std::string variant(const std::string& dir, const std::string& name, const std::string& from, const std::string& to) {
  std::string t = kUserStitch;
  const auto at = t.find(from);
  REQUIRE(at != std::string::npos);
  t.replace(at, from.size(), to);
  REQUIRE(writeFileAtomic(dir + "/" + name, t).ok());
  return dir + "/" + name;
}

}  // namespace

TEST_CASE("the shipped stitch table has thread paths for every ISO 4915 type it lists", "[stitch][tables]") {
  const Catalog& c = defaultCatalog();
  for (int code : {101, 301, 304, 401, 406, 504, 605}) {
    INFO(code);
    const StitchTypeInfo* st = c.findStitchType(code);
    REQUIRE(st);
    REQUIRE(st->pattern);
    CHECK(static_cast<int>(st->pattern->threads.size()) == st->threads);
    CHECK(st->length == 2.5);
    CHECK(st->thread == 0.2);
    // The needle threads are the ones that pierce; their count is the type's needles.
    int piercing = 0;
    for (const auto& t : st->pattern->threads) {
      bool pierces = false;
      for (const auto& a : t.path) pierces = pierces || a.kind == stitch::AnchorKind::Pierce;
      piercing += pierces && t.name.rfind("needle", 0) == 0;
    }
    CHECK(piercing == st->needles);
  }
  CHECK(c.findStitchType(504)->pattern->wrapsEdge);
  CHECK_FALSE(c.findStitchType(301)->pattern->wrapsEdge);
}

TEST_CASE("a malformed stitch table is refused naming the file, the JSON path and what was expected",
          "[stitch][tables]") {
  const std::string dir = tempFolder("stitch_tables_bad");
  struct Case {
    const char* from;
    const char* to;
    const char* path;
    const char* what;
  };
  const Case cases[] = {
      {"{\"at\": \"pierce\", \"along\": \"-D\"}", "{\"at\": \"poke\", \"along\": \"-D\"}", "/types/0/paths/needle/path/1/at",
       "expected one of"},
      {"\"along\": \"D\"}, {\"at\": \"top\"", "\"along\": \"D +\"}, {\"at\": \"top\"", "/types/0/paths/needle/path/4/along",
       "expected"},
      {"\"threads\": 2", "\"threads\": 3", "/types/0/paths", "has 2 threads"},
      {"{\"at\": \"top\", \"along\": \"-D\"}, {\"at\": \"pierce\", \"along\": \"-D\"},",
       "{\"at\": \"pierce\", \"along\": \"-D\"}, {\"at\": \"top\", \"along\": \"-D\"},", "/types/0/paths/needle/path/0",
       "a pierce needs an anchor before and after it"},
      {"\"lift\": \"-e\"}, {\"at\": \"interlock\", \"along\": \"D\"", "\"lift\": \"-e\", \"twist\": 1}, {\"at\": \"interlock\", \"along\": \"D\"",
       "/types/0/paths/needle/path/2/twist", "unknown key"},
      {"\"colour\": \"#cc0000\"", "\"colour\": \"red\"", "/types/0/paths/needle/colour", "expected a colour"},
      {"\"code\": 399", "\"code\": 301", "/types/0/code", "is taken by a shipped type"},
      {"\"e\": \"0.6*d\"", "\"e\": \"sqrt(-d)\"", "/types/0/vars/e", "not finite"},
  };
  int k = 0;
  for (const auto& c : cases) {
    INFO(c.path);
    const std::string file = variant(dir, "bad" + std::to_string(k++) + ".json", c.from, c.to);
    Catalog cat = defaultCatalog();
    const Status st = addStitchTypeTables({file}, cat);
    CHECK(st.code == ExitCode::BadInput);
    CHECK_THAT(st.message, Catch::Contains(file) && Catch::Contains(c.path) && Catch::Contains(c.what));
    CHECK(cat.stitchTypes.size() == defaultCatalog().stitchTypes.size());  // untouched
  }
}

TEST_CASE("a user's stitch table is used without rebuilding, and a bad one stops apply with exit 2", "[stitch][tables]") {
  const std::string dir = tempFolder("stitch_tables_user");
  REQUIRE(writeFileAtomic(dir + "/mine.json", kUserStitch).ok());
  REQUIRE(runCli("fixture two_panels -o " + dir).exitCode == 0);
  std::string text;
  REQUIRE(readFileToString(dir + "/two_panels.json", text).ok());
  auto j = nlohmann::json::parse(text);
  j["operations"][0]["stitch"] = 399;
  j["operations"][0]["variation"] = "side-a/inside";
  j["operations"][0].erase("stitch_length");  // the type's defaults
  j["operations"][0].erase("thread_thickness");
  REQUIRE(writeFileAtomic(dir + "/plan.json", j.dump(1)).ok());
  const auto run = runTool("env TRUESEAMS_STITCH_TYPES=" + dir + "/mine.json " TRUESEAMS_CLI, "apply " + dir + "/plan.json -o " + dir + "/out");
  INFO(run.out << run.err);
  REQUIRE(run.exitCode == 0);
  std::string report, mtl;
  REQUIRE(readFileToString(dir + "/out/report.json", report).ok());
  const auto r = nlohmann::json::parse(report);
  const auto& s = r["operations"][0]["stitching"];
  CHECK(s["stitch"] == 399);
  CHECK(s["stitch_length"] == 3.0);       // the table's default length
  CHECK(s["thread_thickness"] == 0.15);   // and thread
  CHECK(s["repeats"].get<int>() > 90);    // 300 mm of seam at 3 mm
  CHECK(s["repeats_not_sewn"] == 0);
  REQUIRE(readFileToString(dir + "/out/threads.mtl", mtl).ok());
  CHECK_THAT(mtl, Catch::Contains("newmtl thread_cc0000"));
  // Without the table the plan names an unknown stitch type.
  const auto without = runCli("apply " + dir + "/plan.json -o " + dir + "/out2");
  CHECK(without.exitCode == 2);
  CHECK_THAT(without.err, Catch::Contains("/operations/0/stitch"));
  // A malformed table: exit 2, file and JSON path on stderr, nothing written.
  const std::string bad = variant(dir, "bad.json", "\"at\": \"interlock\", \"across\": \"-D\"", "\"at\": \"interlock\", \"across\": \"-D +\"");
  const auto refused = runTool("env TRUESEAMS_STITCH_TYPES=" + bad + " " TRUESEAMS_CLI, "apply " + dir + "/plan.json -o " + dir + "/out3");
  CHECK(refused.exitCode == 2);
  CHECK_THAT(refused.err, Catch::Contains("bad.json") && Catch::Contains("/types/0/paths/bobbin/path/2/across"));
  std::string none;
  CHECK_FALSE(readFileToString(dir + "/out3/report.json", none).ok());
}

TEST_CASE("the plan gives each operation's thread thickness and colour", "[stitch][plan]") {
  const std::string dir = tempFolder("stitch_plan_thread");
  REQUIRE(runCli("fixture two_panels -o " + dir).exitCode == 0);
  std::string text;
  REQUIRE(readFileToString(dir + "/two_panels.json", text).ok());
  auto j = nlohmann::json::parse(text);
  j["operations"][0]["type"] = "LSb 2.02.01";
  j["operations"][0]["variation"] = "a-over-b";
  j["operations"][0]["thread_thickness"] = 0.3;
  j["operations"][0]["thread_colour"] = "#102030";
  j["operations"][0]["stitch_length"] = 4;
  REQUIRE(writeFileAtomic(dir + "/plan.json", j.dump(1)).ok());
  const auto run = runCli("apply " + dir + "/plan.json -o " + dir + "/out --thread-tubes");
  INFO(run.out << run.err);
  REQUIRE(run.exitCode == 0);
  std::string report, mtl, obj, ply;
  REQUIRE(readFileToString(dir + "/out/report.json", report).ok());
  const auto r = nlohmann::json::parse(report);
  const auto& s = r["operations"][0]["stitching"];
  CHECK(s["thread_thickness"] == 0.3);
  CHECK(s["stitch_length"] == 4.0);
  REQUIRE(readFileToString(dir + "/out/threads.mtl", mtl).ok());
  CHECK_THAT(mtl, Catch::Contains("newmtl thread_102030"));
  CHECK_THAT(mtl, !Catch::Contains("e8e2d0"));  // the table's own colour is replaced
  REQUIRE(readFileToString(dir + "/out/threads.obj", obj).ok());
  CHECK_THAT(obj, Catch::Contains("usemtl thread_102030") && Catch::Contains("mtllib threads.mtl"));
  REQUIRE(readFileToString(dir + "/out/threads_tubes.ply", ply).ok());
  CHECK(ply.rfind("ply\nformat binary_little_endian", 0) == 0);
  // A bad value is a plan error at its JSON path.
  j["operations"][0]["thread_thickness"] = -1;
  REQUIRE(writeFileAtomic(dir + "/bad.json", j.dump(1)).ok());
  const auto bad = runCli("apply " + dir + "/bad.json -o " + dir + "/out2");
  CHECK(bad.exitCode == 2);
  CHECK_THAT(bad.err, Catch::Contains("/operations/0/thread_thickness"));
}
