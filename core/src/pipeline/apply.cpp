#include "trueseams/pipeline/apply.h"

#include "trueseams/util/parallel.h"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>

#include <nlohmann/json.hpp>

#include "trueseams/allowance/band_budget.h"
#include "trueseams/fabric/support.h"
#include "trueseams/fold/capture_widths.h"
#include "trueseams/seamline/build_seamline.h"
#include "trueseams/stitch/thread_clearance.h"
#include "trueseams/stitch/thread_lift.h"
#include "trueseams/stitch/thread_output.h"
#include "trueseams/util/atomic_file.h"
#include "trueseams/util/memory.h"
#include "trueseams/util/error.h"
#include "trueseams/util/parallel.h"

namespace trueseams {
namespace {

class Stopwatch {
 public:
  Stopwatch() : t0_(std::chrono::steady_clock::now()) {}
  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
  }

 private:
  std::chrono::steady_clock::time_point t0_;
};

void record(std::vector<StageTiming>& timings, const ApplyOptions& options, StageTiming t) {
  timings.push_back(t);
  if (options.onStage) options.onStage(timings.back());
}

Status fail(const Job& job, const std::string& where, const std::string& message) {
  return Status::failure(ExitCode::BadInput, formatLocated(job.plan.path, where, message));
}

}  // namespace

double estimateBandNodes(const AllowancePlan& plan, double resolution) {
  double area = 0;
  for (const auto& piece : plan.pieces)
    for (const auto& b : piece.bands) {
      double length = 0;
      for (size_t i = 0; i + 1 < b.seamLine.size(); ++i) length += (b.seamLine[i + 1] - b.seamLine[i]).norm();
      area += length * (b.captureInside + b.captureOutside);
    }
  return referenceNodeCount(area, area, resolution, resolution);
}

PreparedFabric prepareFabric(const Job& job, const ApplyOptions& options) {
  PreparedFabric out;
  out.garment = job.garment;
  out.resolved = job.resolved;
  const double resolution = job.plan.resolution;

  // Fine bands as wide as each seam type's capture (§4.3, §9.3).
  AllowancePlanOptions allowanceOptions = options.allowance;
  if (allowanceOptions.capture.empty())
    allowanceOptions.capture = fold::nominalCaptureWidths(out.garment, out.resolved, job.plan.fabrics, options.bandLayers,
                                                          allowanceOptions.foldCapture);
  AllowancePlan cutPlan = allowanceSpecsFromPlan(out.garment, out.resolved, allowanceOptions);
  if (!cutPlan.status.ok()) {
    out.status = cutPlan.status;
    return out;
  }
  if (options.maxFabricNodes > 0) {
    // Names what makes the bands large: an operation's allowance or capture, or the
    // resolution (allowance/band_budget.h).
    const BandBudget budget = estimateBandBudget(cutPlan, out.resolved, resolution, options.maxFabricNodes);
    if (budget.overBudget) {
      // A garment in the wrong unit is the likeliest cause of a budget a thousand times over.
      const std::string size = garmentSizeNote(job.garment);
      out.status = fail(job, budget.where, budget.message + (size.empty() ? "" : "; " + size));
      return out;
    }
  }

  if (options.refineSupports) {
    Stopwatch sw;
    // One band per chunk of every operation, as wide as the fabric band that will lie on
    // it: the refined triangles are the supports of the fine fabric nodes.
    std::vector<lift::RefinementBand> bands;
    std::vector<std::pair<size_t, std::pair<size_t, size_t>>> owner;  // op, (side, chunk)
    for (size_t oi = 0; oi < out.resolved.operations.size(); ++oi) {
      const auto& ro = out.resolved.operations[oi];
      for (size_t s = 0; s < ro.sides.size(); ++s)
        for (size_t c = 0; c < ro.sides[s].size(); ++c) {
          double capture = options.allowance.minCapture;
          for (const auto& b : cutPlan.pieces[ro.sides[s][c].piece].bands)
            if (b.operation == static_cast<int>(oi)) capture = std::max(capture, b.captureInside);
          bands.push_back({ro.sides[s][c], capture});
          owner.push_back({oi, {s, c}});
        }
    }
    lift::SupportRefinementOptions ro;
    ro.targetEdgeLength = options.supportEdgeLength > 0 ? options.supportEdgeLength : 2.0 * resolution;
    out.refinement = lift::refineSupports(out.garment, bands, ro);
    if (out.refinement.status.code == ExitCode::BadInput) {
      out.status = out.refinement.status;
      return out;
    }
    for (size_t k = 0; k < bands.size(); ++k)
      out.resolved.operations[owner[k].first].sides[owner[k].second.first][owner[k].second.second] =
          out.refinement.refinedBands[k];
    // Bands moved with the refined loops: cut again on the refined pieces.
    cutPlan = allowanceSpecsFromPlan(out.garment, out.resolved, allowanceOptions);
    if (!cutPlan.status.ok()) {
      out.status = cutPlan.status;
      return out;
    }
    record(out.timings, options, {"support refinement", sw.seconds()});
  }

  // §6.2: the pattern the cut, the meshing and the sewing work on; the input's is kept to
  // give back once they are done.
  std::vector<std::vector<Vec2d>> inputPattern;
  if (options.optimizePattern && options.fold) {
    Stopwatch sw;
    std::vector<pattern::OperationSeamline> seamlines(out.resolved.operations.size());
    for (size_t oi = 0; oi < seamlines.size(); ++oi) {
      const auto& ro = out.resolved.operations[oi];
      seamline::SeamlineBuildResult br = seamline::buildSeamline(out.garment, ro, 0.0, {{0.0, 0.0}});
      if (!br.status.ok()) continue;  // the sewing names it
      pattern::OperationSeamline& os = seamlines[oi];
      os.seamline = std::move(br.seamline);
      for (int s = 0; s < 2; ++s) {
        double c = options.allowance.minCapture;
        if (oi < allowanceOptions.capture.size())
          c = std::max({c, allowanceOptions.capture[oi].inside[s], allowanceOptions.capture[oi].outside[s]});
        os.capture[s] = c;
      }
      os.constrainable = ro.op.kind == OperationKind::Seam && os.seamline.sideCount == 2 &&
                         os.seamline.sides[0].segments() == os.seamline.sides[1].segments();
    }
    out.patternOptimization = pattern::optimizePattern(out.garment, seamlines, options.pattern);
    if (out.patternOptimization.changed) {
      inputPattern.resize(out.garment.pieces.size());
      for (size_t pi = 0; pi < out.garment.pieces.size(); ++pi) {
        Piece& p = out.garment.pieces[pi];
        for (auto v : p.mesh.vertices()) {
          inputPattern[pi].push_back(p.pattern(v));
          p.pattern(v) = out.patternOptimization.pattern[pi][v.idx()];
        }
      }
    }
    std::vector<std::vector<Vec2d>>().swap(out.patternOptimization.pattern);
    record(out.timings, options, {"pattern optimisation", sw.seconds()});
  }

  {
    Stopwatch sw;
    std::vector<AllowanceOutline> outlines(out.garment.pieces.size());
    parallelFor(
        outlines.size(), options.threads,
        [&](size_t pi) {
          outlines[pi] = computeAllowanceOutline(out.garment.pieces[pi], static_cast<int>(pi),
                                                 cutPlan.pieces[pi].allowance, options.outline);
        },
        [&](size_t done) { reportProgress(options.onProgress, "allowance outlines", done, outlines.size()); });
    for (size_t pi = 0; pi < outlines.size(); ++pi)  // the first piece that fails, whatever the threads
      if (!outlines[pi].status.ok()) {
        out.status = fail(job, "", "piece \"" + out.garment.pieces[pi].name + "\": " + outlines[pi].status.message);
        return out;
      }
    out.outlines = std::move(outlines);
    record(out.timings, options, {"allowance outlines", sw.seconds()});
  }

  {
    Stopwatch sw;
    std::vector<FabricMesh> fabric(out.garment.pieces.size());
    parallelFor(fabric.size(), options.threads, [&](size_t pi) {
      FabricMeshOptions mo = options.mesh;
      mo.resolution = resolution;
      mo.computeSupport = true;  // lifting needs every node's support
      // Far from seams the fabric keeps the input's own resolution: the mean pattern edge
      // of the piece as read, not of its refined copy (whose seam bands are fine).
      if (options.mesh.coarseSize <= 0) mo.coarseSize = meanPatternEdgeLength(job.garment.pieces[pi]);
      fabric[pi] = meshFabric(out.garment.pieces[pi], out.outlines[pi], cutPlan.pieces[pi].bands, mo);
    }, [&](size_t done) { reportProgress(options.onProgress, "fabric meshing", done, fabric.size()); });
    for (size_t pi = 0; pi < fabric.size(); ++pi)
      if (!fabric[pi].status.ok()) {
        out.status = Status::failure(fabric[pi].status.code, formatLocated(job.plan.path, "", "piece \"" + out.garment.pieces[pi].name + "\": " + fabric[pi].status.message));
        return out;
      }
    out.fabric = std::move(fabric);
    // CGAL's triangulations are gone: their pages back before folding adds its own (the
    // skirt's peak came at the end of folding, with them still resident: 400 -> 381 MB).
    releaseFreedMemory();
    record(out.timings, options, {"fabric meshing", sw.seconds()});
  }

  if (options.fold) {
    Stopwatch sw;
    fold::SewOptions sew = options.sew;
    sew.threads = options.threads;
    sew.threadsTakeRoom = options.stitch;
    if (options.onProgress) sew.onProgress = options.onProgress;
    out.sewing = fold::sewGarment(out.garment, out.resolved, job.plan.fabrics, resolution, out.fabric, sew);
    if (!out.sewing.status.ok()) {
      out.status = Status::failure(out.sewing.status.code, formatLocated(job.plan.path, "", out.sewing.status.message));
      return out;
    }
    record(out.timings, options, {"folding", sw.seconds()});
    if (options.stitch) {
      Stopwatch ss;
      stitch::StitchOptions stitching = options.stitching;
      if (options.onProgress) stitching.onProgress = options.onProgress;
      out.stitching = stitch::stitchGarment(out.garment, out.resolved, job.plan.fabrics, out.sewing, out.fabric, resolution,
                                            stitching);
      if (!out.stitching.status.ok()) {
        out.status = Status::failure(out.stitching.status.code, formatLocated(job.plan.path, "", out.stitching.status.message));
        return out;
      }
      record(out.timings, options, {"stitching", ss.seconds()});
    }
    if (!options.keepCaptures)
      for (fold::SewnOperation& op : out.sewing.operations) std::vector<fold::CapturedNode>().swap(op.captured);
    // Folding's working memory (Sewing) and the captures are gone: give the pages back
    // before the lift's arrays are made. (The 522 -> 491 MiB once credited to this came
    // from the rest of its commit: the call did nothing until 11ede3c, and since then the
    // skirt's and the 5 mm sweatshirt's peaks are the same within a run's noise.)
    releaseFreedMemory();
  }

  size_t total = 0;
  for (const FabricMesh& fm : out.fabric) {
    out.nodeOffset.push_back(static_cast<int>(total));
    total += fm.positions.size();
  }
  out.nodes.resize(total);
  out.restNodes.resize(total);
  // Per mesh, per node, whether it was meshed (not one of the sewing's splits), and where
  // its support as meshed is when the sewing replaced it (index into replacedSupports, else
  // -1: the mesh still holds it). Global node ids below nodesBefore are the meshed nodes.
  constexpr int kSplit = -2;
  std::vector<std::vector<int>> meshedIndex(out.fabric.size());
  for (size_t pi = 0; pi < out.fabric.size(); ++pi) meshedIndex[pi].assign(out.fabric[pi].positions.size(), options.fold ? kSplit : -1);
  if (options.fold) {
    const auto& replaced = out.sewing.replacedSupports;
    size_t r = 0;
    for (int g = 0; g < out.sewing.nodesBefore; ++g) {
      while (r < replaced.size() && replaced[r].first < g) ++r;
      const bool moved = r < replaced.size() && replaced[r].first == g;
      meshedIndex[out.sewing.nodeMesh[g]][out.sewing.nodeLocal[g]] = moved ? static_cast<int>(r) : -1;
    }
  }
  parallelFor(out.fabric.size(), options.threads, [&](size_t pi) {
    const FabricMesh& fm = out.fabric[pi];
    const size_t o = static_cast<size_t>(out.nodeOffset[pi]);
    std::unique_ptr<SupportLocator> locator;  // for nodes the sewing added
    for (size_t n = 0; n < fm.positions.size(); ++n) {
      const NodeSupport& s = fm.support[n];
      out.nodes[o + n] = lift::FabricNodeSupport{s.piece, s.triangle, s.bary, fm.height[n]};
      NodeSupport cut;
      if (meshedIndex[pi][n] >= 0) {
        cut = out.sewing.replacedSupports[meshedIndex[pi][n]].second;
      } else if (meshedIndex[pi][n] != kSplit) {
        cut = s;
      } else {
        if (!locator) locator = std::make_unique<SupportLocator>(out.garment.pieces[pi], static_cast<int>(pi), out.outlines[pi].foldLine);
        cut = locator->locate(fm.positions[n]);
      }
      out.restNodes[o + n] = lift::FabricNodeSupport{cut.piece, cut.triangle, cut.bary, 0.0};
    }
  });
  std::vector<std::pair<int, NodeSupport>>().swap(out.sewing.replacedSupports);  // in restNodes now
  if (!inputPattern.empty()) {
    // The input pattern back: each node's cut position is its cut support's barycentric
    // point on it (the supports, and so the lift, do not change).
    for (size_t pi = 0; pi < out.fabric.size(); ++pi) {
      FabricMesh& fm = out.fabric[pi];
      for (size_t n = 0; n < fm.positions.size(); ++n) {
        const lift::FabricNodeSupport& r = out.restNodes[out.nodeOffset[pi] + n];
        const Piece& p = out.garment.pieces[r.piece];
        Vec2d q(0, 0);
        int k = 0;
        for (auto v : p.mesh.fv_range(FaceHandle(r.face))) q += r.bary[k++] * inputPattern[r.piece][v.idx()];
        fm.positions[n] = q;
      }
    }
    for (size_t pi = 0; pi < out.garment.pieces.size(); ++pi)
      for (auto v : out.garment.pieces[pi].mesh.vertices()) out.garment.pieces[pi].pattern(v) = inputPattern[pi][v.idx()];
  }
  // Thread points lifted as the fabric nodes they are (§8), from supports made once here.
  out.threadSupports = stitch::threadNodeSupports(out.stitching, out.fabric, out.garment);
  if (!options.keepFabricSupport)  // in nodes and restNodes now
    for (FabricMesh& fm : out.fabric) std::vector<NodeSupport>().swap(fm.support);
  measurePrepared(out);
  return out;
}

void measurePrepared(PreparedFabric& prepared) {
  prepared.fabricStats.clear();
  prepared.patternAreas.clear();
  for (const FabricMesh& m : prepared.fabric) prepared.fabricStats.push_back(fabricMeshStats(m));
  for (const Piece& p : prepared.garment.pieces) prepared.patternAreas.push_back(p.patternArea());
}

LiftedFabric liftFabric(const PreparedFabric& prepared, const ApplyOptions& options) {
  return liftFabric(prepared, prepared.garment, options);
}

namespace {

/// The seamed surface of `drape` (a drape of prepared.garment) and Eq. 9's problem on it.
LiftSetup setupOn(const PreparedFabric& prepared, const Garment& drape) {
  Stopwatch sw;
  LiftSetup setup;
  setup.surface = lift::buildSeamedSurface(drape);
  setup.problem = lift::prepareNormalField(setup.surface, lift::triangleHeightRanges(setup.surface, prepared.nodes));
  setup.seconds = sw.seconds();
  return setup;
}

/// The lift on `surface` (a drape of prepared.garment) with its problem prepared.
/// The name of every sewn operation, in construction order (threads.obj's groups, the
/// thread clearance's warnings).
std::vector<std::string> operationNames(const fold::SewResult& sewing) {
  std::vector<std::string> names;
  for (const auto& op : sewing.operations) names.push_back(op.name);
  return names;
}

LiftedFabric liftOn(const PreparedFabric& prepared, const lift::SeamedSurface& surface,
                    const lift::NormalFieldProblem& problem, double setupSeconds, const ApplyOptions& options) {
  LiftedFabric out;
  record(out.timings, options, {"seamed surface", setupSeconds});
  Stopwatch sn;
  lift::NormalFieldOptions normals = options.normals;
  if (options.onProgress) normals.onProgress = options.onProgress;
  normals.threads = options.threads;
  out.normals = lift::solveNormalField(problem, surface, normals);
  record(out.timings, options, {"normal field", sn.seconds()});
  if (out.normals.status.code == ExitCode::BadInput) {
    out.status = out.normals.status;
    return out;
  }
  Stopwatch sl;
  lift::LiftResult lr = lift::liftNodes(surface, out.normals.normals, prepared.nodes);
  record(out.timings, options, {"lift", sl.seconds()});
  if (!lr.status.ok()) {
    out.status = lr.status;
    return out;
  }
  out.positions = std::move(lr.positions);
  if (options.separateLayers) {
    Stopwatch sp;
    lift::LayerSeparationOptions lo = options.layers;
    lo.threads = options.threads;
    out.layers = lift::separateLayers(surface, out.normals.normals, prepared.nodes, prepared.fabric, prepared.nodeOffset,
                                      out.positions, lo);
    record(out.timings, options, {"layer separation", sp.seconds()});
  }
  if (!prepared.stitching.threads.empty()) {
    Stopwatch st;
    out.threads = stitch::liftThreadPoints(prepared.stitching, prepared.threadSupports, surface, out.normals.normals,
                                           prepared.fabric, prepared.nodeOffset, out.positions);
    if (out.threads.empty()) {
      out.status = Status::failure(ExitCode::BadInput, "threads: a stitch node's support names no face of its piece");
      return out;
    }
    stitch::moveThreadsWithFabric(prepared.stitching, prepared.threadSupports, surface, out.normals.normals,
                                  prepared.fabric, prepared.nodeOffset, out.layers.blends, out.threads);
    out.threadsSeparated = stitch::separateThreads(prepared.stitching, prepared.fabric, prepared.nodeOffset, out.positions, out.threads);
    stitch::ThreadClearanceOptions co;
    co.threads = options.threads;
    out.threadClearance = stitch::clearThreads(prepared.stitching, out.threads, prepared.fabric, prepared.nodeOffset,
                                               out.positions, operationNames(prepared.sewing), co);
    record(out.timings, options, {"threads", st.seconds()});
  }
  out.restAnglesComputed = options.restAngles;
  if (options.restAngles && !prepared.restNodes.empty()) {
    Stopwatch sr;
    // §7.2: the fold's own bending, apart from the drape's. A piece at a time: pieces share
    // no node, so no edge, and their node ranges ascend, so the pieces' sorted lists joined
    // are the sorted list of all; only one piece's unfolded lift and half-edges are held at
    // once (the garment's were the skirt's peak memory).
    std::vector<std::vector<lift::RestAngle>> pieces(prepared.fabric.size());
    std::vector<std::array<int, 3>> tris;
    bool lifted = true;
    size_t total = 0;
    for (size_t pi = 0; pi < prepared.fabric.size() && lifted; ++pi) {
      const size_t o = static_cast<size_t>(prepared.nodeOffset[pi]), n = prepared.fabric[pi].positions.size();
      const lift::LiftResult flat = lift::liftNodes(surface, out.normals.normals, prepared.restNodes.data() + o, n);
      if (!(lifted = flat.status.ok())) break;
      // Only edges of triangles the seams moved can have bent: triangles with a node that
      // left its cut place (the flat ones beside them share their edges, so those count).
      auto moved = [&](int local) { return (out.positions[o + local] - flat.positions[local]).sqrnorm() > 0; };
      tris.clear();
      tris.reserve(prepared.fabric[pi].triangles.size());
      for (const auto& t : prepared.fabric[pi].triangles)
        if (moved(t[0]) || moved(t[1]) || moved(t[2])) tris.push_back(t);
      pieces[pi] = lift::ironingRestAngles(tris, out.positions.data() + o, flat.positions.data(), n);
      for (lift::RestAngle& r : pieces[pi]) r.a += static_cast<int>(o), r.b += static_cast<int>(o);
      total += pieces[pi].size();
    }
    std::vector<std::array<int, 3>>().swap(tris);
    if (lifted) {
      // Joined at their exact size: grown piece by piece, the garment's list would be
      // reallocated, and held twice, at its largest.
      out.restAngles.reserve(total);
      for (auto& piece : pieces) {
        out.restAngles.insert(out.restAngles.end(), piece.begin(), piece.end());
        std::vector<lift::RestAngle>().swap(piece);
      }
    }
    record(out.timings, options, {"rest angles", sr.seconds()});
  }
  return out;
}

}  // namespace

std::vector<std::string> liftWarnings(const LiftedFabric& lf) {
  std::vector<std::string> out;
  if (!lf.normals.status.ok()) {
    std::string w = lf.normals.status.message;
    const Vec3d& at = lf.normals.worstAt;
    if (std::isfinite(at[0])) {
      char buf[96];
      std::snprintf(buf, sizeof buf, ", worst at (%.1f, %.1f, %.1f) world mm", at[0], at[1], at[2]);
      w += buf;
    }
    if (lf.normals.stalled)
      w += "; the bounds leave no field there (every part solved last stalled): the drape turns or folds back tighter "
           "than its layers are thick (a thinner fabric, a smaller allowance or a drape with more room between its "
           "sheets would do)";
    out.push_back(w);
  }
  if (lf.layers.left > 0) {
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "layer separation: %d crossing pairs of fabric triangles left where the drape's faces turn too sharply "
                  "for the lift to keep the layers apart (%d after the lift; %zu nodes re-lifted, by %.3g mm at most)",
                  lf.layers.left, lf.layers.found, lf.layers.moved.size(), lf.layers.largestMove);
    out.push_back(buf);
  }
  if (lf.threadClearance.removedTotal > 0) {
    out.push_back("threads: " + std::to_string(lf.threadClearance.removedTotal) +
                  (lf.threadClearance.removedTotal == 1 ? " stitch repeat" : " stitch repeats") + " left out of the lifted garment, where the later folds and the lift carried their "
                  "threads into fabric or into other threads (report.json: repeats_left_out_after_lift)");
    for (const auto& w : lf.threadClearance.warnings) out.push_back(w);
  }
  if (lf.threadClearance.left > 0)
    out.push_back("threads: " + std::to_string(lf.threadClearance.left) +
                  " thread crossings still left after the last removal pass");
  return out;
}

LiftSetup prepareLift(const PreparedFabric& prepared) { return setupOn(prepared, prepared.garment); }

LiftedFabric liftFabric(const PreparedFabric& prepared, const Garment& drape, const ApplyOptions& options) {
  const LiftSetup setup = setupOn(prepared, drape);
  return liftOn(prepared, setup.surface, setup.problem, setup.seconds, options);
}

LiftedFabric liftFabric(const PreparedFabric& prepared, const Garment& drape, const LiftSetup& setup,
                        const ApplyOptions& options) {
  Stopwatch sw;
  lift::SeamedSurface surface = setup.surface;
  lift::updateSurfacePositions(surface, drape);
  return liftOn(prepared, surface, setup.problem, sw.seconds(), options);
}

namespace {

std::uint8_t byte(double c) { return static_cast<std::uint8_t>(std::lround(std::clamp(c, 0.0, 1.0) * 255.0)); }

void fabricPly(const Job& job, const PreparedFabric& pf, const LiftedFabric& lf, AtomicFileWriter& out) {
  size_t nv = 0, nf = 0;
  for (const auto& m : pf.fabric) { nv += m.positions.size(); nf += m.triangles.size(); }
  std::string h = "ply\nformat binary_little_endian 1.0\ncomment TrueSeams fabric, units mm\ncomment units mm\n";
  for (size_t pi = 0; pi < pf.garment.pieces.size(); ++pi)
    h += "comment trueseams piece " + std::to_string(pi) + " " + pf.garment.pieces[pi].name + "\n";
  h += "element vertex " + std::to_string(nv) +
       "\nproperty float x\nproperty float y\nproperty float z\nproperty float s\nproperty float t\n"
       "property int piece\nproperty float height\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n"
       "property uchar wrong_red\nproperty uchar wrong_green\nproperty uchar wrong_blue\n"
       "element face " + std::to_string(nf) + "\nproperty list uchar int vertex_indices\nend_header\n";
  // Records written in place (a frame writes ~50 MB of them: appending field by field was
  // most of its formatting time), a block at a time. Little-endian hosts only, as the
  // header says.
  constexpr size_t kVertex = 5 * 4 + 4 + 4 + 6, kFace = 1 + 3 * 4, kBlock = 1 << 16;
  out.append(h.data(), h.size());
  std::string& s = out.buffer();
  char* w = nullptr;
  char* end = nullptr;
  char* recordEnd = nullptr;  // where the record being written must end
  auto reserve = [&](size_t bytes) {  // room for one record
    if (w && w + bytes <= end) {
      recordEnd = w + bytes;
      return;
    }
    s.resize(w ? size_t(w - s.data()) : s.size());
    out.flushIfFull();
    const size_t used = s.size();
    s.resize(used + kBlock * bytes);
    w = s.data() + used;
    end = s.data() + s.size();
    recordEnd = w + bytes;
  };
  auto recordDone = [&] { TRUESEAMS_ASSERT(w == recordEnd, "a fabric.ply record does not have the size its header gives"); };
  auto write = [&w](const auto v) {
    std::memcpy(w, &v, sizeof v);
    w += sizeof v;
  };
  for (size_t pi = 0; pi < pf.fabric.size(); ++pi) {
    const FabricMesh& m = pf.fabric[pi];
    const Fabric& fab = job.plan.fabrics.at(std::clamp(pf.garment.pieces[pi].fabric, 0, int(job.plan.fabrics.size()) - 1));
    const std::uint8_t colour[6] = {byte(fab.right[0]), byte(fab.right[1]), byte(fab.right[2]),
                                    byte(fab.wrong[0]), byte(fab.wrong[1]), byte(fab.wrong[2])};
    for (size_t n = 0; n < m.positions.size(); ++n) {
      reserve(kVertex);
      const Vec3d& p = lf.positions[pf.nodeOffset[pi] + n];
      write(float(p[0])); write(float(p[1])); write(float(p[2]));
      write(float(m.positions[n][0])); write(float(m.positions[n][1]));
      write(std::int32_t(pi));
      write(float(m.height[n]));
      std::memcpy(w, colour, sizeof colour);
      w += sizeof colour;
      recordDone();
    }
  }
  for (size_t pi = 0; pi < pf.fabric.size(); ++pi)
    for (const auto& t : pf.fabric[pi].triangles) {
      reserve(kFace);
      write(std::uint8_t(3));
      for (int k = 0; k < 3; ++k) write(std::int32_t(t[k] + pf.nodeOffset[pi]));
      recordDone();
    }
  if (w) s.resize(size_t(w - s.data()));
  out.flushIfFull();
}

/// Fixed 5 decimals (10 nm on millimetres): far below any fabric feature, and a third
/// smaller than the shortest round-trip form (skirt fabric.obj 76 MB -> 52 MB).
void appendNumber(std::string& s, double v) {
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, 5);
  if (r.ec != std::errc()) r = std::to_chars(buf, buf + sizeof buf, v);  // |v| beyond 1e50: never from a garment
  s.append(buf, r.ptr);
}

void appendIndex(std::string& s, size_t i) {
  char buf[24];
  auto r = std::to_chars(buf, buf + sizeof buf, i);
  s.append(buf, r.ptr);
}

void fabricObj(const Job& job, const PreparedFabric& pf, const LiftedFabric& lf, AtomicFileWriter& out) {
  std::string& s = out.buffer();
  s += "# TrueSeams fabric: world positions and pattern coordinates (vt) in millimetres\n"
       "# This file uses millimeters as units for non-parametric coordinates.\n";
  for (size_t pi = 0; pi < pf.fabric.size(); ++pi) {
    const FabricMesh& m = pf.fabric[pi];
    const Fabric& fab = job.plan.fabrics.at(std::clamp(pf.garment.pieces[pi].fabric, 0, int(job.plan.fabrics.size()) - 1));
    for (size_t n = 0; n < m.positions.size(); ++n) {
      const Vec3d& p = lf.positions[pf.nodeOffset[pi] + n];
      s += "v ";
      for (int k = 0; k < 3; ++k) { appendNumber(s, p[k]); s += ' '; }
      for (int k = 0; k < 3; ++k) { appendNumber(s, fab.right[k]); s += k < 2 ? ' ' : '\n'; }
      out.flushIfFull();
    }
  }
  for (const auto& m : pf.fabric)
    for (const auto& q : m.positions) {
      s += "vt ";
      appendNumber(s, q[0]);
      s += ' ';
      appendNumber(s, q[1]);
      s += '\n';
      out.flushIfFull();
    }
  for (size_t pi = 0; pi < pf.fabric.size(); ++pi) {
    s += "g " + pf.garment.pieces[pi].name + "\n";
    for (const auto& t : pf.fabric[pi].triangles) {
      s += 'f';
      for (int k = 0; k < 3; ++k) {
        const size_t idx = t[k] + pf.nodeOffset[pi] + 1;
        s += ' ';
        appendIndex(s, idx);
        s += '/';
        appendIndex(s, idx);
      }
      s += '\n';
      out.flushIfFull();
    }
  }
}

/// rest_angles.txt (see writeApplyOutputs).
void restAnglesText(const LiftedFabric& lf, AtomicFileWriter& out) {
  std::string& angles = out.buffer();
  angles +=
      "# TrueSeams ironing rest angles (paper 7.2): per fabric edge folded by the seams, the dihedral angle the\n"
      "# folds put into it (folded minus unfolded on the same drape), radians, > 0 when its two faces turn towards\n"
      "# their right side. v0 v1 are vertex indices of fabric.ply from 0; edges not listed rest at their drape angle.\n"
      "# v0 v1 angle\n";
  for (const auto& ra : lf.restAngles) {
    appendIndex(angles, static_cast<size_t>(ra.a));
    angles += ' ';
    appendIndex(angles, static_cast<size_t>(ra.b));
    angles += ' ';
    appendNumber(angles, ra.angle);
    angles += '\n';
    out.flushIfFull();
  }
}

}  // namespace

Status parseOutputFiles(const std::string& list, OutputFiles& out) {
  OutputFiles f{false, false, false, false};
  size_t start = 0;
  while (start <= list.size()) {
    const size_t comma = std::min(list.find(',', start), list.size());
    const std::string word = list.substr(start, comma - start);
    if (word == "all") f = OutputFiles{};
    else if (word == "ply") f.fabricPly = true;
    else if (word == "obj") f.fabricObj = true;
    else if (word == "rest_angles") f.restAngles = true;
    else if (word == "threads") f.threads = true;
    else
      return Status::failure(ExitCode::BadInput, "output files \"" + list + "\": unknown kind \"" + word +
                                                     "\" (known: ply, obj, rest_angles, threads, all)");
    start = comma + 1;
  }
  out = f;
  return Status::success();
}

Status writeApplyOutputs(const std::string& outDir, const Job& job, const PreparedFabric& pf,
                         const LiftedFabric& lf, const std::vector<StageTiming>& extraTimings, bool threadTubes,
                         const std::string& framePath, int threads, const OutputFiles& files) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(outDir, ec);
  if (ec) return Status::failure(ExitCode::WriteFailed, formatLocated(outDir, "", "cannot create folder: " + ec.message()));

  Stopwatch sw;
  const std::vector<std::string> opNames = operationNames(pf.sewing);
  // A garment whose every repeat was left out after the lift has no polyline to write.
  bool anyThread = lf.threadClearance.kept.empty() && !pf.stitching.threads.empty();
  for (size_t t = 0; t < lf.threadClearance.kept.size() && !anyThread; ++t)
    anyThread = !stitch::keptRuns(lf.threadClearance.kept, t, lf.threads.at(t).size()).empty();
  const bool withThreads = files.threads && anyThread;
  const bool withAngles = files.restAngles && lf.restAnglesComputed;
  // Each file formatted and written by one task, a megabyte at a time: the large ones are
  // never held whole (the skirt's fabric.obj is 134 MB).
  using Format = std::function<void(AtomicFileWriter&)>;
  auto whole = [](std::function<std::string()> f) -> Format {
    return [f](AtomicFileWriter& out) {
      const std::string text = f();
      out.append(text.data(), text.size());
    };
  };
  std::vector<std::pair<std::string, Format>> jobs;
  if (files.fabricPly) jobs.push_back({"fabric.ply", [&](AtomicFileWriter& out) { fabricPly(job, pf, lf, out); }});
  if (files.fabricObj) jobs.push_back({"fabric.obj", [&](AtomicFileWriter& out) { fabricObj(job, pf, lf, out); }});
  if (withAngles) jobs.push_back({"rest_angles.txt", [&](AtomicFileWriter& out) { restAnglesText(lf, out); }});
  if (withThreads) {
    const auto& kept = lf.threadClearance.kept;
    jobs.push_back({"threads.obj", whole([&] { return stitch::threadsObj(pf.stitching, lf.threads, opNames, "threads.mtl", kept); })});
    jobs.push_back({"threads.mtl", whole([&] { return stitch::threadsMtl(pf.stitching); })});
    if (threadTubes)
      jobs.push_back({"threads_tubes.ply", whole([&] { return stitch::threadTubesPly(pf.stitching, lf.threads, 8, kept); })});
  }
  const std::string dir = fs::path(outDir).string();
  std::vector<Status> wrote(jobs.size());
  parallelFor(jobs.size(), threads, [&](size_t k) {
    AtomicFileWriter out((fs::path(dir) / jobs[k].first).string());
    jobs[k].second(out);
    wrote[k] = out.commit();
  });
  for (const Status& st : wrote)  // the first file that failed, whatever the threads
    if (!st.ok()) return st;

  nlohmann::ordered_json r;
  r["format"] = "trueseams/apply-report/1";
  r["plan"] = job.plan.path;
  r["garment"] = job.garment.source;
  if (!framePath.empty()) r["frame"] = framePath;
  r["unit"] = "mm";
  r["resolution"] = job.plan.resolution;
  r["stage"] = pf.sewing.operations.empty() ? "cut fabric lifted to 3D, not folded (heights are 0)"
                                             : pf.stitching.threads.empty() ? "seams folded (§4-5) and lifted to 3D; no threads"
                                                                            : "seams folded (§4-5), stitched (§8) and lifted to 3D";
  size_t nodes = 0, tris = 0, bandNodes = 0;
  double maxBandEdge = 0;
  nlohmann::ordered_json pieces = nlohmann::ordered_json::array();
  const bool measured = pf.fabricStats.size() == pf.fabric.size() && pf.patternAreas.size() == pf.garment.pieces.size();
  for (size_t pi = 0; pi < pf.fabric.size(); ++pi) {
    const FabricMeshStats st = measured ? pf.fabricStats[pi] : fabricMeshStats(pf.fabric[pi]);
    nodes += st.nodes;
    tris += st.triangles;
    bandNodes += st.bandNodes;
    maxBandEdge = std::max(maxBandEdge, st.maxBandEdge);
    pieces.push_back({{"name", pf.garment.pieces[pi].name},
                      {"cut_area", pf.outlines[pi].area},
                      {"pattern_area", measured ? pf.patternAreas[pi] : pf.garment.pieces[pi].patternArea()},
                      {"fabric_nodes", st.nodes},
                      {"fabric_triangles", st.triangles},
                      {"band_nodes", st.bandNodes},
                      {"max_band_edge", st.maxBandEdge},
                      {"min_angle_deg", st.minAngleDeg},
                      {"notches", pf.outlines[pi].notches.size()}});
  }
  r["counts"] = {{"pieces", pf.garment.pieces.size()},
                 {"operations", pf.resolved.operations.size()},
                 {"fabric_nodes", nodes},
                 {"fabric_triangles", tris},
                 {"band_nodes", bandNodes},
                 {"max_band_edge", maxBandEdge},
                 {"support_vertices_before", pf.refinement.verticesBefore},
                 {"support_vertices_after", pf.refinement.verticesAfter},
                 {"rest_angle_edges", lf.restAnglesComputed ? nlohmann::ordered_json(lf.restAngles.size()) : nlohmann::ordered_json()},
                 {"threads", pf.stitching.threads.size()},
                 {"thread_pairs_slid_apart", lf.threadsSeparated},
                 {"repeats_left_out_after_lift", lf.threadClearance.removedTotal},
                 {"stitch_nodes", [&] {
                    size_t n = 0;
                    for (const auto& so : pf.stitching.operations) n += so.stitchNodes;
                    return n;
                  }()}};
  r["pieces"] = pieces;
  {
    const fold::SewResult& sw = pf.sewing;
    nlohmann::ordered_json ops = nlohmann::ordered_json::array();
    for (const auto& op : sw.operations) {
      const auto& f = op.figures;
      const int sides = op.seamline.sideCount;
      nlohmann::ordered_json side = nlohmann::ordered_json::array();
      for (int s = 0; s < sides; ++s) {
        const auto& n = f.normals[s];
        side.push_back({{"captured_nodes", f.captured[s]},
                        {"moved_nodes", f.moved[s]},
                        {"moved_to_partner_piece", f.changedPiece[s]},
                        {"capture_inside", f.captureInside[s]},
                        {"capture_outside", f.captureOutside[s]},
                        {"max_plate_thickness", f.maxPlate[s]},
                        {"seamline_length", op.seamline.sides[s].length()},
                        {"seamline_segments", op.seamline.sides[s].segments()},
                        {"normals", {{"constraints", n.constraints},
                                     {"violated_by_reference", n.violatedByReference},
                                     {"worst_reference_violation_rad", n.worstReferenceViolation},
                                     {"worst_violation_rad", n.worstViolation},
                                     {"max_deviation_rad", n.maxDeviation},
                                     {"angle_factor", n.angleFactor},
                                     {"iterations", n.iterations}}}});
      }
      const auto& ro = pf.resolved.operations[op.operation];
      nlohmann::ordered_json stitching = nullptr;
      for (const auto& so : pf.stitching.operations) {
        if (so.operation != static_cast<int>(&op - sw.operations.data())) continue;
        nlohmann::ordered_json threads = nlohmann::ordered_json::array();
        for (const auto& t : pf.stitching.threads)
          if (t.operation == so.operation) {
            int punctures = 0;
            for (const auto& p : t.points) punctures += p.kind == stitch::ThreadPointKind::Puncture;
            threads.push_back({{"row", t.row}, {"thread", t.name}, {"points", t.points.size()}, {"stitch_nodes", punctures}});
          }
        stitching = {{"stitch", so.stitchType},
                     {"stitch_length", so.stitchLength},
                     {"thread_thickness", so.threadThickness},
                     {"rows", so.rows},
                     {"repeats", so.repeats},
                     {"repeats_not_sewn", so.skipped},
                     {"repeats_left_out_after_lift", lf.threadClearance.removed.empty()
                                                         ? 0
                                                         : lf.threadClearance.removed[&so - pf.stitching.operations.data()]},
                     {"repeats_across_crease", so.acrossAxis},
                     {"stitch_nodes", so.stitchNodes},
                     {"thread_points", so.threadPoints},
                     {"max_layers_pierced", so.maxLayers},
                     {"threads", threads},
                     {"warnings", so.warnings},
                     {"seconds", so.seconds}};
      }
      ops.push_back({{"name", op.name},
                     {"op", operationKindName(ro.op.kind)},
                     {"type", ro.op.seamType},
                     {"variation", op.variation ? op.variation->name : ""},
                     {"sides", side},
                     {"max_layers", f.maxLayers},
                     {"warnings", op.warnings},
                     {"rows", f.rows},
                     {"stitching", stitching},
                     {"seconds", f.seconds}});
    }
    r["operations"] = ops;
    r["sewing"] = {{"fabric_nodes_meshed", sw.nodesBefore},
                   {"fabric_nodes_after_refinement", sw.nodesAfter},
                   {"fabric_nodes_written", nodes},
                   {"refinement_rounds", sw.refinementRounds},
                   {"split_edges", sw.splitEdges}};
  }
  {
    const pattern::PatternResult& po = pf.patternOptimization;
    r["pattern_optimization"] = {{"status", po.status.ok() ? "ok" : po.status.message},
                                 {"flagged_pairs", po.flaggedPairs},
                                 {"angle_constraints", po.angleConstraints},
                                 {"free_vertices", po.freeVertices},
                                 {"length_mismatch_before", po.lengthMismatchBefore},
                                 {"length_mismatch_after", po.lengthMismatchAfter},
                                 {"angle_mismatch_before_rad", po.angleMismatchBefore},
                                 {"angle_mismatch_after_rad", po.angleMismatchAfter},
                                 {"max_deformation_mm", po.maxDeformation},
                                 {"mean_deformation_mm", po.meanDeformation},
                                 {"energy", po.energy},
                                 {"iterations", po.iterations}};
  }
  const auto& nf = lf.normals;
  r["layer_separation"] = {{"tested_triangles", lf.layers.tested},
                           {"crossing_pairs_found", lf.layers.found},
                           {"crossing_pairs_left", lf.layers.left},
                           {"nodes_relifted", lf.layers.moved.size()},
                           {"largest_move_mm", lf.layers.largestMove},
                           {"rounds", lf.layers.rounds}};
  r["normal_field"] = {{"status", nf.status.ok() ? "ok" : nf.status.message},
                       {"constraints", nf.constraints},
                       {"active_constraints", nf.activeConstraints},
                       {"violated_by_reference", nf.violatedByReference},
                       {"sheet_gaps", nf.sheetGaps},
                       {"sheet_gaps_violated_by_reference", nf.sheetGapsViolatedByReference},
                       {"worst_sheet_gap_violation_rad", nf.worstSheetGapViolation},
                       {"worst_violation_rad", nf.worstViolation},
                       {"worst_reference_violation_rad", nf.worstReferenceViolation},
                       {"unknowns", nf.unknowns},
                       {"parts", nf.parts},
                       {"iterations", nf.iterations},
                       {"stalled", nf.stalled}};
  // World mm, as the warnings give it; null where nothing is violated.
  r["normal_field"]["worst_at_mm"] = std::isfinite(nf.worstAt[0])
                                         ? nlohmann::ordered_json::array({nf.worstAt[0], nf.worstAt[1], nf.worstAt[2]})
                                         : nlohmann::ordered_json(nullptr);
  nlohmann::ordered_json timings = nlohmann::ordered_json::object();
  double total = 0;
  auto addTimings = [&](const std::vector<StageTiming>& ts) {
    for (const auto& t : ts) { timings[t.stage] = t.seconds; total += t.seconds; }
  };
  addTimings(extraTimings);
  // A frame's 2D work was done once for every frame: it is not this frame's time.
  if (framePath.empty()) addTimings(pf.timings);
  addTimings(lf.timings);
  timings["write outputs"] = sw.seconds();
  total += sw.seconds();
  timings["total"] = total;
  r["timings_s"] = timings;
  if (!framePath.empty()) {
    nlohmann::ordered_json once = nlohmann::ordered_json::object();
    for (const auto& t : pf.timings) once[t.stage] = t.seconds;
    r["prepared_timings_s"] = once;
  }
  {
    auto warnings = job.warnings;
    for (const auto& op : pf.sewing.operations) warnings.insert(warnings.end(), op.warnings.begin(), op.warnings.end());
    for (const auto& so : pf.stitching.operations) warnings.insert(warnings.end(), so.warnings.begin(), so.warnings.end());
    if (!pf.patternOptimization.status.ok()) warnings.push_back(pf.patternOptimization.status.message);
    for (const auto& w : liftWarnings(lf)) warnings.push_back(w);  // this drape's: the layers, the threads left out
    r["warnings"] = warnings;
  }

  {
    nlohmann::ordered_json names = nlohmann::ordered_json::array();
    for (const auto& jb : jobs) names.push_back(jb.first);
    names.push_back("report.json");
    r["files"] = names;
  }
  if (Status st = writeFileAtomic((fs::path(dir) / "report.json").string(), r.dump(2) + "\n"); !st.ok()) return st;
  // This run's files only: a file of ours it did not write is an earlier run's and would
  // not match this report (a frame written again with fewer files).
  for (const char* name : {"fabric.ply", "fabric.obj", "rest_angles.txt", "threads.obj", "threads.mtl", "threads_tubes.ply"}) {
    bool ours = false;
    for (const auto& jb : jobs) ours = ours || jb.first == name;
    if (!ours) fs::remove(fs::path(dir) / name, ec);
  }
  return Status::success();
}

}  // namespace trueseams
