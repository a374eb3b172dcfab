#pragma once
// Stitch types as declarative tables (paper §8; DESIGN.md §6): per repeat of an ISO 4915
// stitch type, each thread's path as a sequence of anchors in the needle frame of a stitch
// row. Loaded with the seam tables (plan/catalog.h) from core/stitch_types/*.json and the
// users' $TRUESEAMS_STITCH_TYPES; the format is docs/stitch-types.md.
//
// The needle frame at a repeat: `along` runs with the seam (σ, mm), `across` across it in
// the fabric plane (μ, mm; for a type that wraps a raw edge, > 0 points to that edge), and
// heights go along the needle axis, > 0 towards the stack's top. Heights are never written
// in the table: they come from the folded stack the needle crosses (§8, ray casting), so
// one table fits every seam type and every number of layers.
#include <string>
#include <vector>

#include "trueseams/garment/fabric.h"
#include "trueseams/util/expression.h"

namespace trueseams {
namespace stitch {

/// Where an anchor of a thread path lies, relative to the stack of layers the needle
/// crosses at its (along, across) column.
enum class AnchorKind {
  Top,        ///< on the top face of the stack: the top layer's surface + the thread radius + lift
  Bottom,     ///< on the bottom face, likewise
  Pierce,     ///< a needle puncture: one stitch node on every layer between the previous and the next anchor
  Interlock,  ///< mid-stack, between the two middle layers (+ lift towards the top)
  Loop,       ///< a free loop off the top or bottom face: `lift` beyond the face's thread position
  Edge        ///< beyond the raw edge the type wraps: `beyond` past it, at the block's top, bottom or middle
};

/// The face of a Loop anchor, the level of an Edge anchor.
enum class AnchorLevel { Top, Bottom, Middle };

/// One anchor. Expressions are in mm and may read the type's variables (StitchPattern).
struct StitchAnchor {
  AnchorKind kind = AnchorKind::Top;
  Expression along;   ///< offset along the seam from the repeat's start, mm (default 0)
  Expression across;  ///< offset across from the needle row, mm (default 0)
  Expression lift;    ///< extra height away from the face (Top, Bottom, Loop, Edge) or up (Interlock), mm (default 0)
  Expression beyond;  ///< Edge: distance past the raw edge, mm (default the thread thickness d)
  AnchorLevel level = AnchorLevel::Bottom;  ///< Loop: face (default bottom); Edge: level (default middle)
  std::string jsonPath;  ///< where in its table (for messages)
};

/// One thread of a repeat.
struct ThreadPattern {
  std::string name;                 ///< e.g. "needle", "bobbin", "looper"; unique within the type
  Color colour{{0.92, 0.90, 0.82}}; ///< default colour when the plan names none
  std::vector<StitchAnchor> path;   ///< at least 2 anchors; a Pierce never first, last or next to a Pierce
};

/// The geometry of a stitch type.
struct StitchPattern {
  /// Variable names the expressions read, in order: the built-ins L (stitch length, mm), d
  /// (thread thickness, mm), t (the operation's thinnest fabric, mm), then the table's own
  /// `vars` in file order.
  std::vector<std::string> variables;
  std::vector<Expression> vars;  ///< values of the table's own variables (index = variables index − 3)
  Expression repeat;             ///< length of one repeat along the seam, mm (default "L")
  /// The type wraps the raw edge of the layers it sews (overedge, class 5): the needle finds
  /// the nearest raw edge within `reach` mm of its row and sews the block of layers that
  /// end there.
  bool wrapsEdge = false;
  Expression reach;
  std::vector<ThreadPattern> threads;

  /// The variables' values for stitch length L, thread thickness d and fabric thickness t.
  std::vector<double> values(double L, double d, double t) const;
};

}  // namespace stitch
}  // namespace trueseams
