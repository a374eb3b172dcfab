#include "trueseams/stitch/stitch.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>

#include "trueseams/stitch/folded_stack.h"
#include "trueseams/util/units.h"

namespace trueseams {
namespace stitch {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string mm(double x) { return shortLength(x); }

/// The needle at one repeat of one row: where its row is, which way it goes through the
/// stack, and (overedge types) the raw edge and the block of layers that end there.
struct Frame {
  double sigma = 0;
  Vec3d base{0, 0, 0};       ///< the row's point at σ: (σ, μ_row, h of the axis)
  Vec3d axis{0, 0, 1};       ///< needle direction, unit; "top" is +axis
  Vec3d acrossDir{0, 1, 0};  ///< `across` of the table, unit, ⊥ axis
  bool acrossAxis = false;   ///< the needle goes across the seam (the crease of a pressed-open seam)
  bool edge = false;
  double edgeOffset = 0;     ///< distance from the row to the raw edge along acrossDir, mm
  double blockLo = -kInf, blockHi = kInf;  ///< the block's layers along the axis (s), mm
  /// Across a crease whose two sides turn to different heights (see frame()): the needle
  /// line was moved to where a line across meets both, and the threads interlock in the
  /// gap between the two sides' turns (placeRepeat).
  bool unevenCrease = false;
};

/// A thread point before it is attached: where, on which layer, and what it is.
struct Placed {
  Vec3d x{0, 0, 0};
  int mesh = -1, triangle = -1;
  ThreadPointKind kind = ThreadPointKind::Face;
  int face = 0;
  Vec3d column{0, 0, 0};  ///< base of its needle line (samples of a run interpolate it)
  Vec3d axis{0, 0, 1};
  double lift = 0;        ///< offset from the face beyond the thread's resting place, mm
  int pierce = -1;        ///< local pierce index (Puncture points)
  int repeat = kNoRepeat;  ///< the repeat along its row
};

/// A thread segment of a repeat, for the checks before it is sewn.
struct Segment {
  int thread = 0;
  Vec3d p, q;
  double s0 = 0, s1 = 0;  ///< arc length along its thread at both ends, mm
  bool pPuncture = false, qPuncture = false;
};

/// Thread segments sewn before, in order of their lowest x, to visit only those whose x
/// range meets a given one (a repeat's segments ask every earlier row's and seam's).
class SegmentsByX {
 public:
  void add(std::vector<Segment> more) {
    for (const Segment& s : more) widest_ = std::max(widest_, std::abs(s.q[0] - s.p[0]));
    segs_.insert(segs_.end(), more.begin(), more.end());
    std::stable_sort(segs_.begin(), segs_.end(), [](const Segment& a, const Segment& b) { return low(a) < low(b); });
  }
  /// Calls f on every segment whose x range meets [lo, hi] until f returns true.
  template <class F>
  bool any(double lo, double hi, F&& f) const {
    auto it = std::lower_bound(segs_.begin(), segs_.end(), lo - widest_,
                               [](const Segment& s, double x) { return low(s) < x; });
    for (; it != segs_.end() && low(*it) <= hi; ++it)
      if (std::max(it->p[0], it->q[0]) >= lo && f(*it)) return true;
    return false;
  }

 private:
  static double low(const Segment& s) { return std::min(s.p[0], s.q[0]); }
  std::vector<Segment> segs_;
  double widest_ = 0;
};

/// Distance between segments a0–a1 and b0–b1.
double segmentDistance(const Vec3d& a0, const Vec3d& a1, const Vec3d& b0, const Vec3d& b1) {
  const Vec3d d1 = a1 - a0, d2 = b1 - b0, r = a0 - b0;
  const double a = d1 | d1, e = d2 | d2, f = d2 | r;
  double s = 0, t = 0;
  if (a <= 1e-18 && e <= 1e-18) return r.norm();
  if (a <= 1e-18) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1 | r;
    if (e <= 1e-18) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1 | d2, den = a * e - b * b;
      s = den > 1e-18 ? std::clamp((b * f - c * e) / den, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0) {
        t = 0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1) {
        t = 1;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  return ((a0 + s * d1) - (b0 + t * d2)).norm();
}

/// Where the operations after one fold the fabric it sews: per global node, the operations
/// that captured it and its folded point there (CSR over nodes, operations ascending), to
/// find a repeat whose layers a later fold pulls apart.
class LaterFolds {
 public:
  LaterFolds(const fold::SewResult& sewing, const std::vector<FabricMesh>& fabric) : sewing_(sewing), fabric_(fabric) {
    const size_t nodes = sewing.nodeMesh.size();
    gid_.resize(fabric.size());
    for (size_t m = 0; m < fabric.size(); ++m) gid_[m].assign(fabric[m].positions.size(), -1);
    for (size_t g = 0; g < nodes; ++g) gid_[sewing.nodeMesh[g]][sewing.nodeLocal[g]] = static_cast<int>(g);
    start_.assign(nodes + 1, 0);
    for (const auto& op : sewing.operations)
      for (const auto& c : op.captured) ++start_[c.node + 1];
    for (size_t g = 0; g < nodes; ++g) start_[g + 1] += start_[g];
    at_.resize(start_[nodes]);
    std::vector<int> fill(start_.begin(), start_.end() - 1);
    halfRange_.assign(sewing.operations.size(), 0.0);
    for (size_t k = 0; k < sewing.operations.size(); ++k) {
      double lo = kInf, hi = -kInf;
      for (const auto& c : sewing.operations[k].captured) {
        const Vec3d x = foldedPoint(sewing.operations[k], c);
        at_[fill[c.node]++] = {static_cast<int>(k), x};
        lo = std::min(lo, x[0]);
        hi = std::max(hi, x[0]);
      }
      if (hi > lo) halfRange_[k] = 0.5 * (hi - lo);
    }
  }

  /// `anchor` where every operation after `after` that captured its triangle whole folded
  /// it, in that operation's seamline space: (operation, point), operations ascending.
  std::vector<std::pair<int, Vec3d>> points(const FabricAnchor& anchor, int after) const {
    std::vector<std::pair<int, Vec3d>> out;
    const auto& tri = fabric_[anchor.mesh].triangles[anchor.triangle];
    std::array<int, 3> g;
    for (int k = 0; k < 3; ++k)
      if ((g[k] = gid_[anchor.mesh][tri[k]]) < 0) return out;
    // The three corners' lists ascend by operation: walk them together.
    std::array<int, 3> i{{start_[g[0]], start_[g[1]], start_[g[2]]}};
    while (i[0] < start_[g[0] + 1] && i[1] < start_[g[1] + 1] && i[2] < start_[g[2] + 1]) {
      const int op = std::max({at_[i[0]].first, at_[i[1]].first, at_[i[2]].first});
      bool all = true;
      for (int k = 0; k < 3; ++k) {
        while (i[k] < start_[g[k] + 1] && at_[i[k]].first < op) ++i[k];
        all = all && i[k] < start_[g[k] + 1] && at_[i[k]].first == op;
      }
      if (!all) continue;
      if (op > after) {
        const Vec3d &p0 = at_[i[0]].second, &p1 = at_[i[1]].second, &p2 = at_[i[2]].second;
        // The seamline frame is mirrored: the right side is −rightNormal (folded_stack.h).
        out.push_back({op, anchor.bary[0] * p0 + anchor.bary[1] * p1 + anchor.bary[2] * p2 - anchor.offset * rightNormal(p0, p1, p2)});
      }
      for (int k = 0; k < 3; ++k) ++i[k];
    }
    return out;
  }

  /// Half the σ range of operation `op`'s captured nodes: two points farther apart lie
  /// either side of a cyclic side's closing point (FoldedStack::spansJoin).
  double halfRange(int op) const { return halfRange_[op]; }

 private:
  const fold::SewResult& sewing_;
  const std::vector<FabricMesh>& fabric_;
  std::vector<std::vector<int>> gid_;
  std::vector<int> start_;
  std::vector<std::pair<int, Vec3d>> at_;
  std::vector<double> halfRange_;
};

struct AnchorValues {
  double along = 0, across = 0, lift = 0, beyond = 0;
};

class OperationStitcher {
 public:
  OperationStitcher(const fold::SewnOperation& op, const FoldedStack& stack, const std::vector<FabricMesh>& fabric,
                    double thinnest, double thread, double spacing, double resolution)
      : op_(op), stack_(stack), fabric_(fabric), t_(thinnest), d_(thread), spacing_(spacing), res_(resolution) {}

  /// σ on side A -> (segment, α) on side A (α leaves [0, 1] past the ends).
  seamline::SeamlineCoordinates onSideA(double sigma) const {
    const auto& a = op_.seamline.sides[0];
    const int K = a.segments();
    int seg = static_cast<int>(std::upper_bound(a.arcStart.begin(), a.arcStart.begin() + K, sigma) - a.arcStart.begin()) - 1;
    seg = std::clamp(seg, 0, K - 1);
    const double len = a.segmentLength(seg);
    return {seg, len > 0 ? (sigma - a.arcStart[seg]) / len : 0.0, 0.0};
  }

  /// The needle rows at σ (common-frame μ): the seam type's rows for the plates there.
  std::vector<double> rowsAt(double sigma) const {
    fold::ProfileInputs in = op_.base;
    const auto at = onSideA(sigma);
    in.plate[0] = op_.heightmaps[0].at(op_.seamline.sides[0].arcLength(at.segment, at.alpha));
    if (op_.seamline.sideCount == 2) {
      const auto p = op_.seamline.partner(0, at);
      in.plate[1] = op_.heightmaps[1].at(op_.seamline.sides[1].arcLength(p.segment, p.alpha));
    }
    return fold::evaluateRows(*op_.profile, *op_.variation, in);
  }

  /// The block's layers on the needle line through `base` (all of them but for an overedge
  /// type); `all`, if given, gets every layer.
  std::vector<LayerCrossing> column(const Frame& f, const Vec3d& base, std::vector<LayerCrossing>* all = nullptr) const {
    std::vector<LayerCrossing> layers = stack_.cast(base, f.axis);
    if (all) *all = layers;
    if (!f.edge) return layers;
    const double m = 0.5 * t_;
    std::vector<LayerCrossing> block;
    for (const auto& l : layers)
      if (l.s >= f.blockLo - m && l.s <= f.blockHi + m) block.push_back(l);
    return block;
  }

  /// True when the fabric at `c` lies within `reach` mm (pattern space of its mesh) of the
  /// mesh's cut outline: a raw edge, not a fold.
  bool atCutEdge(const LayerCrossing& c, double reach) {
    auto& edges = boundary(c.mesh);
    const auto& m = fabric_[c.mesh];
    const auto& t = m.triangles[c.triangle];
    const Vec2d p = c.bary[0] * m.positions[t[0]] + c.bary[1] * m.positions[t[1]] + c.bary[2] * m.positions[t[2]];
    for (const auto& e : edges) {
      const Vec2d a = m.positions[e.first], b = m.positions[e.second], ab = b - a;
      const double l2 = ab.sqrnorm();
      const double u = l2 > 0 ? std::clamp(((p - a) | ab) / l2, 0.0, 1.0) : 0.0;
      if ((p - (a + u * ab)).norm() <= reach) return true;
    }
    return false;
  }

  /// The needle frame at σ for row μ; false (with `why`) when the needle finds no fabric
  /// there, or an overedge type no raw edge within `reach`. `halfWidth`: how far the
  /// table's anchors lie across the needle line at most, mm.
  bool frame(double sigma, double mu, bool wrapsEdge, double reach, double halfWidth, Frame& f, std::string& why) {
    f = Frame{};
    f.sigma = sigma;
    f.base = Vec3d(sigma, mu, 0);
    std::vector<LayerCrossing> layers = stack_.cast(f.base, f.axis);
    if (layers.empty()) {
      // No layer under the row: the row is a crease the fabric turns around (a pressed-open
      // seam, whose stitches were sewn before it was opened): the needle goes across it, at
      // the height of the fabric nearest to the row.
      double h = 0;
      if (!stack_.creaseHeight(sigma, mu, std::max(res_, 1.0), t_, h)) {
        why = "no fabric under the needle";
        return false;
      }
      f.base = Vec3d(sigma, mu, h);
      f.axis = Vec3d(0, -1, 0);  // "top" is side A's side of the crease
      f.acrossDir = Vec3d(0, 0, 1);
      f.acrossAxis = true;
      layers = stack_.cast(f.base, f.axis);
      // The nearest fabric's middle height is both sides' turns' when they are alike. Where
      // an earlier seam's allowances turn inside one side (an armhole over the side seam:
      // the body and its side allowance turn together, 1.8 mm high, the sleeve alone,
      // 0.65 mm) the needle line, or the table's columns `halfWidth` across it, miss the
      // lower turn there: then they go through the middle of the heights where a line
      // across meets both sides.
      auto meetsBoth = [&](double hh) {
        const auto L = stack_.cast(Vec3d(sigma, mu, hh), f.axis);
        return !L.empty() && L.front().s < 0 && L.back().s > 0;
      };
      std::array<Vec2d, 2> span;
      if (!(meetsBoth(h) && meetsBoth(h - halfWidth) && meetsBoth(h + halfWidth)) &&
          stack_.creaseSpans(sigma, mu, std::max(res_, 1.0), t_, span)) {
        const double lo = std::min(span[0][0], span[1][0]), hi = std::max(span[0][1], span[1][1]);
        const int steps = 48;
        const double dh = (hi - lo) / steps;
        // The longest run of heights, `dh` apart, whose lines meet both sides.
        int bestFirst = -1, bestCount = 0, first = -1;
        for (int j = 0; j <= steps + 1; ++j) {
          const bool ok = j <= steps && dh > 0 && meetsBoth(lo + j * dh);
          if (ok && first < 0) first = j;
          if (!ok && first >= 0) {
            if (j - first > bestCount) bestFirst = first, bestCount = j - first;
            first = -1;
          }
        }
        if (bestCount > 0) {
          f.base[2] = lo + (bestFirst + 0.5 * (bestCount - 1)) * dh;
          f.unevenCrease = true;
          layers = stack_.cast(f.base, f.axis);
        }
      }
      if (layers.empty()) {
        why = "no fabric under the needle";
        return false;
      }
    }
    if (!wrapsEdge) return true;
    if (f.acrossAxis) {
      why = "an overedge stitch needs a raw edge beside the needle, and the row is a crease";
      return false;
    }
    // The nearest raw edge: step away from the row on both sides until layers the needle
    // crosses end at their cut outline (§8 sews the layers there; the threads wrap them).
    const double step = std::min(0.25, 0.25 * res_);
    const double tol = 0.5 * t_;
    double best = kInf;
    for (int dir : {1, -1}) {
      for (double x = step; x <= reach && x < best; x += step) {
        const auto col = stack_.cast(f.base + dir * x * Vec3d(0, 1, 0), f.axis);
        std::vector<int> ended;
        for (size_t i = 0; i < layers.size(); ++i) {
          bool found = false;
          for (const auto& c : col) found = found || std::abs(c.s - layers[i].s) < tol;
          if (!found) ended.push_back(static_cast<int>(i));
        }
        if (ended.empty()) continue;
        const int n = static_cast<int>(layers.size()), k = static_cast<int>(ended.size());
        const bool top = ended.front() == n - k, bottom = ended.back() == k - 1;
        bool raw = top || bottom;
        if (raw) {
          // Where they end, they end at their cut outline.
          const auto in = stack_.cast(f.base + dir * (x - step) * Vec3d(0, 1, 0), f.axis);
          for (int i : ended) {
            bool cut = false;
            for (const auto& c : in)
              if (std::abs(c.s - layers[i].s) < tol && atCutEdge(c, step + 2 * res_)) cut = true;
            raw = raw && cut;
          }
        }
        if (!raw) continue;  // a fold or a sandwiched end: look further
        best = x;
        f.edge = true;
        f.edgeOffset = x - 0.5 * step;
        f.acrossDir = Vec3d(0, dir, 0);
        f.blockLo = layers[ended.front()].s;
        f.blockHi = layers[ended.back()].s;
        if (top && k < n) {
          // Layers go on over the block: turn the needle over, so that the table's top face
          // is the covered one (its threads lie flat there) and its loops hang free below.
          f.axis = -f.axis;
          f.blockLo = -layers[ended.back()].s;
          f.blockHi = -layers[ended.front()].s;
        }
        break;
      }
    }
    if (!f.edge) {
      why = "no raw edge within " + mm(reach) + " mm of the needle";
      return false;
    }
    return true;
  }

  /// The needle lines of one repeat: per thread, per anchor, where it is and the block's
  /// layers under it; and the free planes loops hang from.
  struct RepeatColumns {
    std::vector<std::vector<Vec3d>> base;
    std::vector<std::vector<std::vector<LayerCrossing>>> layers;
    /// Per thread, per anchor: the nearest layer outside the block above its top and below
    /// its bottom (±infinity for none): a thread on a covered face stays below halfway to it.
    std::vector<std::vector<std::pair<double, double>>> cover;
    /// Loops hang off the repeat's outermost faces (the top of its highest layer, the
    /// bottom of its lowest), so that the loops of one repeat, and the threads through
    /// them, keep their shape where the stack changes under them.
    double freeTop = -kInf, freeBottom = kInf;
    /// Across an uneven crease: the layers on the needle line itself, in whose gap the
    /// repeat's threads interlock (the lines across it meet the turns at other depths where
    /// one side turns more layers than the other).
    std::vector<LayerCrossing> needleLine;
  };

  /// The columns of every anchor of one repeat. False (with `why`) when one finds no fabric.
  bool columns(const StitchPattern& pat, const std::vector<std::vector<AnchorValues>>& av, const Frame& f,
               RepeatColumns& rc, std::string& why) const {
    const double step = std::min(0.25, 0.25 * res_);
    rc = RepeatColumns{};
    rc.base.resize(pat.threads.size());
    rc.layers.resize(pat.threads.size());
    rc.cover.resize(pat.threads.size());
    if (f.unevenCrease) rc.needleLine = column(f, f.base);
    for (size_t k = 0; k < pat.threads.size(); ++k) {
      const auto& path = pat.threads[k].path;
      for (size_t i = 0; i < path.size(); ++i) {
        const AnchorValues& v = av[k][i];
        const Vec3d alongV(v.along, 0, 0);
        std::vector<LayerCrossing> L, all;
        if (path[i].kind == AnchorKind::Edge) {
          rc.base[k].push_back(f.base + alongV + (f.edgeOffset + v.beyond) * f.acrossDir);
          L = column(f, f.base + alongV + (f.edgeOffset - 0.5 * step) * f.acrossDir, &all);
        } else {
          rc.base[k].push_back(f.base + alongV + v.across * f.acrossDir);
          L = column(f, rc.base[k].back(), &all);
        }
        std::pair<double, double> cover{kInf, -kInf};
        if (!L.empty())
          for (const auto& l : all) {
            if (l.s > L.back().s + 0.1 * t_) cover.first = std::min(cover.first, l.s);
            if (l.s < L.front().s - 0.1 * t_) cover.second = std::max(cover.second, l.s);
          }
        rc.cover[k].push_back(cover);
        if (L.empty()) {
          why = "no fabric under " + path[i].jsonPath;
          return false;
        }
        rc.freeTop = std::max(rc.freeTop, L.back().s + 0.5 * L.back().thickness);
        rc.freeBottom = std::min(rc.freeBottom, L.front().s - 0.5 * L.front().thickness);
        rc.layers[k].push_back(std::move(L));
      }
    }
    return true;
  }

  /// One repeat of thread `k`: its points, in order, on the columns `rc`.
  void placeRepeat(const ThreadPattern& tp, const std::vector<AnchorValues>& av, const Frame& f, const RepeatColumns& rc,
                   size_t k, std::vector<Placed>& out, int& pierces) const {
    const int n = static_cast<int>(tp.path.size());
    std::vector<double> s(n, 0);
    std::vector<LayerCrossing> ref(n);
    const auto& col = rc.base[k];
    const double rest = 0.5 * d_;
    // Heights of the thread on a face: the layer's surface plus the thread's radius (§8:
    // threads lie on the fabric), plus the anchor's lift.
    auto onTop = [&](const LayerCrossing& l, double lift) { return l.s + 0.5 * l.thickness + rest + lift; };
    auto onBottom = [&](const LayerCrossing& l, double lift) { return l.s - 0.5 * l.thickness - rest - lift; };
    for (int i = 0; i < n; ++i) {
      const StitchAnchor& a = tp.path[i];
      const double lift = av[i].lift;
      const auto& L = rc.layers[k][i];
      const LayerCrossing &top = L.back(), &bot = L.front();
      switch (a.kind) {
        case AnchorKind::Top:
          s[i] = onTop(top, lift);
          ref[i] = top;
          break;
        case AnchorKind::Bottom:
          s[i] = onBottom(bot, lift);
          ref[i] = bot;
          break;
        case AnchorKind::Loop:
          s[i] = a.level == AnchorLevel::Top ? rc.freeTop + rest + lift : rc.freeBottom - rest - lift;
          ref[i] = a.level == AnchorLevel::Top ? top : bot;
          break;
        case AnchorKind::Interlock: {
          // Between the two middle layers (§8: "when two or more threads interlock"); under a
          // single layer, just beneath it. Across an uneven crease the plies meet in its
          // gap, between the two sides' turns (side B's at s < 0), however many layers each
          // side turns: at the gap's middle on the needle line, or on the anchor's own line
          // where that middle lies outside the gap there (a turn slants across the crease).
          auto gap = [](const std::vector<LayerCrossing>& X) {
            int k = 0;
            while (k < static_cast<int>(X.size()) && X[k].s < 0) ++k;
            return k > 0 && k < static_cast<int>(X.size()) ? k : -1;
          };
          const std::vector<LayerCrossing>* M = &L;
          int u = static_cast<int>(L.size()) - static_cast<int>(L.size()) / 2;  // first layer of the upper half
          if (f.unevenCrease) {
            const int g = gap(rc.needleLine), own = gap(L);
            if (g > 0) {
              const double mid = 0.5 * (rc.needleLine[g - 1].s + rc.needleLine[g].s);
              if (own < 0 || (mid + lift > L[own - 1].s && mid + lift < L[own].s)) M = &rc.needleLine, u = g;
              else u = own;
            } else if (own > 0) {
              u = own;
            }
          }
          const int m = static_cast<int>(M->size());
          s[i] = m >= 2 ? 0.5 * ((*M)[u - 1].s + (*M)[u].s) + lift : onBottom(bot, 0) + lift;
          ref[i] = m >= 2 ? (*M)[u] : bot;
          break;
        }
        case AnchorKind::Edge:
          s[i] = a.level == AnchorLevel::Top      ? onTop(top, lift)
                 : a.level == AnchorLevel::Bottom ? onBottom(bot, lift)
                                                  : 0.5 * (top.s + bot.s) + lift;
          ref[i] = a.level == AnchorLevel::Bottom ? bot : top;
          break;
        case AnchorKind::Pierce:
          break;
      }
      // A face the block shares with fabric beyond it (an overedge block under the piece it
      // was pressed against): the thread stays on the block's side of the gap.
      const auto& [above, below] = rc.cover[k][i];
      s[i] = std::min(s[i], 0.5 * (top.s + above));
      s[i] = std::max(s[i], 0.5 * (bot.s + below));
    }
    for (int i = 0; i < n; ++i) {
      const StitchAnchor& a = tp.path[i];
      if (a.kind == AnchorKind::Pierce) {
        // A stitch node on every layer between where the thread comes from and where it goes.
        const double from = s[i - 1], to = s[i + 1];
        std::vector<LayerCrossing> crossed;
        for (const auto& l : rc.layers[k][i])
          if (l.s > std::min(from, to) && l.s < std::max(from, to)) crossed.push_back(l);
        if (from > to) std::reverse(crossed.begin(), crossed.end());
        const int id = pierces++;
        for (const auto& l : crossed) {
          Placed p;
          p.x = col[i] + l.s * f.axis;
          p.mesh = l.mesh;
          p.triangle = l.triangle;
          p.kind = ThreadPointKind::Puncture;
          p.column = col[i];
          p.axis = f.axis;
          p.pierce = id;
          out.push_back(p);
        }
        if (crossed.empty()) {
          // Nothing between (a single layer's interlock sits under it): the pierce still
          // counts, with no stitch node.
          Placed marker;
          marker.kind = ThreadPointKind::Puncture;
          marker.pierce = id;
          out.push_back(marker);
        }
        continue;
      }
      Placed p;
      p.x = col[i] + s[i] * f.axis;
      p.mesh = ref[i].mesh;
      p.triangle = ref[i].triangle;
      p.kind = a.kind == AnchorKind::Interlock ? ThreadPointKind::Interlock
               : a.kind == AnchorKind::Loop    ? ThreadPointKind::Loop
               : a.kind == AnchorKind::Edge    ? ThreadPointKind::Edge
                                               : ThreadPointKind::Face;
      // Faces a run follows: loops hang free (their runs are straight), edges wrap.
      p.face = a.kind == AnchorKind::Top ? 1 : a.kind == AnchorKind::Bottom ? -1 : 0;
      p.column = col[i];
      p.axis = f.axis;
      p.lift = av[i].lift;
      out.push_back(p);
    }
  }

  /// Points of a run along a face between p and q (exclusive): the thread follows the face's
  /// layer, so that later folds carry it with the fabric instead of cutting through it.
  void run(const Frame& f, const Placed& p, const Placed& q, std::vector<Placed>& out) const {
    if (p.face == 0 || p.face != q.face || (p.axis - q.axis).norm() > 1e-12) return;
    const double dist = (q.column - p.column).norm();
    const int n = static_cast<int>(std::ceil(dist / spacing_));
    for (int j = 1; j < n; ++j) {
      const double u = static_cast<double>(j) / n;
      const Vec3d cb = (1 - u) * p.column + u * q.column;
      const auto L = column(f, cb);
      if (L.empty()) continue;
      const LayerCrossing& l = p.face > 0 ? L.back() : L.front();
      const double lift = (1 - u) * p.lift + u * q.lift;
      const double s = p.face > 0 ? l.s + 0.5 * l.thickness + 0.5 * d_ + lift : l.s - 0.5 * l.thickness - 0.5 * d_ - lift;
      Placed x;
      x.x = cb + s * p.axis;
      x.mesh = l.mesh;
      x.triangle = l.triangle;
      x.kind = ThreadPointKind::Face;
      x.face = p.face;
      x.column = cb;
      x.axis = p.axis;
      x.lift = lift;
      out.push_back(x);
    }
  }

  /// Why the segments of a repeat cannot be sewn, or "": a segment meets fabric away from
  /// its stitch nodes, or two come closer than a thread's thickness (segments of one
  /// thread less than two thicknesses apart along it are neighbours, not a crossing).
  std::string conflict(const std::vector<Segment>& segs, const std::vector<Segment>& before) const {
    return conflict(segs, before, {});
  }

  /// The same, also against `earlier`: the threads of earlier operations where this
  /// operation's fold put them (earlierThreads).
  std::string conflict(const std::vector<Segment>& segs, const std::vector<Segment>& before,
                       const SegmentsByX& earlier) const {
    const double tol = 1e-3;
    for (const auto& sg : segs) {
      const double len = (sg.q - sg.p).norm();
      for (double u : stack_.segmentHits(sg.p, sg.q)) {
        if (sg.pPuncture && u * len < tol) continue;
        if (sg.qPuncture && (1 - u) * len < tol) continue;
        return "a thread would cross fabric at (" + mm(sg.p[0] + u * (sg.q[0] - sg.p[0])) + ", " +
               mm(sg.p[1] + u * (sg.q[1] - sg.p[1])) + ") of the seamline space";
      }
    }
    auto touch = [&](const Segment& a, const Segment& b) {
      if (a.thread == b.thread && (std::abs(b.s0 - a.s1) < 2 * d_ || std::abs(a.s0 - b.s1) < 2 * d_ ||
                                   (a.s0 < b.s1 + 2 * d_ && b.s0 < a.s1 + 2 * d_)))
        return false;
      return segmentDistance(a.p, a.q, b.p, b.q) < d_ * (1 - 1e-6);
    };
    for (size_t i = 0; i < segs.size(); ++i) {
      for (size_t j = i + 1; j < segs.size(); ++j)
        if (touch(segs[i], segs[j]))
          return "two threads would touch near (" + mm(segs[i].p[0]) + ", " + mm(segs[i].p[1]) + ")";
      for (const auto& b : before)
        if (touch(segs[i], b)) return "it would touch the repeat before near (" + mm(segs[i].p[0]) + ", " + mm(segs[i].p[1]) + ")";
      const double lo = std::min(segs[i].p[0], segs[i].q[0]) - d_, hi = std::max(segs[i].p[0], segs[i].q[0]) + d_;
      if (earlier.any(lo, hi, [&](const Segment& b) { return touch(segs[i], b); }))
        return "it would touch an earlier seam's or row's thread near (" + mm(segs[i].p[0]) + ", " + mm(segs[i].p[1]) + ")";
    }
    return "";
  }

  /// The segments of `threads` (earlier operations') whose points lie on fabric this
  /// operation's stack holds, at their place in its folded frame: a needle here must not
  /// go through them (it slips by; the repeat is not sewn).
  std::vector<Segment> earlierThreads(const std::vector<Thread>& threads) const {
    std::vector<Segment> out;
    for (size_t t = 0; t < threads.size(); ++t) {
      bool havePrev = false;
      Vec3d prev;
      for (const auto& p : threads[t].points) {
        Vec3d a, b, c;
        if (!stack_.corners(p.anchor.mesh, p.anchor.triangle, a, b, c)) {
          havePrev = false;
          continue;
        }
        // The seamline frame is mirrored: the right side is −rightNormal (folded_stack.h).
        const Vec3d x = p.anchor.bary[0] * a + p.anchor.bary[1] * b + p.anchor.bary[2] * c - p.anchor.offset * rightNormal(a, b, c);
        // Joined across a cyclic side's closing point, the segment would span the whole
        // seam and touch every repeat.
        if (havePrev && !stack_.spansJoin(prev[0], x[0])) out.push_back({-1 - static_cast<int>(t), prev, x, 0, 0, false, false});
        prev = x;
        havePrev = true;
      }
    }
    return out;
  }

  ThreadPoint attach(const Placed& p) const {
    ThreadPoint t;
    Vec3d a, b, c;
    const bool ok = stack_.corners(p.mesh, p.triangle, a, b, c);
    (void)ok;  // every crossing is on a triangle of the stack
    t.anchor = anchorOn(p.mesh, p.triangle, a, b, c, p.x, true);
    if (p.kind == ThreadPointKind::Puncture) t.anchor.offset = 0;  // on the layer itself
    t.kind = p.kind;
    t.face = p.face;
    t.seam = p.x;
    return t;
  }

 private:
  const std::vector<std::pair<int, int>>& boundary(int mesh) {
    auto it = boundary_.find(mesh);
    if (it != boundary_.end()) return it->second;
    std::map<std::pair<int, int>, int> count;
    for (const auto& t : fabric_[mesh].triangles)
      for (int e = 0; e < 3; ++e) {
        int a = t[e], b = t[(e + 1) % 3];
        if (a > b) std::swap(a, b);
        ++count[{a, b}];
      }
    auto& edges = boundary_[mesh];
    for (const auto& [e, n] : count)
      if (n == 1) edges.push_back(e);
    return edges;
  }

  const fold::SewnOperation& op_;
  const FoldedStack& stack_;
  const std::vector<FabricMesh>& fabric_;
  double t_, d_, spacing_, res_;
  std::map<int, std::vector<std::pair<int, int>>> boundary_;
};

}  // namespace

StitchResult stitchGarment(const Garment& garment, const ResolvedPlan& plan, const std::vector<Fabric>& fabrics,
                           const fold::SewResult& sewing, const std::vector<FabricMesh>& fabric, double resolution,
                           const StitchOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  StitchResult out;
  const Catalog& cat = options.catalog ? *options.catalog : defaultCatalog();
  std::vector<double> thickness(fabric.size(), 0.5);
  for (size_t m = 0; m < fabric.size(); ++m) {
    const int piece = fabric[m].piece >= 0 ? fabric[m].piece : static_cast<int>(m);
    const int fi = std::clamp(garment.pieces[piece].fabric, 0, static_cast<int>(fabrics.size()) - 1);
    thickness[m] = fabrics[fi].thickness;
  }
  const double spacing = options.sampleSpacing > 0 ? options.sampleSpacing : 0.2 * resolution;
  const LaterFolds later(sewing, fabric);
  for (size_t oi = 0; oi < sewing.operations.size(); ++oi) {
    reportProgress(options.onProgress, "stitching", oi, sewing.operations.size());  // oi done
    const auto ts = std::chrono::steady_clock::now();
    const fold::SewnOperation& op = sewing.operations[oi];
    const Operation& pop = plan.operations[op.operation].op;
    if (pop.kind == OperationKind::PieceFold || pop.stitchType == 0) continue;
    OperationStitching fig;
    fig.operation = static_cast<int>(oi);
    fig.stitchType = pop.stitchType;
    const StitchTypeInfo* st = cat.findStitchType(pop.stitchType);
    if (!st) {
      out.status = Status::failure(ExitCode::BadInput, pop.jsonPath + "/stitch: unknown ISO 4915 stitch type " +
                                                           std::to_string(pop.stitchType));
      return out;
    }
    if (!st->pattern) {
      fig.warnings.push_back(pop.jsonPath + " (" + op.name + "): stitch type " + std::to_string(st->code) +
                             " has no thread paths in its table: no threads built");
      out.operations.push_back(fig);
      continue;
    }
    const StitchPattern& pat = *st->pattern;
    const double L = pop.stitchLength;
    const double d = stitchThreadDiameter(pop, cat);
    fig.stitchLength = L;
    fig.threadThickness = d;
    const std::vector<double> vals = pat.values(L, d, op.base.thickness);
    const double repeat = pat.repeat.evaluate(vals.data());
    const double reach = pat.wrapsEdge ? pat.reach.evaluate(vals.data()) : 0.0;
    std::vector<std::vector<AnchorValues>> av(pat.threads.size());
    for (size_t k = 0; k < pat.threads.size(); ++k)
      for (const auto& a : pat.threads[k].path)
        av[k].push_back({a.along.evaluate(vals.data()), a.across.evaluate(vals.data()), a.lift.evaluate(vals.data()),
                         a.beyond.evaluate(vals.data())});
    double halfWidth = 0;  // the table's widest reach across the needle line
    for (const auto& a : av)
      for (const auto& v : a) halfWidth = std::max(halfWidth, std::abs(v.across));
    if (!(repeat > 0) || !std::isfinite(repeat)) {
      out.status = Status::failure(ExitCode::BadInput, pop.jsonPath + ": stitch type " + std::to_string(st->code) +
                                                           ": its repeat is not > 0 mm for this stitch length");
      return out;
    }
    FoldedStack stack(sewing, op, fabric, thickness, std::max(resolution, repeat));
    const size_t firstPierce = out.pierces.size();
    OperationStitcher sewer(op, stack, fabric, op.base.thickness, d, spacing, resolution);
    SegmentsByX earlier;
    earlier.add(sewer.earlierThreads(out.threads));
    const auto& sideA = op.seamline.sides[0];
    const double length = sideA.length();
    // Repeats centred on the seamline, half a repeat or more from its ends (the anchors of a
    // repeat reach a little past it).
    const int n = std::max(1, static_cast<int>(std::floor(length / repeat)) - 1);
    const double sigma0 = 0.5 * (length - n * repeat);
    // A machine of several needles sews a seam's rows in one pass, centred between them.
    auto rowsAt = [&](double sigma) {
      std::vector<double> rows = sewer.rowsAt(sigma);
      if (st->needles > 1 && rows.size() > 1) {
        double mean = 0;
        for (double m : rows) mean += m / rows.size();
        rows = {mean};
      }
      return rows;
    };
    fig.rows = rowsAt(0.5 * length);
    const int rows = static_cast<int>(fig.rows.size());
    const int kLo = options.toCutEdges ? -static_cast<int>(std::ceil(sideA.extendBefore / repeat)) : 0;
    const int kHi = options.toCutEdges ? n + static_cast<int>(std::ceil(sideA.extendAfter / repeat)) : n;
    for (int r = 0; r < rows; ++r) {
      const size_t rowFirstThread = out.threads.size();
      const int sewnBefore = fig.repeats, skippedBefore = fig.skipped;
      const size_t warningsBefore = fig.warnings.size();
      std::string firstWhy;
      // Frames of every repeat; outside the seamline only those the needle reaches from it
      // without a gap (the cut edge ends a seam).
      std::vector<Frame> frames(kHi - kLo);
      std::vector<char> valid(kHi - kLo, 0);
      std::vector<std::string> why(kHi - kLo);
      for (int k = kLo; k < kHi; ++k) {
        const double sigma = sigma0 + k * repeat;
        const std::vector<double> mus = rowsAt(sigma);
        if (r >= static_cast<int>(mus.size())) continue;
        valid[k - kLo] = sewer.frame(sigma, mus[r], pat.wrapsEdge, reach, halfWidth, frames[k - kLo], why[k - kLo]);
      }
      for (int k = -1; k >= kLo; --k)
        if (!valid[k - kLo] || !valid[k + 1 - kLo]) valid[k - kLo] = 0;
      for (int k = n; k < kHi; ++k)
        if (!valid[k - kLo] || !valid[k - 1 - kLo]) valid[k - kLo] = 0;
      std::vector<std::vector<Placed>> current(pat.threads.size());

      std::vector<Frame> lastFrame(pat.threads.size());
      int pierceCounter = 0;
      std::vector<int> pierceRepeat;  // per local pierce: its repeat
      std::vector<Segment> lastSegs;  // the segments of the repeat sewn last
      std::vector<double> arcEnd(pat.threads.size(), 0.0);  // arc length of each thread so far
      auto flush = [&](size_t k) {
        std::vector<Placed>& pts = current[k];
        size_t real = 0;
        for (const auto& p : pts) real += p.mesh >= 0;
        if (real >= 2) {
          Thread th;
          th.operation = static_cast<int>(oi);
          th.row = r;
          th.name = pat.threads[k].name;
          th.colour = pop.threadColour ? *pop.threadColour : pat.threads[k].colour;
          th.thickness = d;
          double thinnest = kInf;
          for (const auto& p : pts)
            if (p.mesh >= 0) thinnest = std::min(thinnest, thickness[p.mesh]);
          th.layerThickness = std::isfinite(thinnest) ? thinnest : 0;
          const int ti = static_cast<int>(out.threads.size());
          std::map<int, int> pierceIndex;
          for (const auto& p : pts) {
            if (p.kind == ThreadPointKind::Puncture && !pierceIndex.count(p.pierce)) {
              Pierce pc;
              pc.thread = ti;
              pc.repeat = pierceRepeat[p.pierce];
              pc.base = p.column;
              pc.axis = p.axis;
              pc.first = static_cast<int>(th.points.size()) - 1;
              pierceIndex[p.pierce] = static_cast<int>(out.pierces.size());
              out.pierces.push_back(pc);
            }
            if (p.mesh < 0) continue;  // an empty pierce
            ThreadPoint tp = sewer.attach(p);
            tp.repeat = p.repeat;
            if (p.kind == ThreadPointKind::Puncture) {
              tp.pierce = pierceIndex[p.pierce];
              ++out.pierces[tp.pierce].layers;
              ++fig.stitchNodes;
            }
            th.points.push_back(tp);
          }
          fig.threadPoints += static_cast<int>(th.points.size());
          out.threads.push_back(std::move(th));
        }
        pts.clear();
      };
      // Why a repeat's threads would not hold together through a later operation, or "": a
      // later fold pulls two consecutive points of a thread more than twice as far apart as
      // sewn and two resolutions further (the layers it joins turned about other creases:
      // the shirt's side seam sewn into the armhole allowance, whose front and back corners
      // the armhole folds 7.5 and 3 mm from their seamlines, where the front and back
      // armholes leave the side seam at 129° and 160°; the bobbin spanned 6-15 mm).
      auto laterTear = [&](const std::vector<std::vector<Placed>>& add) -> std::string {
        for (size_t tk = 0; tk < add.size(); ++tk) {
          const Placed* prev = nullptr;
          std::vector<std::pair<int, Vec3d>> before;
          auto step = [&](const Placed& q) -> std::string {
            if (q.mesh < 0) return "";
            std::vector<std::pair<int, Vec3d>> now = later.points(sewer.attach(q).anchor, static_cast<int>(oi));
            if (prev) {
              const double sewn = (q.x - prev->x).norm();
              for (const auto& [j, pb] : now)
                for (const auto& [i, pa] : before) {
                  if (i != j || std::abs(pb[0] - pa[0]) > later.halfRange(j)) continue;
                  const double apart = (pb - pa).norm();
                  if (apart > 2 * sewn + 2 * resolution)
                    return sewing.operations[j].name + ", sewn later, would pull its layers " + mm(apart) + " mm apart";
                }
            }
            prev = &q;
            before = std::move(now);
            return "";
          };
          if (!current[tk].empty()) step(current[tk].back());
          for (const auto& q : add[tk])
            if (std::string why = step(q); !why.empty()) return why;
        }
        return "";
      };
      for (int k = kLo; k < kHi; ++k) {
        const int i = k - kLo;
        bool ok = valid[i];
        std::vector<std::vector<Placed>> rep(pat.threads.size());
        std::string reason = why[i];
        int placedPierces = 0;
        OperationStitcher::RepeatColumns rc;
        if (ok) ok = sewer.columns(pat, av, frames[i], rc, reason);
        for (size_t tk = 0; tk < pat.threads.size() && ok; ++tk)
          sewer.placeRepeat(pat.threads[tk], av[tk], frames[i], rc, tk, rep[tk], placedPierces);
        // A repeat not sewn breaks the row's threads there; on the seamline it is counted
        // (past its ends the row just stops at the cut edge).
        auto skip = [&](const std::string& why) {
          if (k >= 0 && k < n) {
            ++fig.skipped;
            if (firstWhy.empty()) firstWhy = why;
            if (fig.warnings.size() < 3u)
              fig.warnings.push_back(pop.jsonPath + " (" + op.name + "): stitch " + std::to_string(st->code) + ", row " +
                                     std::to_string(r) + ": a repeat at " + mm(sigma0 + k * repeat) +
                                     " mm along the seamline not sewn: " + why);
          }
          for (size_t tk = 0; tk < pat.threads.size(); ++tk) flush(tk);
          lastSegs.clear();
          std::fill(arcEnd.begin(), arcEnd.end(), 0.0);
        };
        if (!ok) {
          skip(reason);
          continue;
        }
        // The repeat's points with the runs along faces, joined to what the row has so far.
        std::vector<std::vector<Placed>> add(pat.threads.size());
        for (size_t tk = 0; tk < pat.threads.size(); ++tk) {
          for (auto& p : rep[tk])
            if (p.pierce >= 0) p.pierce += pierceCounter;
          if (!current[tk].empty() && !rep[tk].empty()) sewer.run(frames[i], current[tk].back(), rep[tk].front(), add[tk]);
          for (size_t j = 0; j < rep[tk].size(); ++j) {
            if (j > 0) sewer.run(frames[i], rep[tk][j - 1], rep[tk][j], add[tk]);
            add[tk].push_back(rep[tk][j]);
          }
        }
        // Sewn only if its threads cross fabric nowhere but at their stitch nodes, and keep a
        // thread apart from each other and from the repeat before (checked here, in the
        // folded frame, where the stack is exact).
        std::vector<Segment> segs;
        for (size_t tk = 0; tk < pat.threads.size(); ++tk) {
          const Placed* prev = current[tk].empty() ? nullptr : &current[tk].back();
          double arc = arcEnd[tk];
          for (const auto& q : add[tk]) {
            if (q.mesh < 0) continue;
            if (prev && prev->mesh >= 0) {
              const double len = (q.x - prev->x).norm();
              segs.push_back({static_cast<int>(tk), prev->x, q.x, arc, arc + len,
                              prev->kind == ThreadPointKind::Puncture, q.kind == ThreadPointKind::Puncture});
              arc += len;
            }
            prev = &q;
          }
        }
        std::string conflict = sewer.conflict(segs, lastSegs, earlier);
        if (conflict.empty()) conflict = laterTear(add);
        if (!conflict.empty()) {
          skip(conflict);
          continue;
        }
        ++fig.repeats;
        if (frames[i].acrossAxis) ++fig.acrossAxis;
        for (size_t tk = 0; tk < pat.threads.size(); ++tk) {
          for (auto& p : add[tk]) p.repeat = k;
          current[tk].insert(current[tk].end(), add[tk].begin(), add[tk].end());
        }
        for (const auto& sg : segs) arcEnd[sg.thread] = std::max(arcEnd[sg.thread], sg.s1);
        lastSegs = std::move(segs);
        pierceCounter += placedPierces;
        pierceRepeat.insert(pierceRepeat.end(), placedPierces, k);
      }
      for (size_t tk = 0; tk < pat.threads.size(); ++tk) flush(tk);
      // The next rows keep clear of this one's threads as of an earlier seam's: where a
      // seam's rows meet (a dart's two rows at its wide end) their repeats coincided.
      if (r + 1 < rows) {
        const std::vector<Thread> sewnRow(out.threads.begin() + static_cast<std::ptrdiff_t>(rowFirstThread), out.threads.end());
        earlier.add(sewer.earlierThreads(sewnRow));
      }
      // A row sewn nowhere says so first: its repeats' warnings alone read as a few gaps.
      if (fig.repeats == sewnBefore && fig.skipped > skippedBefore)
        fig.warnings.insert(fig.warnings.begin() + static_cast<std::ptrdiff_t>(warningsBefore),
                            pop.jsonPath + " (" + op.name + "): stitch " + std::to_string(st->code) + ", row " +
                                std::to_string(r) + " sewn nowhere: all " + std::to_string(fig.skipped - skippedBefore) +
                                " repeats along the seamline dropped (" + firstWhy +
                                "); choose a stitch type this seam type can take");
    }
    for (size_t k = firstPierce; k < out.pierces.size(); ++k) fig.maxLayers = std::max(fig.maxLayers, out.pierces[k].layers);
    fig.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - ts).count();
    out.operations.push_back(fig);
  }
  reportProgress(options.onProgress, "stitching", sewing.operations.size(), sewing.operations.size());
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace stitch
}  // namespace trueseams
