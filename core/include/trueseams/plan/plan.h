#pragma once
// The construction plan (format "trueseams/1", documented in docs/plan-format.md): which
// garment, which fabrics, and the ordered sewing operations (§3.2, §3.3: seam type and
// variation, stitch type, allowance, construction order). This header is the parsed,
// unit-converted plan; plan/resolve.h ties its chunk references to a loaded garment.
#include <array>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "trueseams/garment/fabric.h"
#include "trueseams/garment/mesh.h"
#include "trueseams/io/garment_layout.h"
#include "trueseams/util/units.h"

namespace trueseams {

/// How a plan addresses one chunk of a seam side (§3.1).
struct ChunkRef {
  enum class Kind {
    Points,   ///< `piece` + boundary run from the vertex nearest `from` to the one nearest `to`
    Loop,     ///< `piece` + a whole boundary loop (`loop`, default the outer one)
    Between,  ///< the `index`-th detected shared boundary of `piece` with `other`, on `piece`
    Stitch,   ///< side `side` (0 or 1) of GarmentCode stitch `stitch`
    PanelEdge ///< edge `edge` of GarmentCode panel `piece` (a panel name), as the pattern JSON lists it
  };
  Kind kind = Kind::Points;
  std::string piece;     ///< Points, Loop, Between: the piece the chunk lies on; PanelEdge: the panel
  Vec2d from{0, 0};      ///< Points: pattern-space point, mm, snapped to the boundary
  Vec2d to{0, 0};        ///< Points: pattern-space point, mm; same vertex as `from` = whole loop
  int loop = -1;         ///< Points, Loop: boundary loop index, -1 = any (Points) / outer (Loop)
  std::string other;     ///< Between: the piece sewn to `piece`
  int index = 0;         ///< Between: which shared boundary, in detection order
  int stitch = -1;       ///< Stitch: index into the GarmentCode pattern's stitches
  int side = 0;          ///< Stitch: which of the stitch's two {panel, edge} entries
  int edge = -1;         ///< PanelEdge: index into the panel's "edges" in the pattern JSON
  std::string jsonPath;  ///< where in the plan file (for messages)
};

enum class OperationKind {
  Seam,        ///< two sides sewn together (ISO classes 1-4)
  EdgeFinish,  ///< one side finished: hems and other edge finishes (class 6)
  PieceFold    ///< a piece folded along a line (paper Fig. 15); cut-on-fold is the common case
};

/// "seam", "hem" or "fold": the plan's `op` word for `kind`.
const char* operationKindName(OperationKind kind);

struct Operation {
  OperationKind kind = OperationKind::Seam;
  std::string name;        ///< optional label; defaults to "<op> <index>"
  std::string seamType;    ///< canonical ISO 4916 code from the catalogue, e.g. "1.01.01"
  std::string variation;   ///< one of the type's variations (default: its first)
  int stitchType = 301;    ///< ISO 4915 code; 0 for folds
  double stitchLength = 2.5;  ///< mm
  /// Thread thickness (diameter), mm; 0 = the stitch type's default (plan key `thread_thickness`).
  double threadThickness = 0;
  /// One colour for every thread of the operation (`thread_colour`); unset: each thread's
  /// colour from the stitch table.
  std::optional<Color> threadColour;
  std::array<double, 2> allowance{10.0, 10.0};  ///< mm, per side (side B unused for one-sided ops)
  std::vector<std::vector<ChunkRef>> sides;     ///< 2 for seams, 1 for edge finishes, 0 for folds
  // Piece folds:
  std::string foldPiece;    ///< the folded piece
  Vec2d foldFrom{0, 0};     ///< fold line, pattern space, mm
  Vec2d foldTo{0, 0};
  bool cutOnFold = false;   ///< the piece is half a cut piece mirrored across the fold line
  std::string jsonPath;     ///< "/operations/3" (for messages)
};

struct Plan {
  std::string path;        ///< the plan file
  std::string meshPath;    ///< garment mesh, resolved against the plan's folder
  std::optional<Unit> meshUnit;  ///< unit of the mesh file, if the plan says
  io::GarmentLayout layout = io::GarmentLayout::Auto;
  double weldTolerance = 0;      ///< mm; 0 = automatic
  std::string patternPath;       ///< optional GarmentCode pattern JSON, resolved; empty if none
  Unit unit = Unit::Millimetre;  ///< the unit lengths were written in (all stored values are mm)
  double resolution = 1.0;       ///< mm, target edge length near seams (§9.3)
  std::vector<Fabric> fabrics;   ///< at least one
  std::map<std::string, int> pieceFabric;  ///< piece name -> index into fabrics (others: 0)
  std::optional<Operation> defaultSeam;    ///< applied to every detected seam not listed
  std::vector<Operation> operations;       ///< in construction order
};

}  // namespace trueseams
