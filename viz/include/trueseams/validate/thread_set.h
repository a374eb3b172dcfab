#pragma once
// Thread polylines (stitches) with their declared needle punctures, read from the
// threads file format documented in viz/README.md (an OBJ subset: `v`, `l`, `p`).
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "trueseams/util/status.h"

namespace trueseams::validate {

/// Thread polylines. A vertex is a declared puncture when an OBJ `p` element names it:
/// there the thread is allowed to pass through the fabric.
struct ThreadSet {
  std::vector<std::array<double, 3>> points;            ///< polyline vertices, mm
  std::vector<std::vector<std::uint32_t>> polylines;     ///< each an ordered list of vertex indices (>= 2)
  std::vector<std::uint8_t> isPuncture;                  ///< per vertex: 1 if declared a needle puncture
  std::vector<std::string> names;                        ///< per polyline: the `g`/`o` name in effect, or ""
};

/// Reads a threads file: `v x y z`, `l i j k ...` (1-based or negative indices, one
/// polyline per `l`), `p i j ...` (declared punctures), `g`/`o` names; `#` comments;
/// `mtllib`/`usemtl` (colours, as `trueseams apply` writes them) are accepted and ignored.
/// Any other statement is an error, since a typo would silently drop a thread.
/// On failure returns BadInput "file: line N: ..." and leaves `out` untouched.
Status readThreadSet(const std::string& path, ThreadSet& out);

/// Same, from text already in memory; `name` is used in messages.
Status parseThreadSet(const std::string& name, const std::string& text, ThreadSet& out);

}  // namespace trueseams::validate
