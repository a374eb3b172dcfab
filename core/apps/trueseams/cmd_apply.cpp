// `trueseams apply PLAN.json -o OUTDIR`: cuts the fabric with its seam allowances, meshes
// it finely near seams and lifts it onto the draped garment (paper §3.3, §7, §9.3).
#include <chrono>
#include <iostream>

#include "command.h"
#include "trueseams/pipeline/apply.h"

namespace trueseams::cli {
namespace {

struct ApplyArgs {
  std::string plan;
  std::string outDir;
  bool noRefine = false;
  bool threadTubes = false;
  double supportEdge = 0;
  double freeEdge = 0;
  double maxNodes = ApplyOptions{}.maxFabricNodes;
};

int run(const ApplyArgs& a) {
  const auto t0 = std::chrono::steady_clock::now();
  JobLoadResult jr = loadJob(a.plan);
  if (!jr.status.ok()) return fail(static_cast<int>(jr.status.code), jr.status.message);
  const double loadSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ApplyOptions opt;
  opt.refineSupports = !a.noRefine;
  opt.supportEdgeLength = a.supportEdge;
  opt.allowance.freeEdgeWidth = a.freeEdge;
  opt.maxFabricNodes = a.maxNodes;
  // A progress line per stage on long runs: once the job has run a second, each stage that
  // ends says so.
  opt.onStage = [t0](const StageTiming& st) {
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (elapsed > 1.0) std::cerr << "apply: " << st.stage << " done (" << st.seconds << " s, " << elapsed << " s so far)\n";
  };
  if (!(a.supportEdge >= 0) || !(a.freeEdge >= 0) || !(a.maxNodes >= 0))
    return fail(2, "--support-edge, --free-edge and --max-nodes must be >= 0");
  PreparedFabric pf = prepareFabric(jr.job, opt);
  if (!pf.status.ok()) return fail(static_cast<int>(pf.status.code), pf.status.message);
  LiftedFabric lf = liftFabric(pf, opt);
  if (!lf.status.ok()) return fail(static_cast<int>(lf.status.code), lf.status.message);
  Status st = writeApplyOutputs(a.outDir, jr.job, pf, lf, {{"load job", loadSeconds}}, a.threadTubes);
  if (!st.ok()) return fail(static_cast<int>(st.code), st.message);
  size_t nodes = 0;
  for (const auto& m : pf.fabric) nodes += m.positions.size();
  const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::cout << "wrote " << a.outDir << "/fabric.ply, fabric.obj, rest_angles.txt, report.json"
            << (pf.stitching.threads.empty() ? "" : a.threadTubes ? ", threads.obj, threads.mtl, threads_tubes.ply" : ", threads.obj, threads.mtl")
            << ": " << pf.garment.pieces.size() << " pieces, " << nodes << " fabric nodes, " << pf.stitching.threads.size()
            << " threads in " << total << " s\n";
  for (const auto& so : pf.stitching.operations)
    for (const auto& w : so.warnings) std::cout << "warning: " << w << "\n";
  for (const auto& w : jr.job.warnings) std::cout << "warning: " << w << "\n";
  for (const auto& op : pf.sewing.operations)
    for (const auto& w : op.warnings) std::cout << "warning: " << w << "\n";
  if (!lf.normals.status.ok()) std::cout << "warning: normal field: " << lf.normals.status.message << "\n";
  return 0;
}

CommandRegistration reg("apply", [](CLI::App& app, int& exitCode) {
  auto args = std::make_shared<ApplyArgs>();
  CLI::App* sub = app.add_subcommand("apply", "Cut, mesh and lift the garment's fabric (fabric.ply/.obj + report.json)");
  sub->add_option("plan", args->plan, "A trueseams/1 construction plan")->required();
  sub->add_option("-o,--output", args->outDir, "Output folder (created if missing)")->required();
  sub->add_flag("--no-refine", args->noRefine, "Do not refine the garment's triangles near seams (§9.3)");
  sub->add_flag("--thread-tubes", args->threadTubes, "Also write threads_tubes.ply: the threads as tubes of their thickness");
  sub->add_option("--support-edge", args->supportEdge, "Support edge length near seams, mm (0 = 2 x resolution)");
  sub->add_option("--free-edge", args->freeEdge, "Allowance of edges no operation names, mm")->capture_default_str();
  sub->add_option("--max-nodes", args->maxNodes, "Refuse jobs estimated above this many fabric nodes (0 = no limit)")
      ->capture_default_str();
  sub->callback([args, &exitCode] { exitCode = run(*args); });
});

}  // namespace
}  // namespace trueseams::cli
