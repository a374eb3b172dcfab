#pragma once
// `trueseams apply`: from a loaded job (plan/load_job.h) to the seamed fabric lifted onto
// the draped garment. Stages, in order (paper §):
//   support refinement near seams (§9.3) -> allowance outlines (§3.3) -> fabric meshing
//   with supports (§3.3, §9.3) -> per operation in construction order: seamline space and
//   normals, capture, heightmap, fold, support update (§4-5; fold/sew.h) -> stitching (§8;
//   stitch/stitch.h: threads attached to the fabric, so later folds and the lift carry
//   them) -> world normal field (§7.1) -> lift (§7, Eq. 8), threads evaluated on it.
// Precompute / solve split: prepareFabric() is the 2D work, independent of the 3D drape;
// liftFabric() is the per-frame 3D work.
#include <functional>
#include <string>
#include <vector>

#include "trueseams/allowance/allowance.h"
#include "trueseams/allowance/allowance_plan.h"
#include "trueseams/fabric/fabric_mesh.h"
#include "trueseams/fold/sew.h"
#include "trueseams/lift/layer_separation.h"
#include "trueseams/lift/lift.h"
#include "trueseams/lift/normal_field.h"
#include "trueseams/lift/rest_angles.h"
#include "trueseams/lift/support_refinement.h"
#include "trueseams/lift/surface.h"
#include "trueseams/pattern/pattern_optimization.h"
#include "trueseams/plan/load_job.h"
#include "trueseams/stitch/stitch.h"
#include "trueseams/stitch/thread_clearance.h"
#include "trueseams/util/progress.h"

namespace trueseams {

/// Wall time of one stage, for report.json.
struct StageTiming {
  std::string stage;
  double seconds = 0;
};

struct ApplyOptions {
  /// Called as each stage ends (progress lines on long runs); may be empty.
  std::function<void(const StageTiming&)> onStage;
  /// Called within the long stages, on the calling thread (util/progress.h): pieces of
  /// "allowance outlines" and "fabric meshing", operations of "folding" and "stitching",
  /// outer iterations of "normal field". It replaces the callbacks of `sew`, `stitching`
  /// and `normals` when set. May be empty; the result is the same either way.
  ProgressCallback onProgress;
  /// Refine the garment's own triangles near seams before lifting (§9.3), so lifted
  /// fabric follows a smooth surface instead of the coarse draped facets.
  bool refineSupports = true;
  /// mm, target support edge length in the seam bands; 0 = 2 × the plan's resolution (the
  /// fabric mesh itself gets the plan's resolution).
  double supportEdgeLength = 0;
  /// Budget of fabric nodes, estimated from the seam bands before any work (an equilateral
  /// mesh at the plan's resolution over every band); 0 = no limit. Measured ~1.3 KiB of
  /// peak memory per node (skirt, 317 k nodes, 413 MiB), so the default 8 M keeps a job
  /// near 10 GiB; a plan that asks for more (a resolution of 0.05 mm on the GarmentCode
  /// skirt: ~72 M) is refused with BadInput instead of running the machine out of memory.
  double maxFabricNodes = 8e6;
  /// Pattern-space optimisation (§6.2, Eq. 7) after support refinement, before the cut:
  /// where a later operation's capture reaches across an earlier seam, that seam's two
  /// sides are made congruent on a working copy of the pattern (only with `fold`). The
  /// outputs keep the input pattern: PreparedFabric::garment and the fabric nodes' cut
  /// positions are given back in it once the 2D work is done.
  bool optimizePattern = true;
  pattern::PatternOptions pattern;
  AllowancePlanOptions allowance;   ///< free-edge width, capture widths
  AllowanceOptions outline;         ///< mitre limit, notch length
  FabricMeshOptions mesh;           ///< its resolution is replaced by the plan's
  /// Fold the seams (§4-5). Off: the cut fabric is lifted flat (every height 0), as a
  /// reference to compare against.
  bool fold = true;
  fold::SewOptions sew;
  /// Lay the threads of every operation's stitch type (§8; needs `fold`).
  bool stitch = true;
  stitch::StitchOptions stitching;
  /// Plates of this many layers of each side's fabric size the fine bands (the seam type's
  /// capture widths, fold/capture_widths.h).
  double bandLayers = 3;
  lift::NormalFieldOptions normals;
  /// Re-lift the layers that cross after the lift where the field leans far from the
  /// drape (lift/layer_separation.h; not in the paper). Off: Eq. 8's positions as they are.
  bool separateLayers = true;
  lift::LayerSeparationOptions layers;
  /// Compute the ironing rest angles (§7.2) when lifting. Off: LiftedFabric::restAngles
  /// stays empty (frames that do not write rest_angles.txt save ~0.5 s each on the skirt).
  bool restAngles = true;
  /// Keep every operation's folded nodes (fold::SewnOperation::captured) in the prepared
  /// fabric. Only stitching reads them, so by default they are let go after it (about 80
  /// bytes per captured node: 58 MB on the sweatshirt-scale garment); a prepared cache never
  /// holds them. On: kept, for inspecting the folding.
  bool keepCaptures = false;
  /// Keep each fabric mesh's node supports (FabricMesh::support) in the prepared fabric.
  /// They are copied into PreparedFabric::nodes (with the heights) and restNodes, and the
  /// thread supports are made from them, so by default they are let go after that (40
  /// bytes a node: 32 MB on the skirt at 1 mm, a tenth of its peak); a prepared cache holds
  /// them only if they were kept. On: kept, for meshes to be sewn again (fold::sewGarment
  /// reads them) and for reading NodeSupport::outside and ::mirrored, which are only there.
  bool keepFabricSupport = false;
  /// Threads for the work that is independent per piece (allowance outlines, fabric
  /// meshing, node supports), for the normal field's separate parts (it overrides
  /// `normals.threads`) and for formatting the output files: 0 = every core, 1 = one.
  /// The output does not depend on it.
  int threads = 0;
};


/// The 2D work of a job: reusable across animation frames of the same garment.
struct PreparedFabric {
  Garment garment;                    ///< the job's garment after support refinement
  ResolvedPlan resolved;              ///< the job's operations on the refined garment
  /// One per garment piece, cut on the working pattern of the pattern optimisation (the
  /// input pattern where it moved nothing).
  std::vector<AllowanceOutline> outlines;
  /// One per garment piece; their `support` is empty unless ApplyOptions::keepFabricSupport
  /// (the supports are in `nodes`).
  std::vector<FabricMesh> fabric;
  std::vector<lift::FabricNodeSupport> nodes;  ///< every fabric node, piece after piece
  /// The same nodes where they were cut, unfolded (height 0): the reference of the
  /// ironing rest angles (§7.2).
  std::vector<lift::FabricNodeSupport> restNodes;
  std::vector<int> nodeOffset;             ///< index of each piece's first node in `nodes`
  lift::SupportRefinementResult refinement;
  /// §6.2's figures (its working pattern itself is not kept: `pattern` is empty).
  pattern::PatternResult patternOptimization;
  fold::SewResult sewing;                  ///< the construction (§4-5): operations, figures
  stitch::StitchResult stitching;          ///< the threads (§8), attached to `fabric`
  /// Per thread, per point: its support and height as a fabric node (piece -1: lifted by
  /// its anchor instead; stitch/thread_lift.h).
  std::vector<std::vector<lift::FabricNodeSupport>> threadSupports;
  /// report.json's per-piece figures, one per piece, made once by prepareFabric (and on
  /// loading a cache) so that each frame's report does not measure the 2D meshes again;
  /// writeApplyOutputs measures them itself when these do not match `fabric`.
  std::vector<FabricMeshStats> fabricStats;
  std::vector<double> patternAreas;        ///< mm², per piece of `garment`
  std::vector<StageTiming> timings;
  Status status;  ///< on failure the message names the plan and the operation or piece
};

/// Fills prepared.fabricStats and prepared.patternAreas from its meshes and garment.
void measurePrepared(PreparedFabric& prepared);

/// Fabric nodes the seam bands of `plan` will get at `resolution`: Σ band length ×
/// (captureInside + captureOutside) × 2 / (√3 r²) (fabric_mesh.h referenceNodeCount),
/// not counting the graded and coarse regions. For the budget check.
double estimateBandNodes(const AllowancePlan& plan, double resolution);

/// Runs the 2D stages on a copy of job.garment. `job` is not modified. Refuses (BadInput,
/// naming the plan's /resolution) a job whose estimated node count exceeds
/// options.maxFabricNodes.
PreparedFabric prepareFabric(const Job& job, const ApplyOptions& options = {});

struct LiftedFabric {
  std::vector<Vec3d> positions;          ///< per node of PreparedFabric::nodes, world mm
  /// Ironing rest angles (§7.2) of the fabric edges the seams fold, node indices as in
  /// `positions`.
  std::vector<lift::RestAngle> restAngles;
  bool restAnglesComputed = false;       ///< false when ApplyOptions::restAngles was off
  lift::NormalFieldResult normals;       ///< the optimised field and its diagnostics
  /// World polyline of every thread of PreparedFabric::stitching, mm.
  std::vector<std::vector<Vec3d>> threads;
  /// Thread segment pairs later folds had pressed closer than a thread thickness, slid
  /// apart on the lifted garment (stitch/thread_output.h separateThreads).
  int threadsSeparated = 0;
  /// The stitch repeats left out of the output where, after that, their threads still
  /// crossed fabric or each other (stitch/thread_clearance.h); its `kept` masks `threads`
  /// for every writer.
  stitch::ThreadClearance threadClearance;
  /// Crossing layers pushed apart after the lift (lift/layer_separation.h).
  lift::LayerSeparationResult layers;
  std::vector<StageTiming> timings;
  Status status;
};

/// What the 3D work needs of the prepared fabric whatever the drape: the seamed surface's
/// connectivity and Eq. 9's unknowns and constrained edges (lift/normal_field.h
/// prepareNormalField: they depend on which triangles carry lifted nodes, not on where the
/// triangles are). Built once for all the frames of an animation (pipeline/frames.h).
struct LiftSetup {
  lift::SeamedSurface surface;       ///< world positions of prepared.garment
  lift::NormalFieldProblem problem;
  double seconds = 0;
};

/// The drape-independent part of liftFabric, for `prepared` (from prepareFabric).
LiftSetup prepareLift(const PreparedFabric& prepared);

/// The 3D work: normal field on the seamed surface (restricted to triangles that carry
/// nodes with h != 0) and the lift of every node.
LiftedFabric liftFabric(const PreparedFabric& prepared, const ApplyOptions& options = {});

/// The same on another drape of prepared.garment (an animation frame, pipeline/frames.h):
/// `drape` has its pieces, connectivity, pattern and world ids, other world positions.
LiftedFabric liftFabric(const PreparedFabric& prepared, const Garment& drape, const ApplyOptions& options = {});

/// The same with the setup done once (prepareLift(prepared)): gives what the overload above
/// gives, without rebuilding the surface and the problem. `setup` is not modified.
LiftedFabric liftFabric(const PreparedFabric& prepared, const Garment& drape, const LiftSetup& setup,
                        const ApplyOptions& options = {});

/// What a user should hear of a lift that succeeded, one line each, without the
/// "warning: " prefix: a normal field that did not converge, crossing layers the layer
/// separation could not re-lift apart.
std::vector<std::string> liftWarnings(const LiftedFabric& lifted);

/// Which files writeApplyOutputs writes besides report.json (always written). An
/// animation's frames often need only the moved fabric and its threads: the text OBJ is
/// nearly three times the binary PLY (skirt: 134 MB against 48 MB) and most of a frame's
/// writing time.
struct OutputFiles {
  bool fabricPly = true;   ///< fabric.ply
  bool fabricObj = true;   ///< fabric.obj
  bool restAngles = true;  ///< rest_angles.txt (needs LiftedFabric::restAnglesComputed)
  bool threads = true;     ///< threads.obj, threads.mtl (and threads_tubes.ply) when there are threads
};

/// Reads a comma-separated list of file kinds ("ply", "obj", "rest_angles", "threads"; "all"
/// for every one) into `out`; BadInput naming the unknown word otherwise (`out` untouched).
Status parseOutputFiles(const std::string& list, OutputFiles& out);

/// Writes OUTDIR/rest_angles.txt too: the ironing rest angle (§7.2) of every fabric edge
/// the seams fold ("v0 v1 angle", vertex indices of fabric.ply from 0, radians, > 0 when the
/// faces turn towards their right side; edges not listed rest flat, at their drape angle).
/// Writes OUTDIR/fabric.ply (binary: x y z, s t pattern, int piece, float height,
/// uchar red green blue = right side, wrong_red wrong_green wrong_blue = wrong side),
/// OUTDIR/fabric.obj (one group per piece, `vt` = fabric pattern coordinates in mm, vertex
/// colours = right side) and OUTDIR/report.json (counts, stage timings, normal field
/// diagnostics, threads per operation). With threads: OUTDIR/threads.obj + threads.mtl
/// (stitch/thread_output.h) and, when `threadTubes`, OUTDIR/threads_tubes.ply. Each file
/// is written atomically; creates OUTDIR. `framePath`, when given, is the animation frame
/// `lf` was lifted on (pipeline/frames.h), recorded in report.json as "frame". `threads` as
/// ApplyOptions::threads, for formatting the files (same bytes on any count). `files` picks
/// the files; report.json lists those written under "files".
Status writeApplyOutputs(const std::string& outDir, const Job& job, const PreparedFabric& prepared,
                         const LiftedFabric& lifted, const std::vector<StageTiming>& extraTimings = {},
                         bool threadTubes = false, const std::string& framePath = "", int threads = 0,
                         const OutputFiles& files = {});

}  // namespace trueseams
