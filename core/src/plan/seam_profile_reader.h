#pragma once
// Private to the catalogue: reads the `profile` object of one seam-types table entry.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "trueseams/plan/seam_profile.h"

namespace trueseams {

/// Parses `j` (the entry's "profile" object) for a type accepting `variations`; every
/// listed variation must get a profile and no other may be given. Throws InputError
/// naming `file` and the JSON path (under `path`) on any malformed field, unknown name,
/// or expression that does not evaluate to a finite number for a typical plate.
SeamProfile readSeamProfile(const nlohmann::ordered_json& j, const std::string& file, const std::string& path,
                            const std::vector<std::string>& variations, int sides);

}  // namespace trueseams
