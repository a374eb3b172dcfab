#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include "apps/cli_runner.h"

using namespace trueseams::test;

namespace {
const std::string kSkirtPlan = std::string(TRUESEAMS_SOURCE_DIR) + "/tests/data/plans/garmentcode-skirt.json";

int countLines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}
}  // namespace

TEST_CASE("inspect on the GarmentCode skirt plan: 2 pieces, 2 seams within 1% in 3D, 2 hems, no errors", "[cli]") {
  const auto r = runCli("inspect --json '" + kSkirtPlan + "'");
  INFO(r.err);
  REQUIRE(r.exitCode == 0);
  CHECK(r.err.empty());
  const auto j = nlohmann::json::parse(r.out);
  REQUIRE(j["pieces"].size() == 2);
  REQUIRE(j["seams"].size() == 4);
  int hems = 0;
  for (const auto& s : j["seams"]) hems += s["kind"] == "hem";
  CHECK(hems == 2);
  // Both panels of the pattern the OBJ was simulated from match within 1 mm.
  REQUIRE(j.contains("pattern"));
  REQUIRE(j["pattern"]["panels"].size() == 2);
  for (const auto& p : j["pattern"]["panels"]) CHECK(p["rms"].get<double>() <= 1.0);
  CHECK(j["pattern"]["mapped_stitches"] == 2);
  for (const auto& w : j["warnings"]) CHECK(w.get<std::string>().find("loosely") == std::string::npos);
  std::vector<std::string> names;
  for (const auto& p : j["pieces"]) names.push_back(p["name"]);
  CHECK(std::find(names.begin(), names.end(), "front") != names.end());
  CHECK(std::find(names.begin(), names.end(), "back") != names.end());
  for (const auto& s : j["seams"]) {
    if (s["kind"] == "hem") {
      REQUIRE(s["sides"].size() == 1);
      CHECK(s["sides"][0]["length_2d"].get<double>() > 2600.0);  // mm: the hems are ~2.7 m wide
      continue;
    }
    REQUIRE(s["sides"].size() == 2);
    const double a = s["sides"][0]["length_3d"], b = s["sides"][1]["length_3d"];
    CHECK(a > 1000.0);  // mm: the skirt's side seams are about 2 m long in the data
    CHECK(std::abs(a - b) / std::max(a, b) < 0.01);
    CHECK(s["sides"][0]["pieces"][0] != s["sides"][1]["pieces"][0]);
  }
  // apply makes 388 k band nodes on this plan at 1 mm (measured with its two hems; 211 k
  // for the side seams alone, docs/benchmarks/apply.md).
  REQUIRE(j.contains("fabric_estimate"));
  CHECK(j["fabric_estimate"]["resolution"] == 1.0);
  CHECK(j["fabric_estimate"]["band_nodes"].get<double>() > 388e3 / 2);
  CHECK(j["fabric_estimate"]["band_nodes"].get<double>() < 388e3 * 2);
  for (const auto& p : j["pieces"]) {
    CHECK(p["area_ratio"].get<double>() > 0.95);
    CHECK(p["area_ratio"].get<double>() < 1.1);
    CHECK(p["flipped_triangles"] == 0);
  }
}

TEST_CASE("inspect on a bare mesh lists the detected seams", "[cli]") {
  const std::string dir = tempFolder("inspect_mesh");
  REQUIRE(runCli("fixture two_panels -o " + dir).exitCode == 0);
  const auto r = runCli("inspect --json " + dir + "/two_panels.obj");
  REQUIRE(r.exitCode == 0);
  const auto j = nlohmann::json::parse(r.out);
  CHECK(j["pieces"].size() == 2);
  CHECK(j["detected_seams"] == 1);
  REQUIRE(j["seams"].size() == 1);
  CHECK(j["seams"][0]["kind"] == "detected");
}

TEST_CASE("a pieces-layout OBJ inspects to the same pieces and seams as its welded twin", "[cli]") {
  for (const char* name : {"two_panels", "t_shape", "tube", "collar"}) {
    INFO(name);
    const std::string dw = tempFolder("welded"), dp = tempFolder("pieces");
    REQUIRE(runCli(std::string("fixture ") + name + " --shape sphere-cap -o " + dw).exitCode == 0);
    REQUIRE(runCli(std::string("fixture ") + name + " --shape sphere-cap --layout pieces -o " + dp).exitCode == 0);
    const auto rw = runCli("inspect --json " + dw + "/" + name + ".json");
    const auto rp = runCli("inspect --json " + dp + "/" + name + ".json");
    INFO(rw.err << rp.err);
    REQUIRE(rw.exitCode == 0);
    REQUIRE(rp.exitCode == 0);
    const auto jw = nlohmann::json::parse(rw.out), jp = nlohmann::json::parse(rp.out);
    CHECK(jw["detected_seams"] == jp["detected_seams"]);
    REQUIRE(jw["pieces"].size() == jp["pieces"].size());
    for (size_t i = 0; i < jw["pieces"].size(); ++i) {
      CHECK(jw["pieces"][i]["name"] == jp["pieces"][i]["name"]);
      CHECK(jw["pieces"][i]["vertices"] == jp["pieces"][i]["vertices"]);
      CHECK(jw["pieces"][i]["faces"] == jp["pieces"][i]["faces"]);
      CHECK(jw["pieces"][i]["area_3d"].get<double>() == Approx(jp["pieces"][i]["area_3d"].get<double>()));
    }
    REQUIRE(jw["seams"].size() == jp["seams"].size());
    for (size_t i = 0; i < jw["seams"].size(); ++i) {
      REQUIRE(jw["seams"][i]["sides"].size() == jp["seams"][i]["sides"].size());
      for (size_t s = 0; s < jw["seams"][i]["sides"].size(); ++s) {
        CHECK(jw["seams"][i]["sides"][s]["segments"] == jp["seams"][i]["sides"][s]["segments"]);
        CHECK(jw["seams"][i]["sides"][s]["length_3d"].get<double>() ==
              Approx(jp["seams"][i]["sides"][s]["length_3d"].get<double>()));
      }
    }
  }
}

TEST_CASE("bad input of every class exits 2 with one line naming the file and place", "[cli]") {
  const std::string dir = tempFolder("badinput");
  REQUIRE(runCli("fixture two_panels -o " + dir).exitCode == 0);
  const std::string obj = dir + "/two_panels.obj";
  const std::string objText = slurp(obj);

  struct Case {
    std::string name, file, content, mustMention;
  };
  auto plan = [&](const std::string& body) {
    return std::string(R"({"format": "trueseams/1", "garment": {"mesh": ")") + obj + "\"}, " + body + "}";
  };
  const std::vector<Case> cases = {
      {"truncated OBJ", "trunc.obj", objText.substr(0, objText.size() / 2) + "f 1/1 2/", "trunc.obj"},
      {"OBJ index out of range", "range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nf 1/1 2/2 9/3\n", "line 7"},
      {"OBJ NaN coordinate", "nan.obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nf 1/1 2/2 3/3\n", "line 2"},
      {"empty mesh", "empty.obj", "# nothing here\n", "empty.obj"},
      {"OBJ without pattern coordinates", "novt.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "novt.obj"},
      {"PLY with a bad header", "bad.ply", "ply\nformat ascii 1.0\nelement vertex -3\nend_header\n", "bad.ply"},
      {"plan: not JSON", "p1.json", "{\"format\": ", "line 1"},
      {"plan: wrong type", "p2.json", plan(R"("resolution": "fine", "defaults": {"seam": {"type": "SSa 1.01"}})"), "/resolution"},
      {"plan: unknown seam type", "p3.json", plan(R"("defaults": {"seam": {"type": "SSz 9.9"}})"), "/defaults/seam/type"},
      {"plan: missing piece", "p4.json",
       plan(R"("operations": [{"op": "seam", "type": "SSa 1.01", "between": ["A", "Nope"]}])"), "/operations/0/between/1"},
      {"plan: point off the boundary", "p5.json",
       plan(R"("operations": [{"op": "hem", "type": "EFa 6.02.01", "side": {"piece": "A", "from": [100, 150], "to": [0, 0]}}])"),
       "/operations/0/side/from"},
      {"plan: stitch index out of range", "p6.json",
       plan(R"("operations": [{"op": "seam", "type": "SSa 1.01", "pattern_stitch": 4}])"), "/garment/pattern"},
      {"plan: between index out of range", "p7.json",
       plan(R"("operations": [{"op": "seam", "type": "SSa 1.01", "between": ["A", "B"], "index": 3}])"), "/operations/0/index"},
      {"plan: inconsistent sides (not sewn in 3D)", "p8.json",
       plan(R"("operations": [{"op": "seam", "type": "SSa 1.01", "sides": [{"piece": "A", "from": [0, 0], "to": [200, 0]},
            {"piece": "B", "from": [450, 0], "to": [450, 300]}]}])"), "do not meet in 3D"},
      {"plan: self-overlapping chunks", "p9.json",
       plan(R"("operations": [{"op": "hem", "type": "EFa 6.02.01", "side": [{"piece": "A", "from": [0, 0], "to": [200, 0]},
            {"piece": "A", "from": [100, 0], "to": [200, 300]}]}])"), "overlaps"},
      {"plan: cyclic chunk plus another on the same loop", "p10.json",
       plan(R"("operations": [{"op": "hem", "type": "EFa 6.02.01", "side": [{"piece": "A", "loop": 0},
            {"piece": "A", "from": [0, 0], "to": [200, 0]}]}])"), "overlaps"},
      {"plan: missing mesh file", "p11.json",
       R"({"format": "trueseams/1", "garment": {"mesh": "/no/such/mesh.obj"}, "defaults": {"seam": {"type": "SSa 1.01"}}})",
       "/no/such/mesh.obj"},
  };
  for (const auto& c : cases) {
    INFO(c.name);
    const std::string path = dir + "/" + c.file;
    writeText(path, c.content);
    const bool isPlan = c.file.size() > 5 && c.file.substr(c.file.size() - 5) == ".json";
    const auto r = runCli("inspect " + path + (isPlan ? "" : " --units mm"));
    INFO(r.err);
    CHECK(r.exitCode == 2);
    CHECK(r.out.empty());
    CHECK(countLines(r.err) == 1);
    CHECK(r.err.find(c.mustMention) != std::string::npos);
    CHECK(r.err.find(isPlan && c.name.find("missing mesh") == std::string::npos &&
                             c.name.find("OBJ") == std::string::npos
                         ? c.file
                         : std::string()) != std::string::npos);
  }
}

TEST_CASE("the fixture command refuses what it cannot do and leaves nothing behind", "[cli]") {
  const std::string dir = tempFolder("fixture_fail");
  CHECK(runCli("fixture no_such_fixture -o " + dir).exitCode == 2);
  CHECK(runCli("fixture two_panels --shape cube -o " + dir).exitCode == 2);
  CHECK(runCli("fixture two_panels --edge-length -1 -o " + dir).exitCode == 2);
  // An output folder that cannot exist (its parent is a file): exit 3, nothing written.
  writeText(dir + "/file", "x");
  const auto r = runCli("fixture two_panels -o " + dir + "/file/sub");
  CHECK(r.exitCode == 3);
  CHECK(slurp(dir + "/file") == "x");
  CHECK(runCli("--no-such-flag").exitCode == 2);
}

TEST_CASE("inspect on the exported fixtures: how pieces were found, mirrored pieces, every panel and stitch", "[cli]") {
  const std::string dir = tempFolder("inspect_exported");
  REQUIRE(runCli("fixture cad_skirt -o " + dir).exitCode == 0);
  REQUIRE(runCli("fixture shirt -o " + dir).exitCode == 0);
  CHECK(runCli("fixture shirt --shape cylinder -o " + dir).exitCode == 2);
  for (const char* given : {"--thickness 1", "--allowance 15", "--stitch 401"}) {  // never silently dropped
    const auto r = runCli(std::string("fixture shirt ") + given + " -o " + dir + "/given");
    CHECK(r.exitCode == 2);
    CHECK(r.err.find("are for the built-in garments") != std::string::npos);
    CHECK_FALSE(std::filesystem::exists(dir + "/given"));
  }
  CHECK(runCli("fixture tube --named-groups -o " + dir).exitCode == 2);
  const auto cad = runCli("inspect --json " + dir + "/cad_skirt.json");
  INFO(cad.err);
  REQUIRE(cad.exitCode == 0);
  const auto c = nlohmann::json::parse(cad.out);
  CHECK(c["pieces"].size() == 4);
  CHECK(c["detected_seams"] == 8);
  CHECK(c["pieces_found_by"].get<std::string>().find("statements") != std::string::npos);
  CHECK(c["mirrored_pieces"] == nlohmann::json({"piece_1", "piece_3"}));
  for (const auto& p : c["pieces"]) CHECK(p["area_verdict"] == "stretch");
  const auto shirt = runCli("inspect --json " + dir + "/shirt.json");
  INFO(shirt.err);
  REQUIRE(shirt.exitCode == 0);
  const auto s = nlohmann::json::parse(shirt.out);
  CHECK(s["pieces"].size() == 6);
  CHECK(s["detected_seams"] == 12);
  CHECK(s["pattern"]["panels"].size() == 6);
  CHECK(s["pattern"]["unmatched_panels"].empty());
  CHECK(s["pattern"]["mapped_stitches"] == 12);
  // The default seam covers every detected seam; nothing is left uncovered or loose.
  for (const auto& w : s["warnings"]) {
    CHECK(w.get<std::string>().find("not covered") == std::string::npos);
    CHECK(w.get<std::string>().find("loosely") == std::string::npos);
  }
  // The text form says the same in words.
  const auto text = runCli("inspect " + dir + "/cad_skirt.obj");
  CHECK(text.out.find("pieces found: 4 piece(s), one per run of faces after g/usemtl statements") != std::string::npos);
  CHECK(text.out.find("mirrored (pattern mirrored to agree with its 3D faces): piece_1 piece_3") != std::string::npos);
}
