#include <catch2/catch.hpp>

#include <filesystem>

#include "apps/cli_runner.h"
#include "trueseams/plan/load_job.h"

using namespace trueseams;
namespace fs = std::filesystem;

TEST_CASE("a plan whose garment files are not where it says is refused naming the plan's key", "[plan]") {
  const std::string dir = test::tempFolder("load_job_missing");
  REQUIRE(test::runCli("fixture two_panels -o " + dir).exitCode == 0);
  std::string plan = test::slurp(dir + "/two_panels.json");
  REQUIRE(loadJob(dir + "/two_panels.json").status.ok());
  // Copied away from its mesh: the relative path now points at nothing.
  fs::create_directories(dir + "/elsewhere");
  test::writeText(dir + "/elsewhere/two_panels.json", plan);
  const JobLoadResult away = loadJob(dir + "/elsewhere/two_panels.json");
  CHECK(away.status.code == ExitCode::BadInput);
  CHECK(away.status.message.find(dir + "/elsewhere/two_panels.json: /garment/mesh: no file") != std::string::npos);
  CHECK(away.status.message.find("plan's folder") != std::string::npos);
  // A pattern named and missing.
  const size_t at = plan.find("\"layout\"");
  REQUIRE(at != std::string::npos);
  plan.insert(at, "\"pattern\": \"pattern.json\", ");
  test::writeText(dir + "/with_pattern.json", plan);
  const JobLoadResult noPattern = loadJob(dir + "/with_pattern.json");
  CHECK(noPattern.status.code == ExitCode::BadInput);
  CHECK(noPattern.status.message.find("/garment/pattern: no file " + dir + "/pattern.json") != std::string::npos);
}
