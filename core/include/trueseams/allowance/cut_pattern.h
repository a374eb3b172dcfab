#pragma once
// The cut pattern as a cutter lays it out (issue 4 item 2, issue 7 item 7): every piece's
// cut line, seam line, notches at seam ends, name and grain line, at true scale, as SVG
// (mm) or DXF R12 ASCII (mm), with a scale bar. Each piece is laid in its pattern's own frame
// where one is known (a GarmentCode panel's, once matched), else along its principal axes
// with the longest vertical; the grain runs along the sheet's vertical (the fabric's
// length, parallel to the selvedge). Pieces go in rows across a sheet as wide as the fabric,
// apart from each other.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "trueseams/allowance/allowance.h"
#include "trueseams/allowance/allowance_plan.h"
#include "trueseams/util/status.h"

namespace trueseams {

struct Job;

/// A rigid motion of the plane, p ↦ R p + t: R a rotation, or a rotation and a reflection.
struct PieceFrame {
  std::array<double, 4> rotation{1, 0, 0, 1};  ///< R row-major (r00, r01, r10, r11), orthogonal
  Vec2d translation{0, 0};                     ///< t, mm

  Vec2d apply(const Vec2d& p) const;
  /// The motion that turns by `angle` (radians, counter-clockwise) after mirroring across
  /// the x axis when `reflected`, then translates by `t`.
  static PieceFrame fromAngle(double angle, bool reflected, const Vec2d& t);
  /// The motion undoing this one.
  PieceFrame inverse() const;
};

struct CutPiece {
  std::string name;
  AllowanceOutline outline;  ///< status ok
  /// Pattern space -> the piece's own frame, whose +y is the grain (e.g. a GarmentCode
  /// panel's frame: the inverse of io::PanelPlacement, `fromAngle(angle, reflected,
  /// translation).inverse()`). None: the principal axes.
  std::optional<PieceFrame> frame;
};

struct CutPatternOptions {
  double gap = 20.0;          ///< mm between pieces, and page margin, > 0
  double textHeight = 10.0;   ///< mm, height of piece names
  /// mm, width of the sheet (the fabric's, 1500 mm is common): pieces go left to right in
  /// rows no wider than this; a wider piece gets a row of its own. > 0.
  double sheetWidth = 1500.0;
  double scaleBar = 100.0;    ///< mm, length of the scale bar (ticks every tenth), > 0
};

/// Where one piece lies on the sheet.
struct LaidPiece {
  PieceFrame placement;  ///< pattern space -> sheet, mm, y up: congruent (rigid)
  bool principalAxes = true;    ///< laid along its principal axes (else in CutPiece::frame)
  std::array<Vec2d, 2> grain{};  ///< grain line on the sheet (tail, head), mm; along +y
  Vec2d label{0, 0};             ///< where the name starts, sheet mm
  Vec2d lo{0, 0}, hi{0, 0};      ///< box of the laid cut outline, sheet mm
};

struct CutLayout {
  std::vector<LaidPiece> pieces;  ///< one per CutPiece, same order
  Vec2d page{0, 0};               ///< sheet size, mm; everything lies in [0, page]
  std::array<Vec2d, 2> scaleBar{};  ///< its ends, sheet mm, along +x
};

/// Lays the pieces out: each turned into its frame (or principal axes, longest vertical,
/// turned by at most 90°), then placed in rows, tallest first, every box `gap` from the
/// others and from the page edge; the scale bar goes under the rows. Boxes never overlap,
/// so neither do pieces.
CutLayout layoutCutPieces(const std::vector<CutPiece>& pieces, const CutPatternOptions& options = {});

struct CutPiecesResult {
  std::vector<CutPiece> pieces;  ///< one per garment piece, in order
  Status status;                 ///< the first failing outline's, "<plan>: piece '...': ..."
};

/// The cut pieces of a loaded job (plan/load_job.h): every garment piece's allowance
/// outline from the job's resolved plan; a piece matched to a GarmentCode panel gets the
/// panel's frame (CutPiece::frame), the others none.
CutPiecesResult cutPiecesOfJob(const Job& job, const AllowancePlanOptions& planOptions = {},
                               const AllowanceOptions& outlineOptions = {});

/// SVG 1.1 at true scale: width/height in mm and a viewBox in mm (1 user unit = 1 mm);
/// groups per piece with paths "cut" (solid), "seam" (dashed), "notch", "grain" (a line with
/// an arrow head at both ends) and the name; a group "scale" with the scale bar.
std::string cutPatternSvg(const std::vector<CutPiece>& pieces, const CutPatternOptions& options = {});

/// DXF R12 ASCII, units mm ($INSUNITS 4): closed POLYLINEs on layers CUT and SEAM, LINEs on
/// NOTCH, GRAIN and SCALE, TEXT on TEXT.
std::string cutPatternDxf(const std::vector<CutPiece>& pieces, const CutPatternOptions& options = {});

}  // namespace trueseams
