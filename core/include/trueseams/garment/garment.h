#pragma once
// A garment as read from a CAD export or a research pipeline (§3.1): pieces, plus the
// seams that the input itself shows (shared boundaries in 3D). What to do with them is
// the construction plan's business (plan/plan.h).
#include <string>
#include <vector>

#include "trueseams/garment/boundary_range.h"
#include "trueseams/garment/piece.h"
#include "trueseams/util/units.h"

namespace trueseams {

/// A seam the input shows: two boundary ranges sewn together in 3D. Side `a` follows its
/// loop's order; side `b` follows its own loop's order too, so the two run in opposite
/// directions along the seam: vertex k of `a` sits on vertex (b.segments - k) of `b`
/// when both sides have matching segments (seam/correspondence.h makes them so).
/// Each side is one chunk here; multi-chunk sides come from the plan.
struct DetectedSeam {
  BoundaryRange a;
  BoundaryRange b;
};

struct Garment {
  std::vector<Piece> pieces;
  std::vector<DetectedSeam> seams;  ///< shared boundaries found in the input

  std::string source;                  ///< path of the mesh file it was read from
  /// How the reader split the file into pieces, one line for reports, e.g. "4 pieces, one
  /// per run of faces after g/usemtl statements (names empty: numbered piece_<k>)";
  /// empty for garments made in code.
  std::string piecesFoundBy;
  Unit sourceUnit = Unit::Millimetre;  ///< the unit that file was in (stored data is mm)
  std::vector<std::string> warnings;   ///< one line each, found while reading

  /// Index of the piece called `name`, or -1.
  int findPiece(const std::string& name) const;
};

}  // namespace trueseams
