#pragma once
// Animation frames (§3.3 "the 2D work is reused"): a simulator writes the same garment
// at every frame of an animation, only its vertices moved. The pattern-space work of a
// job (cut, fabric mesh, folds, stitches: prepareFabric) is done once, on the plan's own
// drape; each frame gets what depends on the drape: its seams resampled as loadJob does,
// the support refinement's splits made again on it (lift/support_refinement.h
// replayRefinement), the normal field and the lift.
//
// What a frame does not redo: the decisions prepareFabric took from the plan's drape,
// namely which garment edges the support refinement splits (it compares world lengths)
// and the direction shared at a shallow chunk junction (fold/sew.h). A frame is lifted
// with the plan's decisions, so a frame equal to the plan's drape gives `apply`'s output
// byte for byte, and a frame whose lengths are the plan's (a rigid motion) gives the
// output `apply` gives on it.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "trueseams/pipeline/apply.h"

namespace trueseams {

/// One frame: another drape of the plan's garment.
struct FrameDrape {
  std::string path;
  std::vector<Vec3d> positions;  ///< one per vertex of the garment file, in that file's unit
};

/// What a frame must match: the garment file's vertex count and triangles.
struct FrameReference {
  std::string garmentPath;
  size_t vertices = 0;
  std::vector<std::array<int, 3>> triangles;  ///< 0-based file vertex indices
  /// The garment file's unit (Garment::sourceUnit; empty: not known, taken as mm): a
  /// frame's position must be finite in millimetres too (1e308 cm is not).
  std::optional<Unit> unit;
  /// The diagonal of the bounding box of the vertices the triangles use, in the file's
  /// unit (0: not checked). A frame's must lie within a factor of kFrameSizeFactor of it.
  double extent = 0;
};

/// How much larger or smaller across than the garment file a frame may be. A drape moves
/// and stretches a garment little (a flat-packed pattern draped on a body halves it); a
/// frame written in another unit (x10, x100, x1000) or a simulation that blew up is far
/// beyond, and would cost minutes to lift into nonsense (a skirt frame in m instead of cm:
/// over ten minutes).
constexpr double kFrameSizeFactor = 4;

/// Reads the vertex count and triangles of the garment file (OBJ or PLY) a plan names.
Status readFrameReference(const std::string& garmentPath, FrameReference& out);

/// The same for the garment of `job` (job.plan.meshPath), in its unit (Garment::sourceUnit).
Status readFrameReference(const Job& job, FrameReference& out);

/// Reads a frame (OBJ `v` lines or PLY vertex x y z) and checks it against `reference`:
/// the same number of vertices, every one finite in millimetres, the same triangles over
/// the same vertex indices when the frame has faces (a file of `v` lines alone is
/// accepted), and the garment's size across within kFrameSizeFactor. Anything else is
/// BadInput "frame: what differs"; `out` is untouched on failure.
Status readFrame(const std::string& path, const FrameReference& reference, FrameDrape& out);

/// The checks of readFrame on a frame already in memory (a MeshLab layer): its vertex
/// count, positions and size, and its triangles when `triangles` is not empty. BadInput
/// naming frame.path.
Status checkFrame(const FrameDrape& frame, const std::vector<std::array<int, 3>>& triangles, const FrameReference& reference);

/// A frame's own drape and its lift.
struct LiftedFrame {
  Garment drape;         ///< prepared.garment with the frame's world positions
  LiftedFabric lifted;   ///< as liftFabric gives it, on `drape`
  double loadSeconds = 0;    ///< reading the garment again with the frame's drape, resampling
  double refineSeconds = 0;  ///< the support refinement replayed on the frame's drape
  Status status;         ///< names the frame on failure
};

/// Lifts `prepared` (from prepareFabric(job, options)) onto `frame`. Reloads the plan with
/// the frame's positions (JobLoadOptions::drapedPositions) so its seams resample as a full
/// run's would, checks that the resampled garment is job.garment with other positions
/// (else BadInput naming the frame and the piece), replays the support refinement and
/// lifts. `job` and `prepared` are not modified.
LiftedFrame liftFrame(const Job& job, const PreparedFabric& prepared, const FrameDrape& frame,
                      const ApplyOptions& options = {});

/// What every frame of a job shares beyond the 2D work: the lift's drape-independent setup
/// (prepareLift, pipeline/apply.h) and the support refinement as a replay over arrays
/// (lift/support_refinement.h prepareReplay).
struct FrameSetup {
  LiftSetup lift;
  lift::RefinementReplay replay;  ///< empty when the job refines no supports
  Status status;                  ///< BadInput when prepared is not job's 2D work
};

/// Builds the FrameSetup of `prepared` (from prepareFabric(job, options)).
FrameSetup prepareFrames(const Job& job, const PreparedFabric& prepared, const ApplyOptions& options = {});

/// The same as liftFrame above with the setup done once for every frame: the same result,
/// ~0.7 s less per frame on the skirt. Frames may be lifted concurrently: nothing shared
/// is modified.
LiftedFrame liftFrame(const Job& job, const PreparedFabric& prepared, const FrameSetup& setup, const FrameDrape& frame,
                      const ApplyOptions& options = {});

}  // namespace trueseams
