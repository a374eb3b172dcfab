#pragma once
// Private to the catalogue: reads the thread paths of one stitch-types table entry.
#include <string>

#include <nlohmann/json.hpp>

#include "trueseams/stitch/stitch_pattern.h"

namespace trueseams {
namespace stitch {

/// Parses the `vars`, `repeat`, `edge` and `paths` members of entry `j` (at JSON path
/// `path` of `file`), which declares `threads` threads. Throws InputError naming the file,
/// the JSON path and what was expected on any malformed field, unknown key or name, a
/// thread count that differs from `threads`, or an expression that is not finite for a
/// typical stitch (L 2.5 mm, d 0.2 mm, t 0.5 mm).
StitchPattern readStitchPattern(const nlohmann::ordered_json& j, const std::string& file, const std::string& path,
                                int threads);

}  // namespace stitch
}  // namespace trueseams
