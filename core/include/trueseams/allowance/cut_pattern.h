#pragma once
// The cut pattern a cutter can use (issue 4, item 2): every piece's cut line, seam line,
// notches at seam ends and name, at true scale, as SVG (mm) or DXF R12 ASCII (mm).
#include <string>
#include <vector>

#include "trueseams/allowance/allowance.h"

namespace trueseams {

struct CutPiece {
  std::string name;
  AllowanceOutline outline;  ///< status ok
};

struct CutPatternOptions {
  double gap = 20.0;        ///< mm between pieces laid out left to right, and page margin
  double textHeight = 10.0; ///< mm, height of piece names
};

/// Pieces laid out left to right (each translated so its cut outline's box starts after the
/// previous one's plus `gap`), pattern y up. Returns the translation of each piece.
std::vector<Vec2d> layoutCutPieces(const std::vector<CutPiece>& pieces, const CutPatternOptions& options,
                                   Vec2d& pageSize);

/// SVG 1.1 at true scale: width/height in mm and a viewBox in mm (1 user unit = 1 mm);
/// groups "cut" (solid), "seam" (dashed), "notch" and "text".
std::string cutPatternSvg(const std::vector<CutPiece>& pieces, const CutPatternOptions& options = {});

/// DXF R12 ASCII, units mm ($INSUNITS 4): closed POLYLINEs on layers CUT and SEAM, LINEs on
/// NOTCH, TEXT on TEXT.
std::string cutPatternDxf(const std::vector<CutPiece>& pieces, const CutPatternOptions& options = {});

}  // namespace trueseams
