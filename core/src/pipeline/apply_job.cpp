#include "trueseams/pipeline/apply_job.h"

#include <chrono>

namespace trueseams {

ApplyJobResult applyPlanFile(const std::string& planPath, const std::string& outDir, const ApplyOptions& options,
                             bool threadTubes) {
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
  r.status = !pf.status.ok() ? pf.status : !lf.status.ok() ? lf.status : writeApplyOutputs(outDir, jr.job, pf, lf, {{"load job", loadSeconds}}, threadTubes);
  r.seconds = since();
  if (!r.status.ok()) return r;
  r.pieces = pf.garment.pieces.size();
  for (const auto& m : pf.fabric) r.fabricNodes += m.positions.size();
  // In the order `trueseams apply` prints them.
  for (const auto& so : pf.stitching.operations) r.warnings.insert(r.warnings.end(), so.warnings.begin(), so.warnings.end());
  r.warnings.insert(r.warnings.end(), jr.job.warnings.begin(), jr.job.warnings.end());
  for (const auto& op : pf.sewing.operations) r.warnings.insert(r.warnings.end(), op.warnings.begin(), op.warnings.end());
  for (const auto& w : liftWarnings(lf)) r.warnings.push_back(w);
  return r;
}

}  // namespace trueseams
