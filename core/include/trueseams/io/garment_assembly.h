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
  std::vector<int> faceGroup;     ///< per face, index into groupNames or -1; may be empty
  std::vector<std::string> groupNames;
  std::vector<int> faceSource;    ///< per face, the line (OBJ) or 0-based face index (PLY) for messages
  /// How faceSource reads in messages: "line" (OBJ) or "element 'face'" (PLY).
  std::string faceSourceKind = "line";
};

/// OBJ data as a soup. Groups are the finest of `g`, `o` and `usemtl` that actually
/// splits the faces (checked in that order), so a material shared by pieces does not
/// merge them when the file also has groups.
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

/// What assembleGarment decided, for reports.
struct AssemblyInfo {
  GarmentLayout layout = GarmentLayout::Auto;  ///< the layout actually used (never Auto)
  double weldTolerance = 0.0;                  ///< mm, the tolerance used (Pieces only)
  int unusedVertices = 0;                      ///< positions no face references
  int skippedFaces = 0;                        ///< degenerate or non-manifold faces left out
};

/// Builds one Piece per island (Welded) or group (Pieces): name = group name, else
/// "piece_<k>"; point = v × unitScale, pattern = vt × unitScale, worldId, sourceIndex =
/// 1-based v. Orientation, with a warning: when every piece's total signed pattern area
/// is negative the faces are flipped (the file winds clockwise); when only some pieces'
/// are (mirror-exported UVs) their pattern is mirrored, u -> -u, so that the 3D winding
/// stays consistent across seams. Individually flipped pattern triangles,
/// degenerate faces (repeated vertex: skipped; zero pattern area: kept), non-manifold
/// faces (skipped) and unused vertices are counted in warnings. Then runs
/// detectSeams(). On failure (no faces, a face without vt, index out of range, NaN,
/// no usable face left) returns BadInput and leaves `out` untouched.
Status assembleGarment(const GarmentSoup& soup, const AssemblyOptions& options, Garment& out,
                       AssemblyInfo* info = nullptr);

}  // namespace trueseams::io
