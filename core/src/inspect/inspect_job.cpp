#include "trueseams/inspect/inspect_job.h"

#include "trueseams/allowance/allowance_plan.h"
#include "trueseams/pipeline/apply.h"

namespace trueseams {

InspectionReport inspectJob(const Job& job) {
  Garment garment = job.garment;
  garment.warnings = job.warnings;  // reader + pattern + plan warnings together
  InspectionReport report = inspectGarment(garment, &job.resolved, &job.correspondence);
  if (!job.plan.patternPath.empty()) reportPatternMatch(report, garment, job.pattern, job.patternMatch);
  const AllowancePlan cut = allowanceSpecsFromPlan(job.garment, job.resolved, ApplyOptions{}.allowance);
  if (cut.status.ok()) {
    report.resolution = job.plan.resolution;
    report.estimatedBandNodes = estimateBandNodes(cut, job.plan.resolution);
  }
  return report;
}

}  // namespace trueseams
