// libFuzzer target: construction plans through the reader, resolution against a small
// two-piece garment, allowance specs and the band budget. Every input must parse, resolve
// and estimate, or fail with BadInput.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "small_garment.h"
#include "trueseams/allowance/allowance_plan.h"
#include "trueseams/allowance/band_budget.h"
#include "trueseams/plan/plan_reader.h"
#include "trueseams/plan/resolve.h"

namespace {

void requireClean(const trueseams::Status& s) {
  if (!s.ok() && s.code != trueseams::ExitCode::BadInput) __builtin_trap();
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const trueseams::PlanReadResult r = trueseams::parsePlan(text, "/fuzz/plan.json");
  requireClean(r.status);
  if (!r.status.ok()) return 0;
  const trueseams::ResolvedPlan rp = trueseams::resolvePlan(r.plan, trueseams::fuzz::smallGarment());
  requireClean(rp.status);
  if (!rp.status.ok()) return 0;
  const trueseams::AllowancePlan cut = trueseams::allowanceSpecsFromPlan(trueseams::fuzz::smallGarment(), rp);
  requireClean(cut.status);
  if (cut.status.ok()) (void)trueseams::estimateBandBudget(cut, rp, r.plan.resolution, 8e6);
  return 0;
}
