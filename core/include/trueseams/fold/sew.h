#pragma once
// The construction, operation after operation (§3.3 "Pipeline", §4, §5, Fig. 6): for each
// operation of the plan, in order,
//   seamline space (§4.1) and its normals (§4.2) -> capture (§4.3, §4.4) -> heightmap
//   (§5.2) -> fold by the seam type's profile (§5.1, Eq. 6) -> support update (§5.3),
// each acting on the fabric nodes as the operations before left them. Then the fabric is
// refined where a fold turns too fast between neighbouring nodes (a 180° turn must read as
// a round edge), and the new nodes go through the same operations, with the heightmaps
// those operations froze (a node's fate is a function of where it was cut).
//
// All of it is 2D work on the pattern: it does not depend on the draped 3D garment, and
// is kept (SewnOperation) so that nodes can be replayed and frames re-lifted.
#include <array>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "trueseams/fabric/fabric_mesh.h"
#include "trueseams/fold/heightmap.h"
#include "trueseams/fold/profile.h"
#include "trueseams/garment/fabric.h"
#include "trueseams/garment/garment.h"
#include "trueseams/plan/catalog.h"
#include "trueseams/plan/resolve.h"
#include "trueseams/seamline/seamline.h"
#include "trueseams/seamline/seamline_locator.h"
#include "trueseams/seamline/seamline_normals.h"
#include "trueseams/util/progress.h"
#include "trueseams/util/status.h"

namespace trueseams {
namespace fold {

/// Where a fabric node is during construction: on which garment piece, at which point of
/// that piece's pattern space, at which height along the surface normal (§3.3, §5.3).
struct NodeState {
  int piece = -1;
  Vec2d position{0, 0};  ///< mm, pattern space of `piece` (outside it for allowance nodes)
  double h = 0;          ///< mm, > 0 towards the garment's outside
};

/// A node an operation captured (§4.3): its side, its seamline coordinates and height
/// before the fold, and the profile's heading at its u (radians; for refinement).
struct CapturedNode {
  int node = -1;  ///< global node id (see SewResult)
  int side = 0;
  seamline::SeamlineCoordinates at;
  double h = 0;
  double heading = 0;
  double turning = 0;  ///< total turning of the profile from its start to the node's u, radians
  Vec2d folded{0, 0};  ///< (u', h') after Eq. 6, in the side's frame, mm
  bool moved = false;
};

struct SewOptions {
  /// Read Eq. 6 at the distance from the seamline where N(α) runs askew along an earlier
  /// seam (fold/sew.cpp skewFactor); false: at u, as the paper writes it.
  bool skewedFold = true;
  /// Heightmap sampling and smoothing (§5.2); spacing 0 = the plan's resolution.
  HeightmapOptions heightmap{0.0, 0.3};
  /// Clearance c between layers, as a fraction of the operation's thinnest fabric.
  double clearanceFraction = 0.1;
  seamline::NormalOptions normals;
  /// Refinement: a fabric edge across which the same operation's profile turns by more
  /// than this in all (radians) is split. π/4: a 180° turn gets at least four edges.
  double maxTurn = M_PI / 4;
  int refinementRounds = 8;  ///< at most this many rounds of splits (each halves the turn)
  /// mm past the open ends of a seam or hem side that its capture continues (the crease
  /// runs on through neighbouring allowances); < 0: twice the plan's largest allowance + 2
  /// resolutions.
  double extension = -1;
  /// §6.1 shared normals where one chunk of a multi-chunk side hands over to the next (and
  /// where a cyclic side closes): along the earlier seam where it meets the chunks closer
  /// to square, one world direction where they run on at a shallow angle (sew.cpp says
  /// why). false: every chunk end on an earlier seam is only pinned along it.
  bool shareTransitionNormals = true;
  /// The threads a stitching after the sewing lays (§8) take room in later operations'
  /// heightmaps: a thread diameter on both faces of a stitched stack along its needle rows
  /// (fold/sew.cpp markThreadRoom). false: fabric only (the sewing without stitching).
  bool threadsTakeRoom = false;
  const Catalog* catalog = nullptr;  ///< null: defaultCatalog()
  /// Threads for the work per node within an operation (capture, §4.3) and per mesh in the
  /// refinement's search for edges to split: 0 = every core, 1 = one. Operations still
  /// run one after another, in plan order; the result does not depend on it.
  int threads = 1;
  /// Stage "folding": one unit per operation sewn, one for the refinement after them.
  ProgressCallback onProgress;
};

/// What one operation did, for report.json.
struct OperationFigures {
  std::array<int, 2> captured{{0, 0}};       ///< nodes captured per side
  std::array<int, 2> moved{{0, 0}};          ///< of those, moved by the fold
  std::array<int, 2> changedPiece{{0, 0}};   ///< moved onto the other side's piece (§5.3)
  std::array<double, 2> captureInside{{0, 0}}, captureOutside{{0, 0}};  ///< mm, as used
  std::array<double, 2> maxPlate{{0, 0}};    ///< largest heightmap thickness per side, mm
  std::array<seamline::NormalResult, 2> normals;  ///< §4.2 optimiser figures per side
  int maxLayers = 0;     ///< most fabric layers stacked at one point of the folded seam (measured)
  std::vector<double> rows;  ///< needle rows μ at the thickest plates, mm (§8, for stitching)
  double seconds = 0;
};

/// One operation as it was carried out: everything needed to replay a node through it.
struct SewnOperation {
  int operation = -1;  ///< index into ResolvedPlan::operations
  std::string name;
  std::shared_ptr<const SeamProfile> profile;
  const ProfileVariation* variation = nullptr;  ///< points into *profile
  seamline::Seamline seamline;
  std::array<std::shared_ptr<const seamline::SeamlineLocator>, 2> locators;
  std::array<Heightmap, 2> heightmaps;
  std::array<bool, 2> capturesAllOutside{{false, false}};  ///< the side takes the piece beyond its seamline
  ProfileInputs base;  ///< widths, spans, clearance, thickness; plates come from the heightmaps
  std::vector<CapturedNode> captured;
  OperationFigures figures;
  std::vector<std::string> warnings;  ///< one line each (e.g. a variation changed for a dart)
};

struct SewResult {
  std::vector<SewnOperation> operations;
  /// Global node id (CapturedNode::node) -> fabric mesh (= piece) and node index in it.
  std::vector<int> nodeMesh, nodeLocal;
  /// (global node id, support as meshed) of every meshed node (id < nodesBefore) whose
  /// support the sewing replaced, ids ascending: with the meshes' supports of the others,
  /// each meshed node's cut support, without a copy of them all held through the sewing.
  /// (prepareFabric empties it once its rest supports are made.)
  std::vector<std::pair<int, NodeSupport>> replacedSupports;
  int nodesBefore = 0;       ///< fabric nodes from meshing
  int nodesAfter = 0;        ///< after refinement; each node supported exactly once
  int refinementRounds = 0;  ///< rounds that split something
  int splitEdges = 0;
  double seconds = 0;
  Status status;  ///< on failure: the operation's JSON path, side and place along it
};

/// Sews `garment` by `plan` (construction order) on `fabric`, one mesh per garment piece as
/// meshed (fabric/fabric_mesh.h, with supports), each piece's nodes of the thickness of
/// `fabrics[piece.fabric]`. On success every mesh gets its refined triangles and nodes, and
/// each node its final support (possibly on another piece) and height; on failure the
/// meshes are left untouched. `resolution` is the plan's (mm). Preconditions: one mesh per
/// piece with supports; the plan resolved on this garment.
SewResult sewGarment(const Garment& garment, const ResolvedPlan& plan, const std::vector<Fabric>& fabrics,
                     double resolution, std::vector<FabricMesh>& fabric, const SewOptions& options = {});

}  // namespace fold
}  // namespace trueseams
