// `trueseams apply PLAN.json -o OUTDIR`: cuts the fabric with its seam allowances, meshes
// it finely near seams and lifts it onto the draped garment (paper §3.3, §7, §9.3).
#include <glob.h>

#include <chrono>
#include <filesystem>
#include <iostream>
#include <map>
#include <sstream>
#include <thread>

#include "command.h"
#include "trueseams/pipeline/apply.h"
#include "trueseams/pipeline/frames.h"
#include "trueseams/util/memory.h"
#include "trueseams/util/parallel.h"
#include "trueseams/pipeline/prepared_cache.h"

namespace trueseams::cli {
namespace {

struct ApplyArgs {
  std::string plan;
  std::string outDir;
  bool noRefine = false;
  bool noPatternOptimization = false;
  bool noStitch = false;
  bool noLayerSeparation = false;
  bool threadTubes = false;
  double supportEdge = 0;
  double freeEdge = 0;
  double maxNodes = ApplyOptions{}.maxFabricNodes;
  std::string frames;  ///< glob of animation frames, empty = the plan's own drape
  std::string frameFiles = "all";  ///< files written per frame (OutputFiles, apply.h)
  std::string cache;   ///< --frames: the prepared-fabric cache, empty = OUTDIR/prepared.tscache
  bool noCache = false;
  int threads = 0;
};

double since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

/// The frames a --frames pattern names, sorted, with the output folder of each (its file
/// name without extension). Checked against the garment before any work, so a bad frame
/// refuses the run with nothing written.
int collectFrames(const std::string& pattern, const Job& job, FrameReference& reference,
                  std::vector<std::pair<std::string, std::string>>& frames) {
  glob_t g{};
  const int rc = ::glob(pattern.c_str(), 0, nullptr, &g);
  std::vector<std::string> paths;
  if (rc == 0)
    for (size_t i = 0; i < g.gl_pathc; ++i) paths.push_back(g.gl_pathv[i]);
  ::globfree(&g);
  if (paths.empty()) return fail(2, "--frames '" + pattern + "': no file matches");
  Status st = readFrameReference(job, reference);
  if (!st.ok()) return fail(static_cast<int>(st.code), st.message);
  std::map<std::string, std::string> byStem;
  for (const auto& p : paths) {
    const std::string stem = std::filesystem::path(p).stem().string();
    if (byStem.count(stem)) return fail(2, "--frames: " + byStem[stem] + " and " + p + " would both write the folder '" + stem + "'");
    byStem[stem] = p;
    FrameDrape f;
    st = readFrame(p, reference, f);
    if (!st.ok()) return fail(static_cast<int>(st.code), st.message);
    frames.push_back({p, stem});
  }
  return 0;
}

/// The 2D work of a --frames run: from the cache when it holds this job's, else done and
/// cached (pipeline/prepared_cache.h). One line says which, and why a cache was not used.
/// A cache that cannot be written costs the next run the time, not this one its output.
int prepareWithCache(const ApplyArgs& a, const Job& job, const ApplyOptions& opt, PreparedFabric& pf) {
  const std::string path =
      a.noCache ? "" : a.cache.empty() ? (std::filesystem::path(a.outDir) / "prepared.tscache").string() : a.cache;
  CachedPreparation cp = prepareCached(job, opt, path);
  if (path.empty()) {
    std::cout << "cache not used (--no-cache)\n";
  } else if (cp.used) {
    std::cout << "cache used: " << path << " (" << cp.load.bytes << " bytes, read in " << cp.readSeconds
              << " s; the 2D work is not redone)\n";
  } else if (cp.checked) {
    std::cout << "cache " << cacheStateName(cp.load.state) << ": " << path << ": " << cp.load.reason
              << (cp.load.state == CacheState::Missing ? "; preparing and writing it\n" : "; preparing and rebuilding it\n");
  }
  if (!cp.prepared.status.ok()) return fail(static_cast<int>(cp.prepared.status.code), cp.prepared.status.message);
  if (!path.empty() && !cp.used) {
    std::error_code ec;
    if (cp.written.ok())
      std::cout << "cache written: " << path << " (" << std::filesystem::file_size(path, ec) << " bytes in " << cp.writeSeconds << " s)\n";
    else
      std::cout << "warning: cache not written: " << cp.written.message << "\n";
  }
  pf = std::move(cp.prepared);
  return 0;
}

int run(const ApplyArgs& a) {
  const auto t0 = std::chrono::steady_clock::now();
  JobLoadResult jr = loadJob(a.plan);
  if (!jr.status.ok()) return fail(static_cast<int>(jr.status.code), jr.status.message);
  const double loadSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ApplyOptions opt;
  opt.refineSupports = !a.noRefine;
  opt.optimizePattern = !a.noPatternOptimization;
  opt.stitch = !a.noStitch;
  opt.separateLayers = !a.noLayerSeparation;
  opt.supportEdgeLength = a.supportEdge;
  opt.allowance.freeEdgeWidth = a.freeEdge;
  opt.maxFabricNodes = a.maxNodes;
  opt.threads = a.threads;
  // A progress line per stage on long runs: once the job has run a second, each stage that
  // ends says so.
  opt.onStage = [t0](const StageTiming& st) {
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (elapsed <= 1.0) return;
    std::ostringstream line;  // one write: frames run concurrently
    line << "apply: " << st.stage << " done (" << st.seconds << " s, " << elapsed << " s so far)\n";
    std::cerr << line.str();
  };
  if (!(a.supportEdge >= 0) || !(a.freeEdge >= 0) || !(a.maxNodes >= 0) || a.threads < 0)
    return fail(2, "--support-edge, --free-edge, --max-nodes and --threads must be >= 0");
  OutputFiles files;
  if (Status st = parseOutputFiles(a.frameFiles, files); !st.ok()) return fail(2, "--frame-files: " + st.message);
  if (a.frames.empty() && a.frameFiles != "all") return fail(2, "--frame-files needs --frames");
  if (a.frames.empty() && (a.noCache || !a.cache.empty()))
    return fail(2, "--cache and --no-cache only apply to --frames runs (the cache keeps the 2D work between them)");
  FrameReference reference;
  std::vector<std::pair<std::string, std::string>> frames;
  if (!a.frames.empty())
    if (int rc = collectFrames(a.frames, jr.job, reference, frames)) return rc;
  PreparedFabric pf;
  if (!frames.empty()) {
    // The same large arrays made and freed frame after frame: kept in the heap for the
    // next, not faulted in again (util/memory.h).
    keepFreedMemoryForReuse();
    // The 2D work once (or not at all, from the cache), then per frame: its drape, the
    // lift, the files (pipeline/frames.h).
    if (int rc = prepareWithCache(a, jr.job, opt, pf)) return rc;
    std::cout << "prepared " << pf.garment.pieces.size() << " pieces in " << since(t0) << " s\n";
    const FrameSetup setup = prepareFrames(jr.job, pf, opt);
    if (!setup.status.ok()) return fail(static_cast<int>(setup.status.code), jr.job.plan.path + ": " + setup.status.message);
    opt.restAngles = files.restAngles;
    // Frames are independent once the 2D work is done: up to --threads of them are lifted
    // and written at once, each on one thread (the same bytes as one after the other), and
    // reported in order.
    const int workers = std::max(1, a.threads > 0 ? a.threads : static_cast<int>(std::thread::hardware_concurrency()));
    ApplyOptions frameOpt = opt;
    frameOpt.threads = 1;
    struct FrameRun {
      Status status;
      std::string line, warning;
    };
    for (size_t first = 0; first < frames.size(); first += static_cast<size_t>(workers)) {
      const size_t count = std::min(frames.size() - first, static_cast<size_t>(workers));
      std::vector<FrameRun> runs(count);
      parallelFor(count, workers, [&](size_t i) {
        const auto& [path, stem] = frames[first + i];
        FrameRun& fr = runs[i];
        const auto tf = std::chrono::steady_clock::now();
        FrameDrape fd;
        fr.status = readFrame(path, reference, fd);
        if (!fr.status.ok()) return;
        const double readSeconds = since(tf);
        const LiftedFrame lfr = liftFrame(jr.job, pf, setup, fd, frameOpt);
        if (!(fr.status = lfr.status).ok()) return;
        const auto tw = std::chrono::steady_clock::now();
        const std::string dir = (std::filesystem::path(a.outDir) / stem).string();
        fr.status = writeApplyOutputs(dir, jr.job, pf, lfr.lifted,
                                      {{"read frame", readSeconds}, {"frame drape", lfr.loadSeconds}, {"frame support refinement", lfr.refineSeconds}},
                                      a.threadTubes, path, 1, files);
        if (!fr.status.ok()) return;
        double liftSeconds = 0;
        for (const auto& t : lfr.lifted.timings) liftSeconds += t.seconds;
        std::ostringstream line;
        line << "frame " << path << " -> " << dir << ": read " << readSeconds << " s, drape " << lfr.loadSeconds << " s, refinement "
             << lfr.refineSeconds << " s, lift " << liftSeconds << " s, write " << since(tw) << " s, " << since(tf) << " s in all\n";
        fr.line = line.str();
        for (const auto& w : liftWarnings(lfr.lifted)) fr.warning += "warning: " + path + ": " + w + "\n";
      });
      for (const FrameRun& fr : runs) {
        if (!fr.status.ok()) return fail(static_cast<int>(fr.status.code), fr.status.message);
        std::cout << fr.line << fr.warning;
      }
    }
    std::cout << "wrote " << frames.size() << " frames in " << since(t0) << " s\n";
    return 0;
  }
  pf = prepareFabric(jr.job, opt);
  if (!pf.status.ok()) return fail(static_cast<int>(pf.status.code), pf.status.message);
  LiftedFabric lf = liftFabric(pf, opt);
  if (!lf.status.ok()) return fail(static_cast<int>(lf.status.code), lf.status.message);
  Status st = writeApplyOutputs(a.outDir, jr.job, pf, lf, {{"load job", loadSeconds}}, a.threadTubes, "", a.threads);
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
  for (const auto& w : liftWarnings(lf)) std::cout << "warning: " << w << "\n";
  return 0;
}

CommandRegistration reg("apply", [](CLI::App& app, int& exitCode) {
  auto args = std::make_shared<ApplyArgs>();
  CLI::App* sub = app.add_subcommand("apply", "Cut, mesh and lift the garment's fabric (fabric.ply/.obj + report.json)");
  sub->add_option("plan", args->plan, "A trueseams/1 construction plan")->required();
  sub->add_option("-o,--output", args->outDir, "Output folder (created if missing)")->required();
  sub->add_flag("--no-refine", args->noRefine, "Do not refine the garment's triangles near seams (§9.3)");
  sub->add_flag("--no-pattern-optimisation", args->noPatternOptimization,
                "Sew on the pattern as given: no pattern-space optimisation (§6.2) of seams that later seams cross");
  sub->add_flag("--no-stitch", args->noStitch, "Fold the seams but lay no threads (§8): no threads.obj, and later folds leave them no room");
  sub->add_flag("--no-layer-separation", args->noLayerSeparation,
                "Keep Eq. 8's lift as it is where layers cross at sharp turns of the drape (not re-lifted along one direction)");
  sub->add_flag("--thread-tubes", args->threadTubes, "Also write threads_tubes.ply: the threads as tubes of their thickness");
  sub->add_option("--support-edge", args->supportEdge, "Support edge length near seams, mm (0 = 2 x resolution)");
  sub->add_option("--free-edge", args->freeEdge, "Allowance of edges no operation names, mm")->capture_default_str();
  sub->add_option("--frames", args->frames,
                  "Animation frames (a glob, quoted: 'frames/*.obj'): the garment's vertices moved; the 2D work is done "
                  "once and each frame is lifted into OUTDIR/<frame name>/");
  sub->add_option("--frame-files", args->frameFiles,
                  "Files written per frame, comma-separated: ply, obj, rest_angles, threads, or all (report.json always)")
      ->capture_default_str();
  CLI::Option* cache = sub->add_option("--cache", args->cache,
                  "With --frames: the file that keeps the 2D work for later runs of the same plan, garment and options "
                  "(default OUTDIR/prepared.tscache); a stale or damaged one is rebuilt");
  sub->add_flag("--no-cache", args->noCache, "With --frames: neither read nor write the 2D work's cache")->excludes(cache);
  sub->add_option("--threads", args->threads, "Threads for the work done per piece, the normal field's separate parts, writing, and frames lifted at once (0 = every core); the output is the same")
      ->capture_default_str();
  sub->add_option("--max-nodes", args->maxNodes, "Refuse jobs estimated above this many fabric nodes (0 = no limit)")
      ->capture_default_str();
  sub->callback([args, &exitCode] { exitCode = run(*args); });
});

}  // namespace
}  // namespace trueseams::cli
