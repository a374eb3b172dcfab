#include "trueseams/pipeline/apply_job.h"

#include <chrono>

namespace trueseams {

ApplyJobResult applyPlanFile(const std::string& planPath, const std::string& outDir, const ApplyOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  const auto since = [t0] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  ApplyJobResult r;
  JobLoadResult jr = loadJob(planPath);
  if (!jr.status.ok()) {
    r.status = jr.status;
    r.seconds = since();
    return r;
  }
  const double loadSeconds = since();
  PreparedFabric pf = prepareFabric(jr.job, options);
  LiftedFabric lf;
  if (pf.status.ok()) lf = liftFabric(pf, options);
  r.status = !pf.status.ok() ? pf.status : !lf.status.ok() ? lf.status : writeApplyOutputs(outDir, jr.job, pf, lf, {{"load job", loadSeconds}});
  r.seconds = since();
  if (!r.status.ok()) return r;
  r.pieces = pf.garment.pieces.size();
  for (const auto& m : pf.fabric) r.fabricNodes += m.positions.size();
  r.warnings = jr.job.warnings;
  for (const auto& op : pf.sewing.operations) r.warnings.insert(r.warnings.end(), op.warnings.begin(), op.warnings.end());
  if (!lf.normals.status.ok()) r.warnings.push_back("normal field: " + lf.normals.status.message);
  return r;
}

}  // namespace trueseams
