#pragma once
// Everything inside TrueSeams is in millimetres. Readers convert on the way in, writers
// on the way out; the unit of a file is always stated (plan, CLI flag, or file comment).
#include <optional>
#include <string>

namespace trueseams {

enum class Unit { Millimetre, Centimetre, Metre };

/// Millimetres per one `unit`.
double millimetresPer(Unit unit);

/// Parses "mm", "cm", "m" (also "millimeters", "centimeters", "meters" and British
/// spellings, case-insensitive). Empty optional when unknown.
std::optional<Unit> parseUnit(const std::string& text);

/// "mm", "cm" or "m".
const char* unitName(Unit unit);

/// A length for a message: 4 significant digits ("%.4g"), no unit.
std::string shortLength(double mm);

}  // namespace trueseams
