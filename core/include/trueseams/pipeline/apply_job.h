#pragma once
// One whole `trueseams apply` run, plan file to output folder, as a single call: so a
// batch of garments (pipeline/batch.h) runs exactly the apply a user runs by hand, and
// the same bytes come out of both.
#include <string>
#include <vector>

#include "trueseams/pipeline/apply.h"

namespace trueseams {

struct ApplyJobResult {
  size_t pieces = 0;       ///< garment pieces sewn
  size_t fabricNodes = 0;  ///< nodes of fabric.ply
  /// Plan, reader and sewing warnings and a normal field that did not converge, one line
  /// each, in the order `trueseams apply` prints them.
  std::vector<std::string> warnings;
  double seconds = 0;  ///< wall time of the whole job
  Status status;       ///< the first stage's failure, as `trueseams apply` reports it
};

/// loadJob(planPath) -> prepareFabric -> liftFabric -> writeApplyOutputs(outDir): writes
/// outDir/fabric.ply, fabric.obj, rest_angles.txt, report.json and, when the plan's seams
/// are stitched, threads.obj/.mtl (and threads_tubes.ply with `threadTubes`), each
/// atomically; creates outDir. `options.onStage` is called as each stage ends.
ApplyJobResult applyPlanFile(const std::string& planPath, const std::string& outDir, const ApplyOptions& options = {},
                             bool threadTubes = false);

}  // namespace trueseams
