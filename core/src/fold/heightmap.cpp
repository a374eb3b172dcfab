#include "trueseams/fold/heightmap.h"

#include <algorithm>
#include <cmath>

#include "trueseams/util/error.h"

namespace trueseams {
namespace fold {

namespace {

/// Raises `v` to the smallest envelope above it whose slope is at most g per step: two
/// sweeps are exact for this (each sample ends at max over j of v_j − g·|i − j|).
void smoothUp(std::vector<double>& v, double g) {
  for (size_t i = 1; i < v.size(); ++i) v[i] = std::max(v[i], v[i - 1] - g);
  for (size_t i = v.size() - 1; i-- > 0;) v[i] = std::max(v[i], v[i + 1] - g);
}

}  // namespace

Heightmap::Heightmap(double length, const std::vector<HeightSample>& samples, double minHalfThickness,
                     const HeightmapOptions& options) {
  TRUESEAMS_ASSERT(length >= 0 && options.spacing > 0 && options.smoothness > 0 && minHalfThickness > 0,
                   "invalid heightmap options");
  const int intervals = std::max(1, static_cast<int>(std::ceil(length / options.spacing)));
  spacing_ = length > 0 ? length / intervals : options.spacing;
  up_.assign(intervals + 1, minHalfThickness);
  down_.assign(intervals + 1, minHalfThickness);
  for (const auto& s : samples) {
    // Sample k covers σ in [σ_{k−1}, σ_{k+1}]: a node reaches the one or two samples
    // around it, and both neighbours of a sample it sits on.
    const double x = std::clamp(s.sigma / spacing_, 0.0, static_cast<double>(intervals));
    const int k0 = std::max(0, static_cast<int>(std::floor(x)) - (x == std::floor(x) ? 1 : 0));
    const int k1 = std::min(intervals, static_cast<int>(std::ceil(x)) + (x == std::ceil(x) ? 1 : 0));
    const double up = s.h + s.halfThickness, down = s.halfThickness - s.h;
    for (int k = k0; k <= k1; ++k) {
      up_[k] = std::max(up_[k], up);
      down_[k] = std::max(down_[k], down);
    }
  }
  const double g = options.smoothness * spacing_;
  smoothUp(up_, g);
  smoothUp(down_, g);
}

Plate Heightmap::at(double sigma) const {
  if (up_.empty()) return {};
  if (up_.size() == 1) return {up_[0], down_[0]};
  const int last = static_cast<int>(up_.size()) - 1;
  const double x = std::clamp(sigma / spacing_, 0.0, static_cast<double>(last));
  const int k = std::min(static_cast<int>(x), last - 1);
  const double f = x - k;
  return {up_[k] + f * (up_[k + 1] - up_[k]), down_[k] + f * (down_[k + 1] - down_[k])};
}

double Heightmap::maxUp() const { return up_.empty() ? 0 : *std::max_element(up_.begin(), up_.end()); }
double Heightmap::maxDown() const { return down_.empty() ? 0 : *std::max_element(down_.begin(), down_.end()); }

double Heightmap::maxThickness() const {
  double m = 0;
  for (size_t k = 0; k < up_.size(); ++k) m = std::max(m, up_[k] + down_[k]);
  return m;
}

double Heightmap::maxSlope() const {
  double m = 0;
  for (size_t k = 1; k < up_.size(); ++k)
    m = std::max({m, std::abs(up_[k] - up_[k - 1]) / spacing_, std::abs(down_[k] - down_[k - 1]) / spacing_});
  return m;
}

}  // namespace fold
}  // namespace trueseams
