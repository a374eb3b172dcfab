#pragma once
// A triangle mesh as read from any OBJ, PLY or STL file: indexed triangles plus the
// optional attributes TrueSeams' writers add (piece, side, layer height, colours).
// trueseams-validate works on this plain form, not on the core's garment model, because
// it must accept any triangle mesh, with or without pattern coordinates.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "trueseams/util/status.h"

namespace trueseams::validate {

/// An indexed triangle mesh with optional per-vertex / per-face attributes. Attribute
/// vectors are either empty (absent from the file) or sized like `points` / `faces`.
struct TriangleSoup {
  std::vector<std::array<double, 3>> points;          ///< vertex positions, mm
  std::vector<std::array<std::uint32_t, 3>> faces;     ///< vertex indices, counter-clockwise seen from the front
  std::vector<std::int32_t> facePiece;                 ///< piece index per face (PLY `piece`, OBJ `g`/`o`); empty if absent
  std::vector<std::int32_t> faceSide;                  ///< side per face (PLY face `side`: 0 right, 1 wrong); empty if absent
  std::vector<std::array<std::uint8_t, 3>> vertexColor;  ///< RGB per vertex (PLY red/green/blue, OBJ `v x y z r g b`); empty if absent
  std::vector<std::array<std::uint8_t, 3>> faceColor;    ///< RGB per face (PLY face red/green/blue); empty if absent
  std::vector<float> vertexHeight;                     ///< layer height h along the normal, mm (PLY `h` or `height`); empty if absent
  std::vector<std::int32_t> vertexPiece;               ///< piece per vertex (PLY vertex `piece`); empty if absent
  std::vector<std::int32_t> vertexSide;                ///< side per vertex (PLY vertex `side`); empty if absent
  std::vector<std::string> pieceNames;                 ///< names of pieces by index (OBJ group names); may be empty
  std::string format;                                  ///< "ply-ascii", "ply-binary", "obj", "stl-ascii", "stl-binary"

  /// Piece of face `f`: the face attribute, else the piece of its first vertex, else -1.
  int pieceOf(std::size_t f) const {
    if (!facePiece.empty()) return facePiece[f];
    if (!vertexPiece.empty()) return vertexPiece[faces[f][0]];
    return -1;
  }
  /// Names of the attributes present, for the report ("facePiece", "vertexColor", ...).
  std::vector<std::string> attributeNames() const;
};

/// Reads OBJ, PLY (ascii, binary little/big endian) or STL (ascii, binary), chosen by the
/// file's extension (case-insensitive; files whose content does not match are rejected).
/// Polygons with more than three corners are fan-triangulated. STL files, which carry no
/// indices, are welded on exactly equal coordinates.
/// On failure returns BadInput with "file: line N: what was expected" (or "byte N" /
/// "face N" for binary files) and leaves `out` untouched.
Status readTriangleSoup(const std::string& path, TriangleSoup& out);

/// Same as readTriangleSoup, from the file's bytes already in memory; `name` is used in
/// messages, `extension` ("ply", "obj", "stl") picks the reader.
Status parseTriangleSoup(const std::string& name, const std::string& extension,
                         const std::string& bytes, TriangleSoup& out);

/// Canonical vertex ids: `canon[v]` is the smallest index of a vertex with exactly the
/// same coordinates as `v` (and, when `labels` is given, the same label: labels[v] per
/// vertex, e.g. its piece; precondition labels->size() == points.size()). Adjacency in the
/// checks uses these, so meshes written with duplicated seam vertices are not reported as
/// touching at those vertices.
std::vector<std::uint32_t> weldExactDuplicates(const std::vector<std::array<double, 3>>& points,
                                               const std::vector<std::int32_t>* labels = nullptr);

}  // namespace trueseams::validate
