#pragma once
// One call from a garment file (OBJ or PLY) to a Garment with its detected seams.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "trueseams/garment/garment.h"
#include "trueseams/io/garment_assembly.h"
#include "trueseams/util/status.h"
#include "trueseams/util/units.h"

namespace trueseams::io {

struct GarmentReadOptions {
  /// Unit of the file's coordinates (v and vt alike). Empty: the file's own statement (OBJ
  /// "# This file uses centimeters as units", PLY "comment units cm"), else millimetres
  /// with a warning.
  std::optional<Unit> unit;
  GarmentLayout layout = GarmentLayout::Auto;  ///< see GarmentLayout
  double weldTolerance = 0.0;  ///< mm, Pieces layout only; 0 = 1e-3 of the bounding-box diagonal
  /// Another drape of the same garment: when not empty, these 3D positions (file units,
  /// one per vertex `v` of the file, in the file's order) replace the file's own before
  /// the pieces are built, e.g. a MeshLab layer the user moved or re-simulated. The
  /// pattern (texture coordinates) and connectivity still come from the file. A count
  /// other than the file's vertex count is BadInput naming both counts, a position that is
  /// not finite in millimetres BadInput naming its vertex.
  std::vector<Vec3d> drapedPositions;
};

struct GarmentReadResult {
  Garment garment;  ///< valid when status.ok(); pieces, seams, warnings, source, sourceUnit
  Status status;    ///< BadInput with "file: line N: ..." on failure
  AssemblyInfo info;  ///< layout used, tolerance, unused vertices, skipped faces
};

/// Reads a garment mesh, dispatching on the extension (.obj, .ply, case-insensitive);
/// any other extension, a missing file or malformed content is BadInput naming the file.
GarmentReadResult readGarment(const std::string& path, const GarmentReadOptions& options = {});

/// Same as readGarment on in-memory file content; `filename` picks the format by its
/// extension and labels messages. For tests, fuzzing and plugins that hold the bytes.
GarmentReadResult readGarmentFromMemory(std::string_view bytes, const std::string& filename,
                                        const GarmentReadOptions& options = {});

}  // namespace trueseams::io
