#pragma once
// From parsed mesh data (OBJ or PLY) to a Garment (§3.1): which faces form which piece,
// which vertices are sewn together (world ids), pattern and world positions in mm.
// Two input layouts exist in the wild (DESIGN.md §7):
//  - WELDED (GarmentCode): one 3D component; each piece is a texture-coordinate island
//    and a seam is where neighbouring faces use different vt for the same v.
//  - PIECES (CLO3D, Marvelous Designer): one group per piece, pieces not welded; seams
//    are boundary vertices that coincide in 3D. UV islands may overlap.
// Both reduce to shared world ids, then detectSeams() finds the seams.
#include <array>
#include <string>
#include <vector>

#include "trueseams/garment/garment.h"
#include "trueseams/io/garment_layout.h"
#include "trueseams/io/obj_reader.h"
#include "trueseams/io/ply_reader.h"
#include "trueseams/util/status.h"

namespace trueseams::io {

/// Triangles with per-corner position and texture-coordinate indices, in the file's units:
/// the common ground of the OBJ and PLY readers.
struct GarmentSoup {
  std::string source;             ///< file name, for messages and Garment::source
  std::vector<Vec3d> positions;   ///< 3D positions, file units
  std::vector<Vec2d> texcoords;   ///< 2D pattern positions, file units
  std::vector<std::array<int, 3>> faceV;   ///< 0-based into positions
  std::vector<std::array<int, 3>> faceVt;  ///< 0-based into texcoords; -1 = none (an error)
  std::vector<int> faceGroup;     ///< per face, index into groupNames or -1; empty = no grouping
  std::vector<std::string> groupNames;  ///< "" for a group without a name
  /// What the groups are, for reports: "g/usemtl statements", "PLY piece labels"; empty
  /// without grouping.
  std::string groupsFrom;
  std::vector<int> faceSource;    ///< per face, the line (OBJ) or 0-based face index (PLY) for messages
  /// How faceSource reads in messages: "line" (OBJ) or "element 'face'" (PLY).
  std::string faceSourceKind = "line";
};

/// OBJ data as a soup. A group is a run of faces after a `g`, `o` or `usemtl` statement,
/// whatever the names say (CAD exports leave them empty or repeat one material for every
/// piece); runs that share a corner (same v and vt) are one group, so a piece split by a
/// material change stays whole. A group is named by the first of its `g`, `o` and
/// `usemtl` names that is not empty and no other group's, else by the first that is not
/// empty, else "". A file without any such statement has no grouping.
GarmentSoup soupFromObj(const ObjData& obj, const std::string& source);

/// PLY data as a soup. Per-wedge texcoords take precedence over per-vertex ones; wedge
/// values are shared by corners of the same vertex, piece label and exact (u, v). Groups
/// are the per-face piece labels (else the per-vertex label of each face's first
/// corner), named from "comment trueseams piece" lines, else "piece_<label>".
GarmentSoup soupFromPly(const PlyData& ply, const std::string& source);

struct AssemblyOptions {
  GarmentLayout layout = GarmentLayout::Auto;
  double unitScale = 1.0;      ///< millimetres per file unit (> 0), applied to v and vt
  /// Pieces layout: boundary vertices closer than this in 3D are sewn together, mm.
  /// 0 = automatic: 1e-3 of the bounding-box diagonal of the used vertices.
  double weldTolerance = 0.0;
};

/// Where the pieces came from.
enum class PieceSource {
  Groups,      ///< one piece per group of the soup (Pieces layout)
  Islands,     ///< one piece per texture-coordinate island (Welded layout)
  Components   ///< one piece per unconnected 3D component (Pieces layout, file without grouping)
};

/// What assembleGarment decided, for reports.
struct AssemblyInfo {
  GarmentLayout layout = GarmentLayout::Auto;  ///< the layout actually used (never Auto)
  PieceSource pieceSource = PieceSource::Islands;  ///< how pieces were found (Garment::piecesFoundBy says it in words)
  int mirroredPieces = 0;  ///< pieces whose pattern is the mirror of the file's (Piece::patternMirrored)
  int reversedPieces = 0;  ///< pieces whose faces were reversed (garment/orientation.h)
  double weldTolerance = 0.0;                  ///< mm, the tolerance used (Pieces only)
  int unusedVertices = 0;                      ///< positions no face references
  int skippedFaces = 0;                        ///< degenerate or non-manifold faces left out
};

/// Builds the pieces. Auto layout: with two or more groups, Pieces when no v is shared
/// between groups, else Welded; without grouping, Pieces when the file has several 3D
/// components each of one texture-coordinate island (an unwelded export without groups),
/// else Welded. Welded: one piece per island, named after its group when it is that
/// group's only island; Pieces: one per group (or component). Names: the group's, else
/// "piece_<k>" (k = the piece's index), made unique with "_<n>" suffixes. point = v ×
/// unitScale, pattern = vt × unitScale, worldId, sourceIndex = 1-based v.
/// Orientation (garment/orientation.h), each with a warning: a piece whose pattern runs
/// clockwise against its faces has its pattern mirrored; then pieces facing the other
/// way from those sewn to them, or whose normals point into the garment, have their
/// faces reversed and patterns mirrored (a whole file wound clockwise: faces reversed).
/// A piece whose 3D/2D area ratio is outside 1 ± 10 % is warned about, saying whether
/// it looks like stretch or a unit error (garment/area_ratio.h). Individually flipped
/// pattern triangles, degenerate faces (repeated vertex: skipped; zero pattern area:
/// kept), non-manifold faces (skipped) and unused vertices are counted in warnings.
/// Then runs detectSeams(). On failure (no faces, a face without vt, index out of
/// range, NaN, no usable face left) returns BadInput and leaves `out` untouched.
Status assembleGarment(const GarmentSoup& soup, const AssemblyOptions& options, Garment& out,
                       AssemblyInfo* info = nullptr);

}  // namespace trueseams::io
