#pragma once
// A uniform bucket grid over 2D segments, each with an owner id, for "which segments come
// within r of this point" (the fabric mesher's size field and cut-line tests, the support
// refinement's bands).
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "trueseams/garment/mesh.h"

namespace trueseams {

/// Uniform bucket grid over segments (with an owner id each).
class SegmentGrid {
 public:
  struct Seg {
    Vec2d a, b;
    int owner;
  };
  /// Files `segs` in cells of about `cell` (mm, > 0; at least 1/2048 of the extent).
  void build(std::vector<Seg> segs, double cell) {
    segs_ = std::move(segs);
    lo_ = Vec2d(std::numeric_limits<double>::max());
    Vec2d hi(-std::numeric_limits<double>::max());
    for (const auto& s : segs_) {
      lo_.minimize(s.a);
      lo_.minimize(s.b);
      hi.maximize(s.a);
      hi.maximize(s.b);
    }
    if (segs_.empty()) return;
    const Vec2d ext = hi - lo_;
    cell_ = std::max({cell, ext[0] / 2048, ext[1] / 2048, 1e-300});
    nx_ = static_cast<int>(ext[0] / cell_) + 1;
    ny_ = static_cast<int>(ext[1] / cell_) + 1;
    cells_.assign(static_cast<size_t>(nx_) * ny_, {});
    for (size_t i = 0; i < segs_.size(); ++i) {
      // Walk the segment in pieces of at most half a cell; each piece lies in the (at most
      // 2 x 2) cells of its bounding box, so every cell the segment crosses gets it and
      // (unlike a 3 x 3 neighbourhood per sample) few others: a query then meets each
      // segment about once instead of up to nine times.
      const Vec2d a = segs_[i].a, b = segs_[i].b;
      const int steps = std::max(1, static_cast<int>(std::ceil((b - a).norm() / (0.5 * cell_))));
      auto cellOf = [&](const Vec2d& p, int& cx, int& cy) {
        cx = std::clamp(static_cast<int>((p[0] - lo_[0]) / cell_), 0, nx_ - 1);
        cy = std::clamp(static_cast<int>((p[1] - lo_[1]) / cell_), 0, ny_ - 1);
      };
      int px, py;
      cellOf(a, px, py);
      for (int k = 1; k <= steps; ++k) {
        int qx, qy;
        cellOf(k == steps ? b : a + (b - a) * (static_cast<double>(k) / steps), qx, qy);
        for (int y = std::min(py, qy); y <= std::max(py, qy); ++y)
          for (int x = std::min(px, qx); x <= std::max(px, qx); ++x) {
            auto& v = cells_[static_cast<size_t>(y) * nx_ + x];
            if (v.empty() || v.back() != static_cast<int>(i)) v.push_back(static_cast<int>(i));
          }
        px = qx;
        py = qy;
      }
    }
  }
  /// Calls f(seg, distance, t) for every segment with a point within `radius` of p (and
  /// some a little further).
  template <class F>
  void visit(const Vec2d& p, double radius, F&& f) const {
    if (segs_.empty()) return;
    const int x0 = std::max(0, static_cast<int>(std::floor((p[0] - radius - lo_[0]) / cell_)));
    const int x1 = std::min(nx_ - 1, static_cast<int>(std::floor((p[0] + radius - lo_[0]) / cell_)));
    const int y0 = std::max(0, static_cast<int>(std::floor((p[1] - radius - lo_[1]) / cell_)));
    const int y1 = std::min(ny_ - 1, static_cast<int>(std::floor((p[1] + radius - lo_[1]) / cell_)));
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x)
        for (int i : cells_[static_cast<size_t>(y) * nx_ + x]) {
          // A segment crossing several scanned cells is visited once per cell.
          const Seg& s = segs_[i];
          const Vec2d d = s.b - s.a;
          const double l2 = d.sqrnorm();
          const double t = l2 > 0 ? std::clamp(((p - s.a) | d) / l2, 0.0, 1.0) : 0.0;
          const double dist = (p - (s.a + d * t)).norm();
          if (dist <= radius) f(s, dist, t);
        }
  }
  /// Calls f(seg, distance) for the segments around p, ring of cells after ring of cells
  /// outwards from p's cell, until done(d) says that segments not visited yet (all at
  /// distance >= d from p) no longer matter. Nearest-first order lets a search stop early.
  template <class F, class Done>
  void visitRings(const Vec2d& p, F&& f, Done&& done) const {
    if (segs_.empty()) return;
    const int cx = std::clamp(static_cast<int>(std::floor((p[0] - lo_[0]) / cell_)), 0, nx_ - 1);
    const int cy = std::clamp(static_cast<int>(std::floor((p[1] - lo_[1]) / cell_)), 0, ny_ - 1);
    auto scan = [&](int x, int y) {
      for (int i : cells_[static_cast<size_t>(y) * nx_ + x]) {
        const Seg& s = segs_[i];
        const Vec2d d = s.b - s.a;
        const double l2 = d.sqrnorm();
        const double t = l2 > 0 ? std::clamp(((p - s.a) | d) / l2, 0.0, 1.0) : 0.0;
        f(s, (p - (s.a + d * t)).norm());
      }
    };
    const int maxRing = std::max({cx, cy, nx_ - 1 - cx, ny_ - 1 - cy});
    for (int k = 0; k <= maxRing; ++k) {
      // A cell k rings out is at least (k - 1) cells from any point of (or beyond, when p
      // lies outside the grid) p's clamped cell.
      if (k > 0 && done((k - 1) * cell_)) return;
      for (int y = std::max(0, cy - k); y <= std::min(ny_ - 1, cy + k); ++y) {
        if (y == cy - k || y == cy + k) {
          for (int x = std::max(0, cx - k); x <= std::min(nx_ - 1, cx + k); ++x) scan(x, y);
        } else {
          if (cx - k >= 0) scan(cx - k, y);
          if (cx + k <= nx_ - 1) scan(cx + k, y);
        }
      }
    }
  }
  bool empty() const { return segs_.empty(); }

 private:
  std::vector<Seg> segs_;
  std::vector<std::vector<int>> cells_;
  Vec2d lo_{0, 0};
  double cell_ = 1;
  int nx_ = 0, ny_ = 0;
};

}  // namespace trueseams
