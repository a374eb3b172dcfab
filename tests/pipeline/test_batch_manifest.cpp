#include <catch2/catch.hpp>

#include <set>

#include "trueseams/pipeline/batch_manifest.h"
#include "trueseams/util/content_hash.h"

using namespace trueseams;

TEST_CASE("text manifest: one plan a line, blanks and # comments skipped, relative to its folder", "[batch]") {
  const auto r = parseBatchManifest("# dataset\n\n  a/skirt.json  \r\n/abs/shirt.json\n#b/x.json\n", "/data/m.txt", "/out");
  REQUIRE(r.status.ok());
  REQUIRE(r.manifest.jobs.size() == 2);
  CHECK(r.manifest.jobs[0].index == 0);
  CHECK(r.manifest.jobs[0].plan == "/data/a/skirt.json");
  CHECK(r.manifest.jobs[0].output == "/out/skirt");
  CHECK(r.manifest.jobs[0].where == "line 3");
  CHECK(r.manifest.jobs[1].plan == "/abs/shirt.json");
  CHECK(r.manifest.jobs[1].output == "/out/shirt");
}

TEST_CASE("repeated plan stems get stable distinct outputs, the same plan twice is refused", "[batch]") {
  const auto r = parseBatchManifest("a/shirt.json\nb/shirt.json\nskirt.json\n", "m.txt", "out");
  REQUIRE(r.status.ok());
  std::set<std::string> outs;
  for (const auto& j : r.manifest.jobs) outs.insert(j.output);
  CHECK(outs.size() == 3);
  CHECK(r.manifest.jobs[2].output == "out/skirt");
  CHECK(r.manifest.jobs[0].output == "out/shirt-" + hex64(fnv1a64("a/shirt.json")).substr(0, 8));
  // Moving lines and adding one keeps every job's folder.
  const auto moved = parseBatchManifest("new.json\nb/shirt.json\nskirt.json\na/shirt.json\n", "m.txt", "out");
  REQUIRE(moved.status.ok());
  CHECK(moved.manifest.jobs[3].output == r.manifest.jobs[0].output);
  CHECK(moved.manifest.jobs[1].output == r.manifest.jobs[1].output);

  const auto twice = parseBatchManifest("a.json\nb.json\n./a.json\n", "m.txt", "out");
  REQUIRE_FALSE(twice.status.ok());
  CHECK(twice.status.code == ExitCode::BadInput);
  CHECK(twice.status.message.find("line 3") != std::string::npos);
  CHECK(twice.status.message.find("line 1") != std::string::npos);
}

TEST_CASE("JSON manifest: plans and optional outputs, malformed ones name the place", "[batch]") {
  const auto r = parseBatchManifest(
      R"({"format": "trueseams-batch/1", "jobs": [{"plan": "p/a.json", "output": "x/a1"}, {"plan": "b.json"}]})",
      "/d/m.json", "/o");
  REQUIRE(r.status.ok());
  REQUIRE(r.manifest.jobs.size() == 2);
  CHECK(r.manifest.jobs[0].plan == "/d/p/a.json");
  CHECK(r.manifest.jobs[0].output == "/o/x/a1");
  CHECK(r.manifest.jobs[1].output == "/o/b");
  CHECK(r.manifest.jobs[1].where == "/jobs/1");

  const std::pair<const char*, const char*> bad[] = {
      {R"({"format": "trueseams-batch/2", "jobs": []})", "/format"},
      {R"({"format": "trueseams-batch/1"})", "/jobs"},
      {R"({"format": "trueseams-batch/1", "jobs": [{"plan": "a.json", "out": "x"}]})", "/jobs/0/out"},
      {R"({"format": "trueseams-batch/1", "jobs": [{"output": "x"}]})", "/jobs/0/plan"},
      {R"({"format": "trueseams-batch/1", "jobs": [{"plan": 3}]})", "/jobs/0/plan"},
      {R"({"format": "trueseams-batch/1", "jobs": []})", "lists no plans"},
      {R"({"format": "trueseams-batch/1", "jobs": [{"plan": "a.json", "output": "s"}, {"plan": "b.json", "output": "s"}]})",
       "/jobs/1"},
      {"{\"format\": ", "not valid JSON"}};
  for (const auto& [text, where] : bad) {
    INFO(text);
    const auto b = parseBatchManifest(text, "m.json", "o");
    REQUIRE_FALSE(b.status.ok());
    CHECK(b.status.message.find(where) != std::string::npos);
    CHECK(b.status.message.find('\n') == std::string::npos);
  }
  CHECK_FALSE(parseBatchManifest("# nothing\n\n", "m.txt", "o").status.ok());
}

TEST_CASE("shards: I/N parsed strictly, and every job in exactly one shard", "[batch]") {
  const auto ok = parseShard("2/3");
  REQUIRE(ok.status.ok());
  CHECK(ok.shard.index == 2);
  CHECK(ok.shard.count == 3);
  for (const char* s : {"3/3", "-1/3", "1", "a/b", "0/0", "1/2/3", "", "/3", "1/", " 1/3", "1/3 ", "+1/3", "99999999999/3"}) {
    INFO(s);
    const auto b = parseShard(s);
    CHECK_FALSE(b.status.ok());
    CHECK(b.status.code == ExitCode::BadInput);
  }
  for (int n = 1; n <= 5; ++n)
    for (int k = 0; k < 20; ++k) {
      int owners = 0;
      for (int i = 0; i < n; ++i) owners += Shard{i, n}.contains(k);
      CHECK(owners == 1);
    }
}
