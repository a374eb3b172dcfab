#pragma once
// `trueseams batch`: one shard of a manifest's garments (pipeline/batch_manifest.h), each
// sewn by the same apply as `trueseams apply` (pipeline/apply_job.h), resumably: a job
// writes into a temporary folder beside its output, puts a completion marker in it last,
// and renames the folder into place, so an output folder either holds a whole result or
// is not there. A job whose folder holds a marker matching its inputs is skipped; one
// whose inputs changed since is redone; a failing job is recorded and the shard goes on.
#include <functional>
#include <string>
#include <vector>

#include "trueseams/pipeline/apply.h"
#include "trueseams/pipeline/batch_manifest.h"

namespace trueseams {

/// The marker a finished job leaves in its output folder, written last.
inline constexpr const char* kBatchDoneMarker = ".trueseams-done";

/// What one job's output was made from: the content hashes of its plan, the garment mesh
/// and the GarmentCode pattern the plan names (empty when it names none), and the batch's
/// BatchOptions::optionsTag, and the tool: its version and the seam and stitch tables it
/// reads (the shipped ones and the user's, $TRUESEAMS_SEAM_TYPES / $TRUESEAMS_STITCH_TYPES).
/// A job is complete when its folder's marker holds the same fingerprint.
struct JobFingerprint {
  std::string plan, mesh, pattern, options, tool;
  bool operator==(const JobFingerprint& o) const {
    return plan == o.plan && mesh == o.mesh && pattern == o.pattern && options == o.options && tool == o.tool;
  }
};

struct JobFingerprintResult {
  JobFingerprint fingerprint;
  Status status;  ///< BadInput when the plan is malformed or a file it names cannot be read
};

/// Reads the plan (not the mesh's geometry) and hashes the files it names; `options` is
/// copied into the fingerprint.
JobFingerprintResult fingerprintJob(const std::string& planPath, const std::string& options = "");

/// True when `outDir`/.trueseams-done exists and records `fingerprint`.
bool isJobComplete(const std::string& outDir, const JobFingerprint& fingerprint);

enum class BatchJobState { Done, Skipped, Failed };

/// "done", "skipped" or "failed".
const char* batchJobStateName(BatchJobState state);

struct BatchJobOutcome {
  BatchJob job;
  BatchJobState state = BatchJobState::Failed;
  Status status;       ///< the failure of a Failed job: the apply's one-line message and exit code
  double seconds = 0;  ///< wall time spent on the job (hashing, sewing, renaming)
  size_t fabricNodes = 0;  ///< Done jobs: nodes of fabric.ply
  std::vector<std::string> warnings;  ///< Done jobs: the apply's warnings
};

struct BatchOptions {
  Shard shard;         ///< the jobs to run: those with shard.contains(index)
  ApplyOptions apply;  ///< every job's apply options
  /// The options in `apply` that change outputs, written out (the CLI's flags): recorded in
  /// each marker, so a rerun with other options redoes every job instead of skipping it.
  std::string optionsTag;
  bool threadTubes = false;  ///< also write threads_tubes.ply (as `apply --thread-tubes`)
  /// Called as each job ends (a progress line per job); may be empty.
  std::function<void(const BatchJobOutcome&)> onJob;
};

struct BatchResult {
  std::vector<BatchJobOutcome> outcomes;  ///< the shard's jobs in manifest order
  int done = 0, skipped = 0, failed = 0;
  double seconds = 0;
};

/// Runs the shard's jobs one after another. Never stops on a failing job; exceptions a
/// job throws are caught and recorded as its failure (Internal).
BatchResult runBatch(const BatchManifest& manifest, const BatchOptions& options);

/// The machine-readable summary, format "trueseams-batch-summary/1" (docs/batch.md).
std::string batchSummaryJson(const BatchManifest& manifest, const Shard& shard, const BatchResult& result);

/// OUTROOT/batch-summary-<I>-of-<N>.json.
std::string batchSummaryPath(const std::string& outRoot, const Shard& shard);

}  // namespace trueseams
