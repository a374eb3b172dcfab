// `trueseams-validate --threads` on the threads `trueseams apply` lays (§8): every fixture
// and the GarmentCode skirt, as a user runs them: no thread crosses fabric away from its
// declared punctures, no two threads come closer than a thread's thickness, none hangs in
// air off its layers.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "apps/cli_runner.h"

using namespace trueseams::test;

namespace {

/// Applies `plan` into dir/out and validates it with its threads; returns the report.
nlohmann::json applyAndValidate(const std::string& plan, const std::string& dir) {
  const auto applied = runCli("apply " + plan + " -o " + dir + "/out");
  INFO(applied.out << applied.err);
  REQUIRE(applied.exitCode == 0);
  REQUIRE(std::filesystem::exists(dir + "/out/threads.obj"));
  const auto v = runTool(TRUESEAMS_VALIDATE_CLI, dir + "/out/fabric.ply --threads " + dir + "/out/threads.obj --json");
  INFO(v.err);
  REQUIRE((v.exitCode == 0 || v.exitCode == 1));
  return nlohmann::json::parse(v.out);
}

void checkThreads(const nlohmann::json& r) {
  const auto& t = r["checks"]["threads"];
  INFO(t.dump().substr(0, 2000));
  CHECK(t["declared_punctures"].get<int>() > 100);
  CHECK(t["fabric_crossings"]["count"] == 0);
  CHECK(t["thread_crossings"]["count"] == 0);
  CHECK(t["loose_segments"]["count"] == 0);
  CHECK(r["checks"]["self_intersections"]["count"] == 0);
}

}  // namespace

TEST_CASE("trueseams-validate --threads: the threads of every fixture cross no fabric and no thread",
          "[validate][stitch]") {
  // The paper's fixtures on every shape, the round bag (its side seams' threads folded
  // again by the base seam) and the CLO3D-style skirt.
  std::vector<std::pair<std::string, std::string>> cases;
  for (const char* name : {"two_panels", "t_shape", "tube", "asymmetric_curved", "collar"})
    for (const char* shape : {"flat", "cylinder", "sphere-cap"}) cases.push_back({name, shape});
  cases.push_back({"bag", "flat"});
  cases.push_back({"cad_skirt", "flat"});
  for (const auto& [name, shape] : cases) {
    INFO(name << " " << shape);
    const std::string dir = tempFolder("threads_" + name + "_" + shape);
    REQUIRE(runCli("fixture " + name + " --shape " + shape + " -o " + dir).exitCode == 0);
    checkThreads(applyAndValidate(dir + "/" + name + ".json", dir));
    std::filesystem::remove_all(dir);
  }
}

TEST_CASE("trueseams-validate --threads: the GarmentCode skirt's threads cross no fabric and no thread",
          "[validate][stitch][slow]") {
  const std::string src = TRUESEAMS_SOURCE_DIR;
  if (!std::filesystem::exists(src + "/../shared/data/garmentcode-skirt")) {
    WARN("../shared/data/garmentcode-skirt is not beside the checkout: skipped");
    return;
  }
  const std::string dir = tempFolder("threads_skirt");
  const auto r = applyAndValidate(src + "/tests/data/plans/garmentcode-skirt.json", dir);
  checkThreads(r);
  CHECK(r["checks"]["threads"]["declared_punctures"].get<int>() > 10000);  // two side seams, two hems
  std::filesystem::remove_all(dir);
}

TEST_CASE("trueseams-validate --threads: a two-row stitch on the CAD skirt's darts keeps its rows apart",
          "[validate][stitch]") {
  // LSq sews two rows. At a dart's wide end both rows' first repeats landed on the same
  // fabric, thread on thread (80 crossings on the four darts), since a row was checked
  // against earlier seams' threads only, not against the rows sewn before it.
  const std::string dir = tempFolder("threads_cad_lsq");
  REQUIRE(runCli("fixture cad_skirt -o " + dir).exitCode == 0);
  {
    std::ifstream in(dir + "/cad_skirt.json");
    nlohmann::json plan = nlohmann::json::parse(in);
    REQUIRE(plan["defaults"]["seam"]["type"] == "SSa 1.01");
    plan["defaults"]["seam"]["type"] = "LSq 2.02.03";
    std::ofstream(dir + "/cad_skirt.json") << plan.dump(1);
  }
  const auto r = applyAndValidate(dir + "/cad_skirt.json", dir);
  checkThreads(r);
  std::ifstream rep(dir + "/out/report.json");
  const nlohmann::json report = nlohmann::json::parse(rep);
  int darts = 0;
  for (const auto& op : report["operations"]) {
    const std::string name = op["name"];
    const auto slash = name.find('/');
    if (name.substr(name.rfind(' ', slash) + 1, slash - name.rfind(' ', slash) - 1) != name.substr(slash + 1)) continue;
    ++darts;  // "default seam piece_0/piece_0": a piece sewn to itself
    CHECK(op["stitching"]["rows"].size() == 2);
    CHECK(op["stitching"]["repeats"].get<int>() > 40);
  }
  CHECK(darts == 4);
  std::filesystem::remove_all(dir);
}
