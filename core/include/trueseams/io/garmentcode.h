#pragma once
// GarmentCode sewing patterns (JSON): panels with 2D vertices, edges (straight or Bézier
// curves), and stitches joining edge pairs; and their matching to a Garment read from the
// draped mesh, so each stitch becomes a pair of BoundaryRanges (§3.1 seam sides).
#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "trueseams/garment/boundary_range.h"
#include "trueseams/garment/garment.h"
#include "trueseams/util/status.h"
#include "trueseams/util/units.h"

namespace trueseams::io {

/// One panel edge. The curve runs from vertices[start] to vertices[end].
struct GarmentCodeEdge {
  int start = 0;  ///< index into the panel's vertices
  int end = 0;    ///< index into the panel's vertices
  /// Bézier control points in the panel's frame, mm: none (straight), one (quadratic) or
  /// two (cubic). GarmentCode's relative curvature [t, s] puts a control point at
  /// start + t·(end − start) + s·perp(end − start), perp = (end − start) rotated +90°.
  std::vector<Vec2d> controls;
};

struct GarmentCodePanel {
  std::string name;
  std::vector<Vec2d> vertices;  ///< 2D, mm
  std::vector<GarmentCodeEdge> edges;  ///< in file order; normally a closed chain
  Vec3d translation{0, 0, 0};  ///< 3D placement of the panel, mm (used only as a matching hint)
  Vec3d rotation{0, 0, 0};     ///< Euler angles as in the file, degrees
};

/// A stitch side: edge `edge` of panel `panel`.
struct GarmentCodeStitchSide {
  std::string panel;
  int edge = 0;
};

struct GarmentCodeStitch {
  GarmentCodeStitchSide a, b;
};

struct GarmentCodePattern {
  std::string source;                    ///< file name
  std::vector<GarmentCodePanel> panels;  ///< in file order
  std::vector<GarmentCodeStitch> stitches;

  /// Index of the panel called `name`, or -1.
  int findPanel(const std::string& name) const;
};

/// Parses GarmentCode JSON (`pattern.panels.<name>.{vertices, edges, translation,
/// rotation}`, `pattern.stitches` as `[{panel, edge}, {panel, edge}]` or in the older form
/// `{"from": {panel, edge}, "to": {panel, edge}}`, `properties.curvature_coords` relative (default) or
/// absolute, `properties.units_in_meter` if present). Curvature forms: [t, s]
/// (quadratic), [[t1, s1], [t2, s2]] (cubic), or {"type": "quadratic"|"cubic", "params":
/// [...]}; circle arcs are rejected as unsupported. Coordinates are in `unit` (GarmentCode
/// uses cm) unless the file states units_in_meter. On failure returns BadInput with a JSON
/// path, e.g. "f.json: /pattern/panels/front/edges/2/endpoints: index 7 out of range (4
/// vertices)", and leaves `out` untouched. Stitches naming unknown panels or edges fail too.
Status parseGarmentCode(std::string_view text, const std::string& filename, GarmentCodePattern& out,
                        Unit unit = Unit::Centimetre);

/// Reads and parses the file at `path` (see parseGarmentCode).
Status readGarmentCode(const std::string& path, GarmentCodePattern& out, Unit unit = Unit::Centimetre);

/// The edge as a polyline from its start to its end vertex, mm; curves are subdivided into
/// `curveSegments` pieces.
std::vector<Vec2d> sampleEdge(const GarmentCodePanel& panel, int edge, int curveSegments = 64);

struct GarmentCodeMatchOptions {
  /// A panel matches a piece when the RMS distance between their boundaries, after the
  /// best alignment, is below this fraction of the panel's bounding-box diagonal.
  double tolerance = 0.05;
  /// Align under any rotation and reflection (simulators leave vt islands at arbitrary
  /// angles, some mirrored); false: translation only.
  bool rigid = true;
  /// Rotations tried as seeds per reflection before the rigid least-squares refinement,
  /// evenly spaced, >= 1 (used when `rigid`).
  int rotationSeeds = 16;
};

/// Where a panel lies on its piece's pattern: a rigid motion of the plane,
/// piece point = R(angle) · M · panel point + translation, M = diag(1, -1) when
/// `reflected` (a mirror across the panel's own x axis), else the identity.
struct PanelPlacement {
  double angle = 0;         ///< radians, counter-clockwise, in (-pi, pi]
  bool reflected = false;   ///< the panel is mirrored before the rotation
  Vec2d translation{0, 0};  ///< mm, in the piece's pattern space
  double rms = 0;           ///< mm, symmetric RMS distance between the two boundaries once placed

  /// Panel frame (mm) -> piece pattern space (mm).
  Vec2d apply(const Vec2d& panelPoint) const;
  /// Piece pattern space -> panel frame: lays the piece out as the pattern draws it.
  Vec2d applyInverse(const Vec2d& piecePoint) const;
};

/// How one panel sits on a piece.
struct PanelMatch {
  int panel = -1;  ///< index into the pattern's panels
  int piece = -1;  ///< index into the garment's pieces
  PanelPlacement placement;  ///< panel frame -> piece pattern, with its RMS boundary distance
  /// Per panel edge, the piece boundary range it covers (range.piece = -1 if unmapped).
  std::vector<BoundaryRange> edges;
  /// Per panel edge, true when the edge runs against the range's (loop) direction.
  std::vector<bool> edgeReversed;
};

struct StitchMatch {
  int stitch = -1;       ///< index into the pattern's stitches
  BoundaryRange a, b;    ///< the two sides; piece = -1 when a panel is unmatched
  bool mapped = false;   ///< both sides found
};

struct GarmentCodeMatch {
  std::vector<PanelMatch> panels;            ///< one per matched panel
  std::vector<StitchMatch> stitches;         ///< one per stitch of the pattern
  std::vector<std::string> unmatchedPanels;  ///< panel names
  std::vector<std::string> unmatchedPieces;  ///< piece names
  std::vector<std::string> warnings;         ///< loose matches, ambiguous edges, ...

  /// The match of panel index `panel`, or nullptr.
  const PanelMatch* forPanel(int panel) const;
};

/// Matches panels to pieces by boundary shape (sampled edges against the pieces' outer
/// boundary loops, robust to resampling), one to one, cheapest first. Alignment: every
/// rotation seed with and without reflection, each refined by trimmed rigid ICP
/// (Procrustes on nearest boundary points); the panels' 3D translations break ties
/// between pieces of one shape (front/back, left/right). Each panel edge maps to the
/// boundary range between the boundary vertices nearest to its endpoints, along the loop
/// direction whose vertices lie on the edge; each stitch to its two ranges. A symmetric
/// panel fits in two ways that map its edges differently: the one under which more of its
/// stitches join ranges that meet in 3D wins. Precondition: boundary loops are computed
/// (detectSeams does it).
GarmentCodeMatch matchGarmentCode(const Garment& garment, const GarmentCodePattern& pattern,
                                  const GarmentCodeMatchOptions& options = {});

}  // namespace trueseams::io
