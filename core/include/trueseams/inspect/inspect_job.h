#pragma once
// The report of `trueseams inspect PLAN.json`: a loaded job's garment, plan and seam
// correspondence, its GarmentCode pattern match, and the fabric node estimate that apply's
// budget checks. Shared by the CLI and the MeshLab plugin (a layer inspected with its plan).
#include "trueseams/inspect/inspect.h"
#include "trueseams/plan/load_job.h"

namespace trueseams {

/// inspectGarment over job.garment with job.resolved and job.correspondence, the warnings
/// of the reader, the pattern and the plan together, the pattern match when the plan names
/// a pattern, and (when the plan's allowances can be cut) the plan's resolution and the
/// estimated seam-band nodes (pipeline/apply.h estimateBandNodes).
InspectionReport inspectJob(const Job& job);

}  // namespace trueseams
