#include "trueseams/pipeline/batch.h"

#include <chrono>
#include <filesystem>
#include <new>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "trueseams/pipeline/apply_job.h"
#include "trueseams/plan/plan_reader.h"
#include "trueseams/util/atomic_file.h"
#include "trueseams/plan/catalog.h"
#include "trueseams/util/content_hash.h"

namespace trueseams {
namespace {

namespace fs = std::filesystem;

nlohmann::ordered_json markerJson(const std::string& planPath, const JobFingerprint& fp) {
  return {{"format", "trueseams-batch-done/1"},
          {"plan", planPath},
          {"plan_hash", fp.plan},
          {"mesh_hash", fp.mesh},
          {"pattern_hash", fp.pattern},
          {"options", fp.options},
          {"tool", fp.tool}};
}

// Host and process make the temporary folder's name unique when two machines share the
// output file system; the "." keeps it out of `ls` and out of anything globbing outputs.
std::string partialSuffix() {
  char host[256] = {0};
  if (::gethostname(host, sizeof host - 1) != 0) host[0] = 0;
  return std::string(host) + "-" + std::to_string(::getpid());
}

bool isEmptyFolder(const fs::path& p) {
  std::error_code ec;
  return fs::is_directory(p, ec) && fs::is_empty(p, ec) && !ec;
}

// The job's own folder and the temporary names beside it.
struct JobPaths {
  fs::path out, parent, partial, old;
  std::string partialPrefix;
};

JobPaths jobPaths(const std::string& output) {
  JobPaths p;
  p.out = fs::path(output).lexically_normal();
  if (p.out.filename().empty()) p.out = p.out.parent_path();  // "out/a/" -> "out/a"
  p.parent = p.out.parent_path().empty() ? fs::path(".") : p.out.parent_path();
  const std::string name = p.out.filename().string();
  p.partialPrefix = "." + name + ".partial-";
  p.partial = p.parent / (p.partialPrefix + partialSuffix());
  p.old = p.parent / ("." + name + ".old-" + partialSuffix());
  return p;
}

Status writeFailure(const fs::path& p, const std::string& what, const std::error_code& ec) {
  return Status::failure(ExitCode::WriteFailed, formatLocated(p.string(), "", what + ": " + ec.message()));
}

// An interrupted run of this job leaves its partial folder behind (and, between the two
// renames, its old output under .old-); neither was ever taken as done, so both go.
void removeLeftovers(const JobPaths& p) {
  std::error_code ec;
  const std::string oldPrefix = "." + p.out.filename().string() + ".old-";
  for (fs::directory_iterator it(p.parent, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string n = it->path().filename().string();
    if (n.rfind(p.partialPrefix, 0) == 0 || n.rfind(oldPrefix, 0) == 0) {
      std::error_code rec;
      fs::remove_all(it->path(), rec);
    }
  }
}

BatchJobOutcome runJob(const BatchJob& job, const BatchOptions& options) {
  BatchJobOutcome o;
  o.job = job;
  const JobPaths p = jobPaths(job.output);
  const JobFingerprintResult fp = fingerprintJob(job.plan, options.optionsTag);
  std::error_code ec;
  const bool outExists = fs::exists(p.out, ec);
  if (fp.status.ok() && outExists && isJobComplete(p.out.string(), fp.fingerprint)) {
    o.state = BatchJobState::Skipped;
    return o;
  }
  // Replace only what a batch made (a stale marker) or an empty folder: anything else in
  // the way is someone's data, which a manifest typo must not delete.
  if (outExists && !fs::exists(p.out / kBatchDoneMarker, ec) && !isEmptyFolder(p.out)) {
    o.status = Status::failure(ExitCode::BadInput,
                               formatLocated(p.out.string(), "", std::string("exists and holds no ") + kBatchDoneMarker +
                                                                     " (not written by trueseams batch); remove it or "
                                                                     "name another output"));
    return o;
  }
  fs::create_directories(p.parent, ec);
  if (ec) {
    o.status = writeFailure(p.parent, "cannot create folder", ec);
    return o;
  }
  removeLeftovers(p);
  // Without a fingerprint (a missing mesh, a malformed plan) the apply still runs, so the
  // job fails with the message `trueseams apply` gives for the same plan.
  const ApplyJobResult ar = applyPlanFile(job.plan, p.partial.string(), options.apply, options.threadTubes);
  Status st = !ar.status.ok() ? ar.status : fp.status;
  if (st.ok())
    st = writeFileAtomic((p.partial / kBatchDoneMarker).string(), markerJson(job.plan, fp.fingerprint).dump(2) + "\n");
  if (st.ok() && fs::exists(p.out, ec)) {
    fs::rename(p.out, p.old, ec);
    if (ec) st = writeFailure(p.out, "cannot move the previous output aside", ec);
  }
  if (st.ok()) {
    fs::rename(p.partial, p.out, ec);
    if (ec) st = writeFailure(p.out, "cannot rename the finished output into place", ec);
  }
  fs::remove_all(st.ok() ? p.old : p.partial, ec);
  o.status = st;
  o.state = st.ok() ? BatchJobState::Done : BatchJobState::Failed;
  if (st.ok()) {
    o.fabricNodes = ar.fabricNodes;
    o.warnings = ar.warnings;
  }
  return o;
}

}  // namespace

JobFingerprintResult fingerprintJob(const std::string& planPath, const std::string& options) {
  JobFingerprintResult r;
  r.fingerprint.options = options;
  r.fingerprint.tool = toolFingerprint();
  r.status = hashFile(planPath, r.fingerprint.plan);
  if (!r.status.ok()) return r;
  const PlanReadResult pr = readPlan(planPath);
  if (!pr.status.ok()) {
    r.status = pr.status;
    return r;
  }
  r.status = hashFile(pr.plan.meshPath, r.fingerprint.mesh);
  if (r.status.ok() && !pr.plan.patternPath.empty()) r.status = hashFile(pr.plan.patternPath, r.fingerprint.pattern);
  return r;
}

bool isJobComplete(const std::string& outDir, const JobFingerprint& fingerprint) {
  std::string text;
  if (!readFileToString((fs::path(outDir) / kBatchDoneMarker).string(), text).ok()) return false;
  const auto j = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (!j.is_object() || j.value("format", "") != "trueseams-batch-done/1") return false;
  const JobFingerprint recorded{j.value("plan_hash", ""), j.value("mesh_hash", ""), j.value("pattern_hash", ""),
                                j.value("options", ""), j.value("tool", "")};
  return recorded == fingerprint;
}

const char* batchJobStateName(BatchJobState state) {
  switch (state) {
    case BatchJobState::Done: return "done";
    case BatchJobState::Skipped: return "skipped";
    case BatchJobState::Failed: return "failed";
  }
  return "failed";
}

BatchResult runBatch(const BatchManifest& manifest, const BatchOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  BatchResult r;
  for (const BatchJob& job : manifest.jobs) {
    if (!options.shard.contains(job.index)) continue;
    const auto j0 = std::chrono::steady_clock::now();
    BatchJobOutcome o;
    try {
      o = runJob(job, options);
    } catch (const std::bad_alloc&) {
      o.job = job;
      o.status = Status::failure(ExitCode::Internal, formatLocated(job.plan, "", "out of memory"));
    } catch (const std::exception& e) {
      o.job = job;
      o.status = Status::failure(ExitCode::Internal, formatLocated(job.plan, "", std::string("internal error: ") + e.what()));
    }
    if (!o.status.ok()) o.state = BatchJobState::Failed;
    o.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - j0).count();
    (o.state == BatchJobState::Done ? r.done : o.state == BatchJobState::Skipped ? r.skipped : r.failed) += 1;
    if (options.onJob) options.onJob(o);
    r.outcomes.push_back(std::move(o));
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

std::string batchSummaryJson(const BatchManifest& manifest, const Shard& shard, const BatchResult& result) {
  nlohmann::ordered_json s;
  s["format"] = "trueseams-batch-summary/1";
  s["manifest"] = manifest.path;
  s["shard"] = {{"index", shard.index}, {"count", shard.count}};
  s["counts"] = {{"manifest_jobs", manifest.jobs.size()},
                 {"shard_jobs", result.outcomes.size()},
                 {"done", result.done},
                 {"skipped", result.skipped},
                 {"failed", result.failed}};
  s["seconds"] = result.seconds;
  nlohmann::ordered_json jobs = nlohmann::ordered_json::array();
  for (const auto& o : result.outcomes) {
    nlohmann::ordered_json j{{"index", o.job.index},
                             {"plan", o.job.plan},
                             {"output", o.job.output},
                             {"state", batchJobStateName(o.state)},
                             {"seconds", o.seconds}};
    if (o.state == BatchJobState::Failed) {
      j["exit_code"] = static_cast<int>(o.status.code);
      j["error"] = o.status.message;
    }
    if (o.state == BatchJobState::Done) {
      j["fabric_nodes"] = o.fabricNodes;
      j["warnings"] = o.warnings;
    }
    jobs.push_back(j);
  }
  s["jobs"] = jobs;
  return s.dump(2) + "\n";
}

std::string batchSummaryPath(const std::string& outRoot, const Shard& shard) {
  return ((outRoot.empty() ? fs::path(".") : fs::path(outRoot)) /
          ("batch-summary-" + std::to_string(shard.index) + "-of-" + std::to_string(shard.count) + ".json"))
      .string();
}

}  // namespace trueseams
