#pragma once
// Writing a Garment back to OBJ or PLY, in either input layout, so that our readers load
// it to the same pieces and seams (and MeshLab can open the PLY). Every write is atomic
// (util/atomic_file.h): on failure the target is untouched.
#include <string>

#include "trueseams/garment/garment.h"
#include "trueseams/io/garment_assembly.h"
#include "trueseams/util/status.h"
#include "trueseams/util/units.h"

namespace trueseams::io {

/// Writes an OBJ with a units comment. Welded (or Auto): vertices that share a world id
/// become one `v`, with one `vt` per (piece, vertex); Pieces: each piece unwelded, one v
/// and vt per piece vertex. Both write `g <name>` before each piece's faces. Coordinates
/// are divided by millimetresPer(unit) and written with round-trip precision.
/// Returns WriteFailed naming the file when it cannot be written.
Status writeGarmentObj(const Garment& garment, const std::string& path,
                       GarmentLayout layout = GarmentLayout::Welded, Unit unit = Unit::Millimetre);

struct PlyWriteOptions {
  bool binary = true;  ///< binary_little_endian, else ascii
  /// Positions and texcoords as double (exact round trip) rather than float (~1e-4 mm on
  /// a metre-wide garment). MeshLab 2020.09 reads double positions but silently drops
  /// double texcoords, so keep the default for files meant for MeshLab.
  bool doublePrecision = false;
};

/// Writes a welded PLY in mm: vertices that share a world id become one vertex; each face
/// carries `list uchar float texcoord` (per-wedge pattern positions, as MeshLab writes
/// them) and `int piece` (its piece index); "comment trueseams piece <k> <name>" lines
/// keep the names and "comment units mm" the unit.
Status writeGarmentPly(const Garment& garment, const std::string& path, const PlyWriteOptions& options = {});

}  // namespace trueseams::io
