#pragma once
// The closest points of two segments in space, parameters clamped to the segments, as
// trueseams-validate measures one thread against another: shared by the lift's thread
// separation and the thread clearance (stitch/thread_output.h, stitch/thread_clearance.h),
// so that the pairs one slides apart are the pairs the other checks.
#include <algorithm>

#include "trueseams/garment/mesh.h"

namespace trueseams {
namespace geometry {

struct SegmentClosest {
  double s = 0;  ///< along a0-a1, 0..1
  double t = 0;  ///< along b0-b1, 0..1
  Vec3d gap{0, 0, 0};  ///< (a0 + s (a1 - a0)) - (b0 + t (b1 - b0))
};

/// Closest points of segments a0-a1 and b0-b1. A segment of no length is its first point;
/// two parallel segments are met at a's start (or the nearest point of a to b's end).
inline SegmentClosest closestPoints(const Vec3d& a0, const Vec3d& a1, const Vec3d& b0, const Vec3d& b1) {
  const Vec3d d1 = a1 - a0, d2 = b1 - b0, r = a0 - b0;
  const double aa = d1 | d1, ee = d2 | d2, ff = d2 | r, cc = d1 | r, bb = d1 | d2;
  const double den = aa * ee - bb * bb;
  SegmentClosest c;
  c.s = den > 1e-18 ? std::clamp((bb * ff - cc * ee) / den, 0.0, 1.0) : 0.0;
  c.t = ee > 1e-18 ? (bb * c.s + ff) / ee : 0.0;
  if (c.t < 0) c.t = 0, c.s = aa > 1e-18 ? std::clamp(-cc / aa, 0.0, 1.0) : 0.0;
  else if (c.t > 1) c.t = 1, c.s = aa > 1e-18 ? std::clamp((bb - cc) / aa, 0.0, 1.0) : 0.0;
  c.gap = (a0 + c.s * d1) - (b0 + c.t * d2);
  return c;
}

}  // namespace geometry
}  // namespace trueseams
