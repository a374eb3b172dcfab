#pragma once
// Low-level PLY parsing (ascii, binary little and big endian) into plain arrays, before
// any garment interpretation (io/garment_assembly.h). Reads what a garment needs:
// vertex positions, texture coordinates per vertex or per wedge (face corner, as
// MeshLab writes them), and an optional integer piece label per face or vertex.
#include <array>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "trueseams/garment/mesh.h"
#include "trueseams/util/status.h"
#include "trueseams/util/units.h"

namespace trueseams::io {

enum class PlyFormat { Ascii, BinaryLittleEndian, BinaryBigEndian };

/// The content of a PLY file, in the file's own units. Faces are fan-triangulated.
struct PlyData {
  PlyFormat format = PlyFormat::Ascii;
  std::vector<Vec3d> positions;  ///< vertex x y z (float or double in the file)
  /// Per-vertex texture coordinates (properties s t, u v, texture_u texture_v or
  /// texture_s texture_t); empty when the file has none.
  std::vector<Vec2d> vertexTexcoords;
  /// Per-vertex piece label (int property `piece`, else an integer-valued `quality`);
  /// empty when absent.
  std::vector<int> vertexPiece;

  std::vector<std::array<int, 3>> triangles;  ///< 0-based vertex indices, checked in range
  /// Per-wedge texture coordinates (face property `list <n> float texcoord` holding
  /// u0 v0 u1 v1 ...), one triple per triangle; empty when the file has none.
  std::vector<std::array<Vec2d, 3>> wedgeTexcoords;
  /// Per-face piece label (int property `piece`, else an integer-valued `quality`),
  /// one per triangle; empty when absent.
  std::vector<int> facePiece;
  std::vector<int> faceIndex;  ///< 0-based index of the file face each triangle comes from

  /// Piece names stated by "comment trueseams piece <label> <name>" lines (what our
  /// writer emits), by label.
  std::map<int, std::string> pieceNames;
  /// Unit stated by a comment that mentions "unit" and names one ("comment units mm").
  std::optional<Unit> unit;
  std::vector<std::string> warnings;  ///< one line each
};

/// Parses PLY bytes. `filename` only labels messages. Rejects (BadInput, `out`
/// untouched) a malformed or truncated header, unknown property types, element counts
/// the file is too small to hold (checked before allocating), a short body, faces with
/// fewer than 3 vertices, texcoord lists not of 2 values per corner, vertex indices out
/// of range, NaN or infinite coordinates. Messages read "filename: where: what", where
/// is "line N" (header and ascii body) or "element 'face' 12" (binary body).
Status parsePly(std::string_view bytes, const std::string& filename, PlyData& out);

/// Reads and parses the file at `path` (see parsePly).
Status readPly(const std::string& path, PlyData& out);

}  // namespace trueseams::io
