// Replays every saved plan fuzzing input (tests/data/fuzz-corpus/plan/) as fuzz_plan runs
// it: read, resolve against the fuzzers' small garment, allowance specs, band budget. Each
// must succeed or fail cleanly with BadInput, never throw.
#include <catch2/catch.hpp>

#include <filesystem>

#include "fuzz/corpus_files.h"
#include "fuzz/small_garment.h"
#include "trueseams/allowance/allowance_plan.h"
#include "trueseams/allowance/band_budget.h"
#include "trueseams/plan/plan_reader.h"
#include "trueseams/plan/resolve.h"
#include "trueseams/util/atomic_file.h"

using namespace trueseams;
namespace fs = std::filesystem;

TEST_CASE("fuzz corpus replays cleanly through the plan reader, resolution and band budget", "[plan]") {
  const auto files = fuzz::corpusFiles(fs::path(TRUESEAMS_TEST_DATA_DIR) / "fuzz-corpus" / "plan");
  CHECK(files.size() >= 5);
  size_t resolved = 0;
  for (const fs::path& f : files) {
    INFO(f.string());
    std::string bytes;
    REQUIRE(readFileToString(f.string(), bytes).ok());
    PlanReadResult r;
    REQUIRE_NOTHROW(r = parsePlan(bytes, "/fuzz/plan.json"));
    INFO(r.status.message);
    CHECK((r.status.ok() || r.status.code == ExitCode::BadInput));
    if (!r.status.ok()) continue;
    ResolvedPlan rp;
    REQUIRE_NOTHROW(rp = resolvePlan(r.plan, fuzz::smallGarment()));
    CHECK((rp.status.ok() || rp.status.code == ExitCode::BadInput));
    if (!rp.status.ok()) continue;
    ++resolved;
    AllowancePlan cut;
    REQUIRE_NOTHROW(cut = allowanceSpecsFromPlan(fuzz::smallGarment(), rp));
    if (cut.status.ok()) REQUIRE_NOTHROW(estimateBandBudget(cut, rp, r.plan.resolution, 8e6));
  }
  CHECK(resolved >= 1);
}
