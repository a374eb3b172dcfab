#include "trueseams/garment/area_ratio.h"

#include <cmath>
#include <cstdio>

#include "trueseams/util/error.h"

namespace trueseams {
namespace {

struct UnitFactor {
  double factor;  // length of one `big` in `small`
  const char* big;
  const char* small;
};

constexpr UnitFactor kFactors[] = {
    {10.0, "cm", "mm"},    {100.0, "m", "cm"},    {1000.0, "m", "mm"},   {25.4, "in", "mm"},
    {2.54, "in", "cm"},    {12.0, "ft", "in"},    {304.8, "ft", "mm"},   {30.48, "ft", "cm"},
    {39.3700787, "m", "in"}, {3.2808399, "m", "ft"},
};

std::string format(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

}  // namespace

const char* areaRatioVerdictName(AreaRatioVerdict v) {
  switch (v) {
    case AreaRatioVerdict::Plausible: return "plausible";
    case AreaRatioVerdict::Stretch: return "stretch";
    case AreaRatioVerdict::UnitError: return "unit error";
    case AreaRatioVerdict::Unexplained: return "unexplained";
  }
  return "unexplained";
}

AreaRatioCheck checkAreaRatio(double ratio, const AreaRatioOptions& opt) {
  TRUESEAMS_ASSERT(opt.tolerance > 0 && opt.tolerance < 1 && opt.maxStretch > 1 && opt.unitSlack > 1,
                   "area ratio options out of range");
  AreaRatioCheck c;
  c.ratio = ratio;
  if (!(ratio > 0) || !std::isfinite(ratio)) {
    c.verdict = AreaRatioVerdict::Unexplained;
    c.message = "3D/2D area ratio " + format("%.3g", ratio) + " is not a positive number (an empty or degenerate pattern?)";
    return c;
  }
  if (std::abs(ratio - 1) <= opt.tolerance) return c;
  const std::string head = "3D/2D area ratio " + format("%.3g", ratio) + " is outside 1 +- " +
                           format("%.0f", 100 * opt.tolerance) + " %: ";
  // Nearest unit factor square, in log space, in either direction.
  const double lr = std::log(ratio);
  double best = std::abs(lr);  // distance to "no unit error"
  const UnitFactor* found = nullptr;
  bool inverse = false;
  for (const UnitFactor& u : kFactors)
    for (int sgn : {1, -1}) {
      const double d = std::abs(lr - sgn * 2 * std::log(u.factor));
      if (d < best) { best = d; found = &u; inverse = sgn < 0; }
    }
  if (found && best <= std::log(opt.unitSlack)) {
    c.verdict = AreaRatioVerdict::UnitError;
    c.linearFactor = inverse ? 1 / found->factor : found->factor;
    const double f2 = found->factor * found->factor;
    c.message = head + "looks like a unit error: area factor " + std::string(inverse ? "1/" : "") + format("%.4g", f2) +
                    " = " + (inverse ? "1/" : "") + format("%.4g", found->factor) + "^2, as if the " +
                    (inverse ? "pattern" : "3D") + " were in " + found->small + " and the " + (inverse ? "3D" : "pattern") +
                    " in " + found->big;
    return c;
  }
  if (ratio <= opt.maxStretch && ratio >= 1 / opt.maxStretch) {
    c.verdict = AreaRatioVerdict::Stretch;
    const double pct = 100 * (std::sqrt(ratio) - 1);
    c.message = head + "looks like " + std::string(ratio > 1 ? "stretch" : "shrinkage") + " in the drape (lengths " +
                    (pct > 0 ? "+" : "") + format("%.0f", pct) + " %), not a unit error";
    return c;
  }
  c.verdict = AreaRatioVerdict::Unexplained;
  c.message = head + "neither a plausible stretch nor the square of a unit factor: do the pattern and the 3D belong together?";
  return c;
}

}  // namespace trueseams
