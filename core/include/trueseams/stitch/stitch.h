#pragma once
// Stitching (§8): after an operation's fold, its threads are laid in its seamline space by
// its ISO 4915 stitch table (stitch/stitch_pattern.h). At every repeat along each needle row
// (the seam type's rows, fold/sew.h OperationFigures::rows, evaluated at the repeat's
// plates) the needle line is cast through the folded stack (stitch/folded_stack.h): every
// layer it crosses gets a stitch node, and the table's anchors (top and bottom faces,
// mid-stack interlocks, loops, raw-edge wraps) are placed on the layers around them. Every
// thread point is attached to the fabric it lies on (stitch/fabric_anchor.h), so it is a
// fabric point from then on: the later operations fold it with the fabric and the lift
// (§7) carries it to the garment, as the paper's stitching nodes "become supported by
// pattern pieces" (the neck of Fig. 1).
//
// Built after sewing from SewResult, which keeps every operation's folded coordinates of
// every node it captured, the refinement's new nodes included: the stack each operation
// saw is the final fabric's triangles at that operation's fold.
#include <limits>
#include <string>
#include <vector>

#include "trueseams/fabric/fabric_mesh.h"
#include "trueseams/fold/sew.h"
#include "trueseams/garment/fabric.h"
#include "trueseams/garment/garment.h"
#include "trueseams/plan/catalog.h"
#include "trueseams/plan/resolve.h"
#include "trueseams/stitch/fabric_anchor.h"
#include "trueseams/util/progress.h"
#include "trueseams/util/status.h"

namespace trueseams {
namespace stitch {

struct StitchOptions {
  /// mm between thread points where a thread runs along a face (so it follows the fabric
  /// through later folds); 0 = half the plan's resolution.
  double sampleSpacing = 0;
  /// Sew on past the seamline's ends, through the allowances of the edges it meets, while
  /// the needle finds fabric: seams are sewn from cut edge to cut edge, so the threads of a
  /// seam reach into the allowance a later seam folds.
  bool toCutEdges = true;
  const Catalog* catalog = nullptr;  ///< null: defaultCatalog()
  /// Stage "stitching": one unit per sewn operation (those without a stitch count too).
  ProgressCallback onProgress;
};

/// ThreadPoint::repeat of a point sewn in no repeat.
constexpr int kNoRepeat = std::numeric_limits<int>::min();

/// What a thread point is.
enum class ThreadPointKind {
  Face,       ///< on the top or bottom face of the stack (a table anchor or a sample of a run)
  Puncture,   ///< where the needle line crosses a layer: on the layer itself (a stitch node of §8)
  Interlock,  ///< mid-stack
  Loop,       ///< a free loop off a face
  Edge        ///< beyond a raw edge
};

struct ThreadPoint {
  FabricAnchor anchor;
  ThreadPointKind kind = ThreadPointKind::Face;
  /// Face: +1 top, −1 bottom; Loop and Edge: their face or level (0 middle); else 0.
  int face = 0;
  Vec3d seam{0, 0, 0};  ///< (σ, μ, h) in its operation's folded frame when it was sewn, mm
  int pierce = -1;      ///< Puncture: index of its needle puncture in StitchResult::pierces
  /// The repeat along its row it was sewn in (Pierce::repeat's numbering, < 0 before the
  /// seamline's start; the run joining it to the repeat before is its own); kNoRepeat: none.
  int repeat = kNoRepeat;
};

/// One needle puncture of one thread: a line through the stack and the layers it took.
struct Pierce {
  int thread = -1;   ///< index into StitchResult::threads
  int repeat = -1;   ///< repeat along its row
  Vec3d base{0, 0, 0}, axis{0, 0, 1};  ///< the needle line in the operation's folded frame
  int first = -1;    ///< index in the thread of the point before its stitch nodes
  int layers = 0;    ///< stitch nodes placed (layers crossed)
};

/// One polyline of thread: a thread of the table along one row, from cut edge to cut edge
/// (broken where a repeat could not be sewn).
struct Thread {
  int operation = -1;  ///< index into SewResult::operations
  int row = 0;         ///< needle row of the seam type
  std::string name;    ///< the table's thread name ("needle", "bobbin", ...)
  Color colour{{0.9, 0.9, 0.85}};
  double thickness = 0.2;  ///< diameter, mm
  /// The thinnest fabric layer its points are attached to, mm (0: none): where it crosses
  /// fabric within this of one of its stitch nodes, it is in that node's needle hole (as
  /// trueseams-validate's puncture tolerance, the fabric's thickness, has it).
  double layerThickness = 0;
  std::vector<ThreadPoint> points;
};

/// Figures of one operation, for report.json.
struct OperationStitching {
  int operation = -1;  ///< index into SewResult::operations
  int stitchType = 0;
  double stitchLength = 0, threadThickness = 0;  ///< mm
  std::vector<double> rows;  ///< μ of the needle rows at the seamline's middle, mm
  int repeats = 0;      ///< repeats sewn, all rows
  int skipped = 0;      ///< repeats the needle could not sew (no fabric under an anchor, no raw edge in reach)
  int acrossAxis = 0;   ///< repeats sewn with the needle across the seam (a pressed-open seam's crease)
  int stitchNodes = 0;  ///< layer crossings (§8 stitching nodes)
  int threadPoints = 0;
  int maxLayers = 0;    ///< most layers one puncture crossed
  double seconds = 0;
  std::vector<std::string> warnings;
};

struct StitchResult {
  std::vector<Thread> threads;
  std::vector<Pierce> pierces;
  std::vector<OperationStitching> operations;
  double seconds = 0;
  Status status;  ///< BadInput naming the operation when its stitch type is unknown
};

/// Lays the threads of every stitched operation of `sewing` (§8) on the sewn `fabric`
/// (one mesh per garment piece, as sewGarment left them). `fabrics` gives each piece's
/// thickness through `garment`. `resolution` is the plan's (mm).
StitchResult stitchGarment(const Garment& garment, const ResolvedPlan& plan, const std::vector<Fabric>& fabrics,
                           const fold::SewResult& sewing, const std::vector<FabricMesh>& fabric, double resolution,
                           const StitchOptions& options = {});

}  // namespace stitch
}  // namespace trueseams
