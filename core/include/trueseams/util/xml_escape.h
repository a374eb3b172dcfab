#pragma once
#include <string>

namespace trueseams {

/// `text` with &, <, > and " replaced by XML entities, for SVG and HTML outputs.
std::string xmlEscape(const std::string& text);

}  // namespace trueseams
