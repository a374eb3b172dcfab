#include "trueseams/util/units.h"

#include <cstdio>

#include <algorithm>
#include <cctype>

namespace trueseams {

double millimetresPer(Unit unit) {
  switch (unit) {
    case Unit::Millimetre: return 1.0;
    case Unit::Centimetre: return 10.0;
    case Unit::Metre: return 1000.0;
  }
  return 1.0;
}

std::optional<Unit> parseUnit(const std::string& text) {
  std::string t = text;
  std::transform(t.begin(), t.end(), t.begin(), [](unsigned char c) { return std::tolower(c); });
  if (t == "mm" || t == "millimeter" || t == "millimeters" || t == "millimetre" || t == "millimetres")
    return Unit::Millimetre;
  if (t == "cm" || t == "centimeter" || t == "centimeters" || t == "centimetre" || t == "centimetres")
    return Unit::Centimetre;
  if (t == "m" || t == "meter" || t == "meters" || t == "metre" || t == "metres") return Unit::Metre;
  return std::nullopt;
}

const char* unitName(Unit unit) {
  switch (unit) {
    case Unit::Millimetre: return "mm";
    case Unit::Centimetre: return "cm";
    case Unit::Metre: return "m";
  }
  return "mm";
}

std::string shortLength(double mm) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", mm);
  return buf;
}

}  // namespace trueseams
