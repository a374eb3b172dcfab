// `trueseams batch MANIFEST [--shard I/N] [-o OUTROOT]`: one shard of a list of garments,
// each sewn as `trueseams apply` sews it, resumably, so a scheduler's array job (Slurm,
// GNU parallel, Kubernetes indexed jobs) spreads a dataset over machines (docs/batch.md).
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "command.h"
#include "trueseams/pipeline/batch.h"
#include "trueseams/util/atomic_file.h"

namespace trueseams::cli {
namespace {

struct BatchArgs {
  std::string manifest;
  std::string shard;  // empty: every job, written as shard 0/1
  std::string outRoot = ".";
  // The apply flags, as `trueseams apply` has them.
  bool noRefine = false;
  bool threadTubes = false;
  double supportEdge = 0;
  double freeEdge = 0;
  double maxNodes = ApplyOptions{}.maxFabricNodes;
};

// The flags that change outputs, for the markers: rerunning with another --free-edge redoes
// every job. --max-nodes only refuses jobs, so it is left out: raising it runs the refused
// (failed) jobs and keeps the finished ones.
std::string optionsTag(const BatchArgs& a) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "refine_supports=%d support_edge=%.17g free_edge=%.17g thread_tubes=%d", a.noRefine ? 0 : 1,
                a.supportEdge, a.freeEdge, a.threadTubes ? 1 : 0);
  return buf;
}

int run(const BatchArgs& a) {
  Shard shard;
  if (!a.shard.empty()) {
    const ShardParseResult sp = parseShard(a.shard);
    if (!sp.status.ok()) return fail(static_cast<int>(sp.status.code), sp.status.message);
    shard = sp.shard;
  }
  if (!(a.supportEdge >= 0) || !(a.freeEdge >= 0) || !(a.maxNodes >= 0))
    return fail(2, "--support-edge, --free-edge and --max-nodes must be >= 0");
  const BatchManifestResult mr = readBatchManifest(a.manifest, a.outRoot);
  if (!mr.status.ok()) return fail(static_cast<int>(mr.status.code), mr.status.message);
  std::error_code ec;
  std::filesystem::create_directories(a.outRoot, ec);
  if (ec) return fail(static_cast<int>(ExitCode::WriteFailed), a.outRoot + ": cannot create folder: " + ec.message());

  BatchOptions opt;
  opt.shard = shard;
  opt.apply.refineSupports = !a.noRefine;
  opt.apply.supportEdgeLength = a.supportEdge;
  opt.apply.allowance.freeEdgeWidth = a.freeEdge;
  opt.apply.maxFabricNodes = a.maxNodes;
  opt.optionsTag = optionsTag(a);
  opt.threadTubes = a.threadTubes;
  // One line per job as it ends, flushed: a scheduler's log shows how far a shard got.
  opt.onJob = [](const BatchJobOutcome& o) {
    std::cout << batchJobStateName(o.state) << " " << o.job.index << " " << o.job.planAsListed;
    if (o.state == BatchJobState::Failed) std::cout << ": " << o.status.message;
    else std::cout << " -> " << o.job.output;
    if (o.state == BatchJobState::Done) std::cout << " (" << o.fabricNodes << " fabric nodes, " << o.seconds << " s)";
    std::cout << std::endl;
    for (const auto& w : o.warnings) std::cout << "warning: " << o.job.planAsListed << ": " << w << "\n";
  };
  const BatchResult r = runBatch(mr.manifest, opt);
  const std::string summary = batchSummaryPath(a.outRoot, shard);
  const Status st = writeFileAtomic(summary, batchSummaryJson(mr.manifest, shard, r));
  std::cout << "shard " << shard.index << "/" << shard.count << ": " << r.outcomes.size() << " of "
            << mr.manifest.jobs.size() << " jobs, " << r.done << " done, " << r.skipped << " skipped, " << r.failed
            << " failed in " << r.seconds << " s; " << summary << "\n";
  if (!st.ok()) return fail(static_cast<int>(st.code), st.message);
  return r.failed > 0 ? 1 : 0;
}

CommandRegistration reg("batch", [](CLI::App& app, int& exitCode) {
  auto args = std::make_shared<BatchArgs>();
  CLI::App* sub = app.add_subcommand("batch", "Apply every plan of a manifest, or one shard of it, resumably (docs/batch.md)");
  sub->add_option("manifest", args->manifest, "Plan paths one a line, or a trueseams-batch/1 JSON manifest")->required();
  sub->add_option("--shard", args->shard, "I/N: the jobs k with k mod N == I (0 <= I < N); default all");
  sub->add_option("-o,--output", args->outRoot, "Output root: each job's folder, default OUTROOT/<plan stem>")
      ->capture_default_str();
  sub->add_flag("--no-refine", args->noRefine, "As apply: do not refine the garment's triangles near seams (§9.3)");
  sub->add_flag("--thread-tubes", args->threadTubes, "As apply: also write threads_tubes.ply");
  sub->add_option("--support-edge", args->supportEdge, "As apply: support edge length near seams, mm (0 = 2 x resolution)");
  sub->add_option("--free-edge", args->freeEdge, "As apply: allowance of edges no operation names, mm")->capture_default_str();
  sub->add_option("--max-nodes", args->maxNodes, "As apply: refuse jobs estimated above this many fabric nodes (0 = no limit)")
      ->capture_default_str();
  sub->callback([args, &exitCode] { exitCode = run(*args); });
});

}  // namespace
}  // namespace trueseams::cli
