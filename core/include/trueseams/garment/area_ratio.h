#pragma once
// A piece's 3D/2D area ratio tells a drape's stretch from a unit mix-up between its
// pattern (vt) and its 3D (v): exporters write them in different units more often than
// one would think, and a 10x length error is a 100x area error.
#include <string>

namespace trueseams {

enum class AreaRatioVerdict {
  Plausible,   ///< within the tolerance of 1
  Stretch,     ///< outside it, but within what a drape stretches or shrinks
  UnitError,   ///< near the square of a length unit factor (100, 6.45, 645, ... or 1 / those)
  Unexplained  ///< neither
};

struct AreaRatioOptions {
  double tolerance = 0.10;    ///< ratios in [1 - tolerance, 1 + tolerance] are Plausible, in (0, 1)
  double maxStretch = 2.0;    ///< ratios in [1 / maxStretch, maxStretch] are at most Stretch, > 1
  /// A ratio within this factor of a unit factor's square (in either direction) is a
  /// UnitError when that is closer than Stretch would explain, > 1.
  double unitSlack = 1.5;
};

struct AreaRatioCheck {
  AreaRatioVerdict verdict = AreaRatioVerdict::Plausible;
  double ratio = 1;          ///< the 3D/2D area ratio checked
  double linearFactor = 1;   ///< UnitError: the length factor whose square the ratio is near (e.g. 10, 1/25.4)
  /// One line for warnings, e.g. "3D/2D area ratio 1.24 is outside 1 +- 10 %: looks like
  /// stretch in the drape (lengths +11 %), not a unit error", or "...: looks like a unit
  /// error: area factor 100 = 10^2, as if the 3D were in mm and the pattern in cm"; empty
  /// when Plausible.
  std::string message;
};

/// Classifies `ratio` (3D area / pattern area, > 0; anything else is Unexplained).
AreaRatioCheck checkAreaRatio(double ratio, const AreaRatioOptions& options = {});

/// "plausible", "stretch", "unit error" or "unexplained".
const char* areaRatioVerdictName(AreaRatioVerdict verdict);

}  // namespace trueseams
