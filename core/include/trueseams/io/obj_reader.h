#pragma once
// Low-level Wavefront OBJ parsing into plain arrays, before any garment interpretation
// (that is io/garment_assembly.h's job). Only what a garment needs is kept: positions,
// texture coordinates (the pattern), normals, triangulated faces with per-corner
// indices, and the group / object / material each face belongs to.
#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "trueseams/garment/mesh.h"
#include "trueseams/util/status.h"
#include "trueseams/util/units.h"

namespace trueseams::io {

/// One triangle of an OBJ file. Polygons are fan-triangulated on reading, so a quad
/// gives two ObjFaces with the same `line`.
struct ObjFace {
  std::array<int, 3> v{{-1, -1, -1}};   ///< 0-based indices into ObjData::v
  std::array<int, 3> vt{{-1, -1, -1}};  ///< 0-based into ObjData::vt, -1 when the corner has none
  std::array<int, 3> vn{{-1, -1, -1}};  ///< 0-based into ObjData::vn, -1 when the corner has none
  int group = -1;     ///< index into ObjData::groups (last `g`), -1 before any `g`
  int object = -1;    ///< index into ObjData::objects (last `o`), -1 before any `o`
  int material = -1;  ///< index into ObjData::materials (last `usemtl`), -1 before any
  /// Number of `g`, `o` and `usemtl` statements before this face: faces with the same
  /// value form one run, which exporters write one per piece (names may be empty or
  /// repeated, so runs, not names, tell pieces apart).
  int statement = 0;
  int line = 0;       ///< 1-based line of the `f` statement, for messages
};

/// The content of an OBJ file, in the file's own units.
struct ObjData {
  std::vector<Vec3d> v;   ///< `v x y z` (an optional w or vertex colour is ignored)
  std::vector<Vec2d> vt;  ///< `vt u v` (an optional w is ignored)
  std::vector<Vec3d> vn;  ///< `vn x y z`
  std::vector<ObjFace> faces;
  std::vector<std::string> groups;     ///< distinct `g` names in order of first use ("" for a bare `g`)
  std::vector<std::string> objects;    ///< distinct `o` names in order of first use ("" for a bare `o`)
  std::vector<std::string> materials;  ///< distinct `usemtl` names in order of first use ("" for a bare `usemtl`)
  int groupStatements = 0;     ///< `g` lines in the file
  int objectStatements = 0;    ///< `o` lines in the file
  int materialStatements = 0;  ///< `usemtl` lines in the file
  /// Unit stated by a comment such as "# This file uses centimeters as units" (a comment
  /// that mentions "unit" and names a unit), empty when no comment says.
  std::optional<Unit> unit;
  std::vector<std::string> warnings;  ///< one line each (e.g. ignored statements)
};

/// Parses OBJ text. `filename` only labels messages. Indices may be 1-based or negative
/// (relative to the elements read so far); corners are `v`, `v/vt`, `v//vn` or
/// `v/vt/vn`. Unknown statements (`s`, `mtllib`, `l`, `p`, ...) are ignored.
/// On failure (malformed number, index out of range, NaN or infinite coordinate, face
/// with fewer than 3 corners, corners mixing with and without vt) returns BadInput with
/// "filename: line N: what was expected" and leaves `out` untouched.
Status parseObj(std::string_view text, const std::string& filename, ObjData& out);

/// Reads and parses the file at `path` (see parseObj). A missing or unreadable file is
/// BadInput naming it.
Status readObj(const std::string& path, ObjData& out);

/// The unit a comment names, if the comment mentions "unit" and contains a unit word
/// ("mm", "centimeters", ...); shared by the OBJ and PLY readers.
std::optional<Unit> unitFromComment(std::string_view comment);

}  // namespace trueseams::io
