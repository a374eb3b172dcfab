#pragma once
// World-space support refinement near seams (§9.3): the paper subdivides the input's
// pattern and draped meshes "in the vicinity of seams to have 1mm edge lengths" so that
// the lifted fabric follows a smooth surface instead of the coarse draped facets.
//
// What this does, and why it is not plain Loop subdivision:
// - Adaptive: only edges within a pattern-space distance of given boundary ranges are
//   refined, until they are no longer than a target length (in pattern and world space).
//   Outside the band the allowed length grows linearly with the distance (`grading`), so
//   the mesh grades back to the input's resolution instead of leaving needle fans.
// - Refinement is by edge bisection, longest edges first, each split cutting both faces
//   of the edge (conforming within a piece). A seam edge (an edge whose two world ids
//   are the edge of another piece, or of the same piece elsewhere) is split on every
//   piece at once with one shared new world id, so seams stay conforming.
// - Pattern space is split linearly (the midpoint), so every piece stays exactly its flat
//   pattern: same outline, same area.
// - World space: old vertices never move (the draped input is the simulator's answer and
//   h = 0 nodes must stay on it), and a new vertex is the edge midpoint displaced along
//   the normal onto the cubic edge curve that the end points' vertex normals define (the
//   edge curve of PN triangles, Vlachos et al. 2001), with normals taken on the merged
//   surface so that both sides of a seam agree: the input's vertex normals, and at a new
//   vertex the PN quadratic normal of the edge it split (not one of the refined facets,
//   which would feed each round's bulges into the next). This is an interpolating scheme, not
//   Loop's: measured on a 10 mm-faceted cylinder of radius 40 mm, Loop's edge stencil
//   alone (3/8, 3/8, 1/8, 1/8, without its vertex rule) leaves the new vertices on the
//   chords (radial error 0.32 mm, like the linear midpoint's 0.31 mm) because Loop is an
//   approximating scheme whose vertex rule pulls the old vertices inwards; applying that
//   vertex rule would move the input's own vertices and leave a step at the band's edge.
//   Only the normal part of the displacement is kept, so each input triangle's 3D/2D
//   stretch is kept in the tangent directions, which the lift relies on.
#include <array>
#include <vector>

#include "trueseams/garment/garment.h"
#include "trueseams/util/status.h"

namespace trueseams {
namespace lift {

/// A band to refine: every edge that comes within `distance` (pattern space, mm) of the
/// polyline of `range`.
struct RefinementBand {
  BoundaryRange range;
  double distance = 5.0;  ///< mm, >= 0 (e.g. the seam type's capture width μmax)
};

struct SupportRefinementOptions {
  double targetEdgeLength = 1.0;  ///< mm, > 0; bound on pattern and world edge length in bands
  /// Outside a band, the allowed edge length is target + grading·(distance beyond the
  /// band); 0 refines only what touches the band. Dimensionless, >= 0.
  double grading = 0.5;
  bool smooth = true;   ///< false: new world vertices at the linear edge midpoint
  int maxRounds = 60;   ///< each round splits every edge too long at its start
};

/// The splits a refinement made, in the order it made them, so that another drape of the
/// same garment (an animation frame) can be refined alike without deciding again.
struct RefinementRecord {
  /// One edge split: vertex indices of the edge's halfedge 0 at the time of the split.
  struct Split {
    int piece = -1;
    int from = -1, to = -1;
  };
  /// rounds[r][k]: the k-th new vertex of round r, as the splits of every piece's copy of
  /// its edge (one for an inner edge, two or more for a seam edge), in the order applied.
  std::vector<std::vector<std::vector<Split>>> rounds;
};

struct SupportRefinementResult {
  RefinementRecord record;  ///< what was split, for replayRefinement
  Status status;  ///< NotConverged if edges are still too long after maxRounds
  /// The input bands' ranges in the refined pieces (boundary loops are recomputed and
  /// ranges now have more segments), same order as the input bands.
  std::vector<BoundaryRange> refinedBands;
  int rounds = 0;
  int splits = 0;          ///< edge splits, counting each piece's copy of a seam edge
  int verticesBefore = 0, verticesAfter = 0;    ///< over all pieces
  int trianglesBefore = 0, trianglesAfter = 0;  ///< over all pieces
  double maxBandEdgeLength = 0;  ///< after refinement, max pattern/world length in bands, mm
  double minAngleDegrees = 0;    ///< smallest pattern-space angle of a refined triangle
  double seconds = 0;
};

/// Refines `garment` in place around `bands` (see above); then recomputes boundary loops
/// and detected seams (detectSeams; garment.warnings are kept as they were). Existing
/// vertices keep their indices and positions; new vertices are appended, with fresh world
/// ids (shared by the copies of a seam edge's midpoint) and source index -1. A split face
/// keeps its index but shrinks, so fabric supports must be located after refinement.
/// On failure the garment is left untouched: BadInput for a band naming no range or bad
/// options, NotConverged when edges are still too long after maxRounds.
/// Precondition: world ids are set on every vertex; meshes are garbage collected.
SupportRefinementResult refineSupports(Garment& garment, const std::vector<RefinementBand>& bands,
                                       const SupportRefinementOptions& options = {});

/// World positions of every vertex of the refined garment, after the recorded splits are
/// made again on `unrefined` (the garment refineSupports was given, with its vertices at
/// another drape's positions): old vertices keep their positions and every new one is
/// placed on the edge curve of that drape, by the same arithmetic as refineSupports, so
/// the garment refineSupports was given yields its own refined positions bit for bit.
/// positions[p][v] is vertex v of piece p of the refined garment.
struct ReplayedRefinement {
  std::vector<std::vector<Vec3d>> positions;
  Status status;  ///< BadInput when a recorded edge is missing: not the garment refined
};

/// Replays `record` on a copy of `unrefined` (which is not modified). Only
/// options.smooth is read. Precondition: `unrefined` has the connectivity, pattern and
/// world ids of the garment the record was made on.
ReplayedRefinement replayRefinement(const Garment& unrefined, const RefinementRecord& record,
                                    const SupportRefinementOptions& options = {});

/// A record's splits as plain data, for replaying it on many drapes (animation frames):
/// the unrefined faces and world ids the edge curves' normals start from, and per round
/// each new vertex's edge. The connectivity a replay builds is the same on every drape;
/// only its positions differ, so a drape's replay is a few passes over arrays instead of
/// a garment copied and split again.
struct RefinementReplay {
  /// The unrefined garment's faces (per piece, in mesh order, face-vertex order) and world
  /// ids (per piece, per vertex): the normals the edge curves start from.
  std::vector<std::vector<std::array<int, 3>>> faces;
  std::vector<std::vector<int>> worldIds;
  struct Round {
    struct Group {
      int piece = -1, a = -1, b = -1;  ///< the edge the new vertex's position is taken from
      std::vector<int> pieces;         ///< each piece's copy of the new vertex, appended in this order
    };
    std::vector<Group> groups;
  };
  std::vector<Round> rounds;
  std::vector<int> unrefinedVertices;  ///< per piece: vertex count before the first round
  Status status;  ///< BadInput when a recorded edge is missing: not the garment refined
};

/// Replays `record` once on a copy of `unrefined` (not modified) and keeps what replaying
/// it on another drape needs. Precondition as replayRefinement.
RefinementReplay prepareReplay(const Garment& unrefined, const RefinementRecord& record);

/// The refined positions on `drape` (the unrefined garment's pieces and connectivity with
/// other world positions), bit for bit what replayRefinement(drape, record, options)
/// gives. BadInput when `drape` has other vertex counts than the garment `replay` was
/// prepared on. Only options.smooth is read.
ReplayedRefinement replayOn(const RefinementReplay& replay, const Garment& drape, const SupportRefinementOptions& options = {});

}  // namespace lift
}  // namespace trueseams
