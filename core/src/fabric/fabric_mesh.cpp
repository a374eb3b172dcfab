#include "trueseams/fabric/fabric_mesh.h"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Delaunay_mesh_face_base_2.h>
#include <CGAL/Delaunay_mesh_size_criteria_2.h>
#include <CGAL/Delaunay_mesh_vertex_base_2.h>
#include <CGAL/Delaunay_mesher_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Spatial_sort_traits_adapter_2.h>
#include <CGAL/property_map.h>
#include <CGAL/spatial_sort.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <cstdint>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <unordered_map>

#include "trueseams/garment/boundary_range.h"
#include "trueseams/garment/piece.h"
#include "trueseams/util/morton.h"
#include "trueseams/util/radix_sort.h"
#include "trueseams/util/segment_grid.h"

namespace trueseams {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
/// Cached target edge length at a vertex (< 0: not computed yet). A struct because a bare
/// double in the vertex base would be left uninitialised.
struct SizeInfo {
  double size = -1;
  int index = -1;             ///< node index in the extracted mesh (-1: not extracted yet)
  bool onConstraint = false;  ///< an end of a constrained edge (set for the extraction)
};
using Vb0 = CGAL::Triangulation_vertex_base_with_info_2<SizeInfo, K>;
using Vb = CGAL::Delaunay_mesh_vertex_base_2<K, Vb0>;
using Fb = CGAL::Delaunay_mesh_face_base_2<K>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using CDT = CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::Exact_predicates_tag>;
using KPoint = K::Point_2;

double cross(const Vec2d& a, const Vec2d& b) { return a[0] * b[1] - a[1] * b[0]; }


/// Distance to the bands and the target edge length it implies.
/// Douglas-Peucker: the polyline with every dropped point within `tol` of the result.
std::vector<Vec2d> simplifyPolyline(const std::vector<Vec2d>& p, double tol) {
  if (p.size() < 3) return p;
  std::vector<char> keep(p.size(), 0);
  keep.front() = keep.back() = 1;
  std::vector<std::pair<size_t, size_t>> stack{{0, p.size() - 1}};
  while (!stack.empty()) {
    auto [a, b] = stack.back();
    stack.pop_back();
    const Vec2d d = p[b] - p[a];
    const double l2 = d.sqrnorm();
    double worst = -1;
    size_t wi = a;
    for (size_t i = a + 1; i < b; ++i) {
      const double t = l2 > 0 ? std::clamp(((p[i] - p[a]) | d) / l2, 0.0, 1.0) : 0.0;
      const double dist = (p[i] - (p[a] + d * t)).norm();
      if (dist > worst) { worst = dist; wi = i; }
    }
    if (worst > tol) {
      keep[wi] = 1;
      stack.push_back({a, wi});
      stack.push_back({wi, b});
    }
  }
  std::vector<Vec2d> out;
  for (size_t i = 0; i < p.size(); ++i)
    if (keep[i]) out.push_back(p[i]);
  return out;
}

class SizeField {
 public:
  SizeField(const std::vector<SeamBand>& bands, double r, double coarse, double grading)
      : bands_(bands), r_(r), coarse_(coarse), g_(grading) {
    double cap = 0;
    std::vector<SegmentGrid::Seg> segs;
    for (size_t b = 0; b < bands.size(); ++b) {
      cap = std::max({cap, bands[b].captureInside, bands[b].captureOutside});
      for (size_t i = 0; i + 1 < bands[b].seamLine.size(); ++i)
        segs.push_back({bands[b].seamLine[i], bands[b].seamLine[i + 1], static_cast<int>(b)});
    }
    reach_ = cap + (coarse_ - r_) / g_;
    capMax_ = cap;
    // The size query looks reach_ (often 100+ mm) around a point; on seam lines taken from
    // refined supports (2 mm segments) that visits hundreds of segments per query. The
    // size field needs the line only to a tenth of r, so it gets a simplified copy;
    // band membership keeps the exact line.
    std::vector<SegmentGrid::Seg> coarseSegs;
    for (size_t b = 0; b < bands.size(); ++b) {
      const auto simple = simplifyPolyline(bands[b].seamLine, 0.1 * r_);
      for (size_t i = 0; i + 1 < simple.size(); ++i) coarseSegs.push_back({simple[i], simple[i + 1], static_cast<int>(b)});
    }
    sizeGrid_.build(std::move(coarseSegs), std::max(reach_ / 8, 4 * r_));
    grid_.build(std::move(segs), std::max(cap, 4 * r_));
  }

  /// Band capture distance on p's side of segment s.
  double capture(const SegmentGrid::Seg& s, const Vec2d& p) const {
    const SeamBand& b = bands_[s.owner];
    // Left of the seam line (piece side) is inside.
    return cross(s.b - s.a, p - s.a) >= 0 ? b.captureInside : b.captureOutside;
  }

  /// Target edge length at p.
  double size(const Vec2d& p) const {
    double excess = std::numeric_limits<double>::max();
    // Nearest segments first; a segment at distance >= d has excess >= d − capMax, so the
    // search stops once that cannot beat the best so far (0 inside a band: most queries),
    // or cannot give less than the coarse size, or is beyond reach. Same result as
    // scanning everything within reach.
    const double saturate = gradedReach();
    sizeGrid_.visitRings(
        p,
        [&](const SegmentGrid::Seg& s, double dist) {
          if (dist <= reach_) excess = std::min(excess, std::max(0.0, dist - capture(s, p)));
        },
        [&](double d) { return d > reach_ || d - capMax_ >= std::min(excess, saturate); });
    if (excess == std::numeric_limits<double>::max()) return coarse_;
    return std::min(coarse_, r_ + g_ * excess);
  }

  /// Distance beyond a band's capture at which the size reaches the coarse size, mm.
  double gradedReach() const { return (coarse_ - r_) / g_; }

  /// The least target edge length anywhere (the band resolution).
  double minSize() const { return r_; }

  /// The band (operation id) p lies in, or -1: the nearest band whose capture covers p.
  int band(const Vec2d& p, double tol) const {
    int best = -1;
    double bestD = std::numeric_limits<double>::max();
    double cap = 0;
    for (const auto& b : bands_) cap = std::max({cap, b.captureInside, b.captureOutside});
    grid_.visit(p, cap + tol, [&](const SegmentGrid::Seg& s, double dist, double) {
      if (dist <= capture(s, p) + tol && dist < bestD) {
        bestD = dist;
        best = bands_[s.owner].operation;
      }
    });
    return best;
  }

 private:
  SegmentGrid sizeGrid_;  // simplified seam lines, for size()
  const std::vector<SeamBand>& bands_;
  double r_, coarse_, g_, reach_ = 0, capMax_ = 0;
  SegmentGrid grid_;
};

/// Delaunay_mesher_2 criteria: CGAL's size criterion with a size field instead of a
/// constant bound (squared longest edge over squared local size, as Delaunay_mesh_size_criteria_2).
class GradedCriteria {
 public:
  using Quality = CGAL::Delaunay_mesh_size_criteria_2<CDT>::Quality;
  GradedCriteria(double B, const SizeField* field) : B_(B), field_(field) {}

  static double vertexSize(const CDT::Vertex_handle& v, const SizeField& f) {
    if (v->info().size < 0) v->info().size = f.size(Vec2d(CGAL::to_double(v->point().x()), CGAL::to_double(v->point().y())));
    return v->info().size;
  }

  class Is_bad {
   public:
    Is_bad(double B, const SizeField* f) : B_(B), f_(f) {}
    CGAL::Mesh_2::Face_badness operator()(const Quality q) const {
      if (q.size() > 1) return CGAL::Mesh_2::IMPERATIVELY_BAD;
      if (q.sine() < B_) return CGAL::Mesh_2::BAD;
      return CGAL::Mesh_2::NOT_BAD;
    }
    CGAL::Mesh_2::Face_badness operator()(const CDT::Face_handle& fh, Quality& q) const {
      const KPoint& pa = fh->vertex(0)->point();
      const KPoint& pb = fh->vertex(1)->point();
      const KPoint& pc = fh->vertex(2)->point();
      const Vec2d A(CGAL::to_double(pa.x()), CGAL::to_double(pa.y()));
      const Vec2d Bp(CGAL::to_double(pb.x()), CGAL::to_double(pb.y()));
      const Vec2d C(CGAL::to_double(pc.x()), CGAL::to_double(pc.y()));
      const double a = (Bp - C).sqrnorm(), b = (C - A).sqrnorm(), c = (A - Bp).sqrnorm();
      double mx = std::max({a, b, c});
      double second = a + b + c - mx - std::min({a, b, c});
      double s = std::min({vertexSize(fh->vertex(0), *f_), vertexSize(fh->vertex(1), *f_),
                           vertexSize(fh->vertex(2), *f_)});
      // The centroid can only lower s if s is above the least size (band faces are not).
      if (s > f_->minSize()) s = std::min(s, f_->size((A + Bp + C) / 3.0));
      q.second = mx / (s * s);
      if (q.size() > 1) {
        q.first = 1;
        return CGAL::Mesh_2::IMPERATIVELY_BAD;
      }
      const double area = orient2d(A, Bp, C);
      q.first = (area * area) / (mx * second);
      return q.sine() < B_ ? CGAL::Mesh_2::BAD : CGAL::Mesh_2::NOT_BAD;
    }

   private:
    double B_;
    const SizeField* f_;
  };
  Is_bad is_bad_object() const { return Is_bad(B_, field_); }

 private:
  double B_;
  const SizeField* field_;
};

/// Point-in-polygon over many rings (even-odd), bucketed by rows for speed.
class RingIndex {
 public:
  RingIndex(const std::vector<const std::vector<Vec2d>*>& rings, double rowHeight) {
    double lo = std::numeric_limits<double>::max(), hi = -lo;
    for (auto* r : rings)
      for (const auto& p : *r) {
        lo = std::min(lo, p[1]);
        hi = std::max(hi, p[1]);
      }
    lo_ = lo;
    h_ = std::max(rowHeight, (hi - lo) / 65536 + 1e-300);
    n_ = std::max(1, static_cast<int>((hi - lo) / h_) + 1);
    rows_.assign(n_, {});
    for (auto* r : rings)
      for (size_t i = 0; i < r->size(); ++i) {
        const Vec2d a = (*r)[i], b = (*r)[(i + 1) % r->size()];
        edges_.push_back({a, b});
        const int y0 = std::clamp(static_cast<int>((std::min(a[1], b[1]) - lo_) / h_), 0, n_ - 1);
        const int y1 = std::clamp(static_cast<int>((std::max(a[1], b[1]) - lo_) / h_), 0, n_ - 1);
        for (int y = y0; y <= y1; ++y) rows_[y].push_back(static_cast<int>(edges_.size() - 1));
      }
  }
  bool inside(const Vec2d& p) const {
    const int y = static_cast<int>(std::floor((p[1] - lo_) / h_));
    if (y < 0 || y >= n_) return false;
    bool in = false;
    for (int e : rows_[y]) {
      const Vec2d& a = edges_[e].first;
      const Vec2d& b = edges_[e].second;
      if ((a[1] > p[1]) != (b[1] > p[1]) && p[0] < (b[0] - a[0]) * (p[1] - a[1]) / (b[1] - a[1]) + a[0]) in = !in;
    }
    return in;
  }

 private:
  std::vector<std::pair<Vec2d, Vec2d>> edges_;
  std::vector<std::vector<int>> rows_;
  double lo_ = 0, h_ = 1;
  int n_ = 1;
};

/// Points with their own exclusion radius (0.55 × local size) answering "is there a point
/// p with |p − q| < min(radius(p), radius(q))?". Level L holds the points whose radius is in
/// (cell(L−1), cell(L)], cell(L) = base·4^L, so a query scans 3 × 3 cells per level. With
/// baseRadius = maxRadius it is a plain hash grid of one radius.
class GradedHash {
 public:
  GradedHash(double baseRadius, double maxRadius) {
    for (double c = baseRadius; ; c *= 4) {
      levels_.emplace_back();
      cells_.push_back(c);
      if (c >= maxRadius) break;
    }
  }
  bool near(const Vec2d& q, double radius) const {
    for (size_t l = 0; l < levels_.size(); ++l) {
      const double c = cells_[l];
      const long long cx = static_cast<long long>(std::floor(q[0] / c));
      const long long cy = static_cast<long long>(std::floor(q[1] / c));
      for (long long y = cy - 1; y <= cy + 1; ++y)
        for (long long x = cx - 1; x <= cx + 1; ++x) {
          auto it = levels_[l].find(key(x, y));
          if (it == levels_[l].end()) continue;
          for (const auto& [p, rp] : it->second) {
            const double m = std::min(rp, radius);
            if ((p - q).sqrnorm() < m * m) return true;
          }
        }
    }
    return false;
  }
  void add(const Vec2d& p, double radius) {
    size_t l = 0;
    while (l + 1 < cells_.size() && radius > cells_[l]) ++l;
    const double c = cells_[l];
    levels_[l][key(static_cast<long long>(std::floor(p[0] / c)), static_cast<long long>(std::floor(p[1] / c)))].emplace_back(p, radius);
  }

 private:
  static long long key(long long x, long long y) { return x * 73856093LL ^ y * 19349663LL; }
  std::vector<double> cells_;
  std::vector<std::unordered_map<long long, std::vector<std::pair<Vec2d, double>>>> levels_;
};

/// Splits polyline segment a-b recursively until every piece is no longer than the local
/// target size; appends the interior split points and b.
void splitSegment(const Vec2d& a, const Vec2d& b, const SizeField& f, std::vector<Vec2d>& out, int depth = 0) {
  const double len = (b - a).norm();
  const double s = std::min({f.size(a), f.size(b), f.size((a + b) * 0.5)});
  if (len <= 0.97 * s || depth > 40) {
    out.push_back(b);
    return;
  }
  // Split into n equal parts at the finest size, then refine each if it still is too long.
  const int n = std::max(2, static_cast<int>(std::ceil(len / (0.97 * s))));
  Vec2d prev = a;
  for (int k = 1; k <= n; ++k) {
    // b itself at the end: a + (b − a) can miss b by an ulp, and b may be where another
    // constraint ends (a seam line snapped onto the cut), which would then meet a twin.
    const Vec2d q = k == n ? b : a + (b - a) * (static_cast<double>(k) / n);
    if ((q - prev).norm() <= 0.97 * std::min(f.size(prev), f.size(q)))
      out.push_back(q);
    else
      splitSegment(prev, q, f, out, depth + 1);
    prev = q;
  }
}

Vec2d pointAt(const std::vector<Vec2d>& p, const std::vector<double>& cum, double s) {
  auto it = std::upper_bound(cum.begin(), cum.end(), s);
  size_t i = it == cum.begin() ? 0 : static_cast<size_t>(it - cum.begin()) - 1;
  if (i + 1 >= p.size()) return p.back();
  const double seg = cum[i + 1] - cum[i];
  const double t = seg > 0 ? (s - cum[i]) / seg : 0.0;
  return p[i] + (p[i + 1] - p[i]) * t;
}

/// Wall time of the meshing phases, printed with TRUESEAMS_DEBUG_FABRIC (for profiling).
class PhaseClock {
 public:
  PhaseClock() : on_(std::getenv("TRUESEAMS_DEBUG_FABRIC") != nullptr), t_(std::chrono::steady_clock::now()) {}
  bool on() const { return on_; }
  void lap(const char* phase) {
    if (!on_) return;
    const auto now = std::chrono::steady_clock::now();
    std::fprintf(stderr, "fabric: %-26s %.3f s\n", phase, std::chrono::duration<double>(now - t_).count());
    t_ = now;
  }

 private:
  bool on_;
  std::chrono::steady_clock::time_point t_;
};

/// Where a runaway refinement piled its vertices up (the most crowded cell of side 8 r),
/// named by the nearest cut-line corner and, with a piece, its nearest boundary vertex.
std::string runawayMessage(const CDT& cdt, const std::vector<std::vector<Vec2d>>& rings, const Piece* piece,
                           double budget, double estimate, double r) {
  std::unordered_map<long long, std::pair<size_t, Vec2d>> cells;
  const double cell = 8 * r;
  std::pair<size_t, Vec2d> best{0, Vec2d(0, 0)};
  for (auto v = cdt.finite_vertices_begin(); v != cdt.finite_vertices_end(); ++v) {
    const Vec2d p(CGAL::to_double(v->point().x()), CGAL::to_double(v->point().y()));
    auto& c = cells[static_cast<long long>(std::floor(p[0] / cell)) * 73856093LL ^
                    static_cast<long long>(std::floor(p[1] / cell)) * 19349663LL];
    ++c.first;
    c.second += p;
    if (c.first > best.first) best = c;
  }
  const Vec2d hot = best.first ? best.second / static_cast<double>(best.first) : Vec2d(0, 0);
  size_t ring = 0, corner = 0;
  double bd = std::numeric_limits<double>::max();
  for (size_t ri = 0; ri < rings.size(); ++ri)
    for (size_t i = 0; i < rings[ri].size(); ++i)
      if ((rings[ri][i] - hot).norm() < bd) {
        bd = (rings[ri][i] - hot).norm();
        ring = ri;
        corner = i;
      }
  const Vec2d c = rings.empty() || rings[ring].empty() ? hot : rings[ring][corner];
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "fabric mesh: refinement stopped at its budget of %.0f nodes (%.2g x the %.0f the seam bands and "
                "the coarse fill need) near the cut-line corner at (%.3f, %.3f) mm in pattern space (%s %zu of %zu)",
                budget, budget / estimate, estimate, c[0], c[1], ring == 0 ? "outer cut corner" : "hole corner",
                corner, rings.empty() ? size_t(0) : rings[ring].size());
  std::string msg = buf;
  if (piece) {
    int bv = -1;
    double bvd = std::numeric_limits<double>::max();
    for (const auto& loop : piece->boundary)
      for (int v : loop.vertices)
        if ((piece->pattern(v) - c).norm() < bvd) {
          bvd = (piece->pattern(v) - c).norm();
          bv = v;
        }
    if (bv >= 0 && piece->sourceIndex(VertexHandle(bv)) > 0)
      msg += ", next to the piece's boundary vertex " + std::to_string(piece->sourceIndex(VertexHandle(bv))) +
             " of the mesh file";
  }
  return msg + "; the outline is degenerate there (a sliver, hook or near-duplicate vertices)";
}

FabricMesh meshImpl(const Piece* piece, const AllowanceOutline& outline, const std::vector<SeamBand>& bands,
                    const FabricMeshOptions& opt) {
  FabricMesh out;
  out.piece = outline.piece;
  if (!outline.status.ok()) {
    out.status = outline.status;
    return out;
  }
  const double r = opt.resolution;
  if (!(r > 0) || !std::isfinite(r) || !(opt.grading > 0) || !std::isfinite(opt.grading) ||
      !(opt.coarseSize >= 0) || !(opt.aspectBound >= 0 && opt.aspectBound <= 0.125 + 1e-12) ||
      !(opt.featureTolerance >= 0 && opt.featureTolerance < 0.1) || !(opt.budgetFactor > 1)) {
    out.status = Status::failure(ExitCode::BadInput,
                                 "fabric mesh: resolution and grading must be > 0, coarse size >= 0, aspect bound in [0, 0.125], "
                                 "feature tolerance in [0, 0.1), budget factor > 1");
    return out;
  }
  if (outline.cut.size() < 3) {
    out.status = Status::failure(ExitCode::BadInput, "fabric mesh: the cut outline has fewer than 3 points");
    return out;
  }
  for (const auto& b : bands)
    if (b.seamLine.size() < 2 || !(b.captureInside >= 0) || !(b.captureOutside >= 0) || b.operation < 0) {
      out.status = Status::failure(ExitCode::BadInput,
                                   "fabric mesh: a band needs >= 2 seam-line points, capture widths >= 0 and an operation >= 0");
      return out;
    }
  double coarse = opt.coarseSize;
  if (coarse <= 0 && piece) coarse = meanPatternEdgeLength(*piece);
  if (coarse <= 0) coarse = 20 * r;
  coarse = std::max(coarse, r);

  // Remove zero-length segments from the band lines.
  std::vector<SeamBand> cleanBands;
  for (const auto& b : bands) {
    SeamBand c = b;
    c.seamLine.clear();
    for (const auto& p : b.seamLine)
      if (c.seamLine.empty() || (p - c.seamLine.back()).norm() > 1e-9 * r) c.seamLine.push_back(p);
    if (c.seamLine.size() >= 2) cleanBands.push_back(std::move(c));
  }
  if (outline.foldLine) {
    // Cut on fold: the mirrored half carries the mirror image of every band (reversed so
    // the piece stays on the left).
    const size_t n = cleanBands.size();
    for (size_t i = 0; i < n; ++i) {
      SeamBand m = cleanBands[i];
      for (auto& p : m.seamLine) p = reflectAcross(p, (*outline.foldLine)[0], (*outline.foldLine)[1]);
      std::reverse(m.seamLine.begin(), m.seamLine.end());
      cleanBands.push_back(std::move(m));
    }
  }
  PhaseClock clock;
  const SizeField field(cleanBands, r, coarse, opt.grading);

  // Constraints: cut outline and holes, the seam line (where it is not the cut line) and the
  // fold line, each split to the local size.
  std::vector<std::vector<Vec2d>> rings;  // closed
  rings.push_back(outline.cut);
  for (const auto& h : outline.cutHoles) rings.push_back(h);
  std::vector<SegmentGrid::Seg> cutSegs;
  for (const auto& ring : rings)
    for (size_t i = 0; i < ring.size(); ++i) cutSegs.push_back({ring[i], ring[(i + 1) % ring.size()], 0});
  SegmentGrid cutGrid;
  double diag = 0;
  {
    Vec2d lo(1e300), hi(-1e300);
    for (const auto& p : outline.cut) {
      lo.minimize(p);
      hi.maximize(p);
    }
    diag = (hi - lo).norm();
  }
  cutGrid.build(cutSegs, std::max(coarse, diag / 256));
  // Constraint features closer than this are one feature. Delaunay refinement resolves any
  // gap between two constraints with triangles as thin as the gap, so a seam segment a
  // fraction of a micron off a 10 mm cut segment (a tee-like panel rotated by 33° with
  // 1 µm input noise) made millions of nodes. Twice the allowance outline's own cleaning
  // tolerance (1e-6 of the piece size), and never below a thousandth of the resolution.
  const double onTol = std::max({2e-6 * diag, opt.featureTolerance * r, 1e-9 * r});
  std::vector<std::vector<Vec2d>> open;  // open polylines of interior constraints
  // A seam-line segment can overlap the cut line over only part of its length: the
  // outline's lines are simplified independently (collinear vertices dropped), so on a free
  // edge cut on the seam line (width 0) next to an allowance the seam segment runs on past
  // the cut vertex where the allowance starts. Kept whole, that segment would be a second,
  // collinear constraint over the cut segment, split at other points, and
  // Delaunay_mesher_2 runs away on the resulting slivers (T shape on a cylinder at 2 mm:
  // nodes at 1e102 and NaN). So every interior segment is first split at the cut vertices
  // lying on it; each sub-segment is then wholly on the cut line (dropped) or off it.
  auto splitAtCutVertices = [&](const std::vector<Vec2d>& poly, bool closed) {
    const size_t n = poly.size();
    const size_t m = closed ? n : n - 1;
    std::vector<SegmentGrid::Seg> segs;
    for (size_t i = 0; i < m; ++i) segs.push_back({poly[i], poly[(i + 1) % n], static_cast<int>(i)});
    SegmentGrid grid;
    grid.build(segs, std::max(coarse, diag / 256));
    std::vector<std::vector<std::pair<double, Vec2d>>> at(m);
    for (const auto& ring : rings)
      for (const auto& v : ring)
        grid.visit(v, onTol, [&](const SegmentGrid::Seg& sg, double, double t) {
          if ((v - sg.a).norm() > onTol && (v - sg.b).norm() > onTol) at[sg.owner].emplace_back(t, v);
        });
    std::vector<Vec2d> out;
    for (size_t i = 0; i < m; ++i) {
      out.push_back(poly[i]);
      std::sort(at[i].begin(), at[i].end(), [](const auto& x, const auto& y) { return x.first < y.first; });
      for (const auto& [t, v] : at[i])
        if (!(v == out.back())) out.push_back(v);
    }
    if (!closed) out.push_back(poly.back());
    return out;
  };
  auto addInterior = [&](const std::vector<Vec2d>& input, bool closed) {
    const std::vector<Vec2d> poly = splitAtCutVertices(input, closed);
    const size_t n = poly.size();
    const size_t m = closed ? n : n - 1;
    std::vector<Vec2d> cur;
    for (size_t i = 0; i < m; ++i) {
      const Vec2d a = poly[i], b = poly[(i + 1) % n];
      bool onCut = false;
      cutGrid.visit((a + b) * 0.5, onTol, [&](const SegmentGrid::Seg&, double, double) { onCut = true; });
      if (onCut) {
        bool aOn = false, bOn = false;
        cutGrid.visit(a, onTol, [&](const SegmentGrid::Seg&, double, double) { aOn = true; });
        cutGrid.visit(b, onTol, [&](const SegmentGrid::Seg&, double, double) { bOn = true; });
        onCut = aOn && bOn;
      }
      if (onCut) {
        if (cur.size() >= 2) open.push_back(cur);
        cur.clear();
        continue;
      }
      if (cur.empty()) cur.push_back(a);
      if ((b - cur.back()).norm() > onTol) cur.push_back(b);
    }
    if (cur.size() >= 2) open.push_back(cur);
  };
  addInterior(outline.seamLine, true);
  for (const auto& h : outline.seamHoles) addInterior(h, true);
  if (outline.foldLine) addInterior({(*outline.foldLine)[0], (*outline.foldLine)[1]}, false);

  // Interior constraints that touch the cut line (seam ends on a free edge, the fold line's
  // ends) must meet it exactly: a vertex a few ulps off a constraint makes the refinement
  // cycle. Snap such points to a cut vertex, or make them cut vertices.
  {
    std::vector<std::pair<int, int>> segRef;  // cut segment -> (ring, position)
    for (size_t ri = 0; ri < rings.size(); ++ri)
      for (size_t i = 0; i < rings[ri].size(); ++i) segRef.emplace_back(static_cast<int>(ri), static_cast<int>(i));
    std::vector<SegmentGrid::Seg> refSegs = cutSegs;
    for (size_t i = 0; i < refSegs.size(); ++i) refSegs[i].owner = static_cast<int>(i);
    SegmentGrid refGrid;
    refGrid.build(refSegs, std::max(coarse, diag / 256));
    std::vector<std::vector<std::vector<std::pair<double, Vec2d>>>> inserts(rings.size());
    for (size_t ri = 0; ri < rings.size(); ++ri) inserts[ri].resize(rings[ri].size());
    const double snapTol = onTol;
    for (auto& poly : open)
      for (auto& q : poly) {
        int bestSeg = -1;
        double bestD = snapTol, bestT = 0;
        refGrid.visit(q, snapTol, [&](const SegmentGrid::Seg& sg, double dist, double t) {
          if (dist <= bestD) {
            bestD = dist;
            bestSeg = sg.owner;
            bestT = t;
          }
        });
        if (bestSeg < 0) continue;
        const auto [ri, pos] = segRef[bestSeg];
        const Vec2d a = rings[ri][pos], b = rings[ri][(pos + 1) % rings[ri].size()];
        if ((q - a).norm() <= snapTol) {
          q = a;
        } else if ((q - b).norm() <= snapTol) {
          q = b;
        } else {
          // Onto the cut line (its foot, an ulp off at most), which stays where it is.
          q = a + (b - a) * bestT;
          inserts[ri][pos].emplace_back(bestT, q);
        }
      }
    for (size_t ri = 0; ri < rings.size(); ++ri) {
      std::vector<Vec2d> ring;
      for (size_t i = 0; i < rings[ri].size(); ++i) {
        ring.push_back(rings[ri][i]);
        auto& ins = inserts[ri][i];
        std::sort(ins.begin(), ins.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
        for (const auto& [t, q] : ins)
          if ((q - ring.back()).norm() > 0) ring.push_back(q);
      }
      rings[ri] = std::move(ring);
    }
  }

  clock.lap("setup + constraint lines");
  CDT cdt;
  GradedHash accepted(0.55 * r, 0.55 * r);  // band and constraint points, radius 0.55 r
  std::vector<SegmentGrid::Seg> constraintSegs;
  // Every constraint polyline split to the local size. Its points are inserted later,
  // together with the strip points, in one spatially sorted batch: inserted one after the
  // other along a line they would keep the triangulation one-dimensional (or each new point
  // outside the hull) for thousands of points, quadratic in the line length.
  std::vector<std::pair<std::vector<Vec2d>, bool>> lines;  // split points, closed
  auto splitPolyline = [&](const std::vector<Vec2d>& poly, bool closed) {
    std::vector<Vec2d> pts = {poly[0]};
    const size_t n = poly.size();
    const size_t m = closed ? n : n - 1;
    for (size_t i = 0; i < m; ++i) splitSegment(poly[i], poly[(i + 1) % n], field, pts);
    if (closed) pts.pop_back();  // the first point again
    lines.emplace_back(std::move(pts), closed);
  };
  for (const auto& ring : rings) splitPolyline(ring, true);
  for (const auto& o : open) splitPolyline(o, false);
  std::vector<KPoint> points;  // constraint points first, then the strip points
  std::vector<std::pair<size_t, size_t>> constraintIndex;
  for (const auto& [pts, closed] : lines) {
    const size_t base = points.size(), k = pts.size();
    for (const auto& p : pts) {
      points.emplace_back(p[0], p[1]);
      accepted.add(p, 0.55 * r);
    }
    const size_t segs = closed ? k : k - 1;
    for (size_t i = 0; i < segs; ++i) {
      const size_t a = i, b = (i + 1) % k;
      if (pts[a] == pts[b]) continue;
      constraintIndex.emplace_back(base + a, base + b);
      constraintSegs.push_back({pts[a], pts[b], 0});
    }
  }
  const size_t nConstraintPoints = points.size();
  clock.lap("constraint split");
  SegmentGrid constraintGrid;
  constraintGrid.build(constraintSegs, 2 * r);
  clock.lap("constraint grid");

  // Strip points along every band (rows at constant μ, columns at constant α).
  std::vector<const std::vector<Vec2d>*> ringPtrs;
  for (const auto& ring : rings) ringPtrs.push_back(&ring);
  // Rows 0.5 r high: a hem's or waist's nearly horizontal edges span one or two of them (at
  // 4 r, hundreds shared a row and each point seeded there scanned them all).
  const RingIndex inside(ringPtrs, 0.5 * r);
  GradedHash graded(0.55 * r, 0.55 * coarse);
  // Strip spacing a little under r: an exact lattice of edge r would put Delaunay edges at
  // r·(1 ± ulps) and the refinement would split every one of them.
  const double rs = 0.97 * r;
  const double dr = rs * std::sqrt(3.0) / 2;
  for (const auto& b : cleanBands) {
    const auto& p = b.seamLine;
    const size_t n = p.size();
    std::vector<Vec2d> segN(n - 1), vn(n);
    for (size_t i = 0; i + 1 < n; ++i) {
      const Vec2d d = (p[i + 1] - p[i]).normalized();
      segN[i] = Vec2d(d[1], -d[0]);  // right: the allowance side
    }
    for (size_t i = 0; i < n; ++i) {
      if (i == 0) vn[i] = segN[0];
      else if (i == n - 1) vn[i] = segN[n - 2];
      else {
        Vec2d m = segN[i - 1] + segN[i];
        const double len = m.norm();
        if (len < 1e-9) m = segN[i];
        else {
          m /= len;
          // Mitre scaling keeps rows at constant distance from both segments (capped).
          m *= std::min(2.0, 1.0 / std::max(0.5, m | segN[i]));
        }
        vn[i] = m;
      }
    }
    // The points of the row at signed offset mu (> 0: allowance side) from the seam line,
    // `spacing` apart along it (odd rows staggered by half), that lie in the cut piece.
    auto seedRow = [&](double mu, double spacing, bool odd, auto&& accept) {
      std::vector<Vec2d> row(n);
      for (size_t i = 0; i < n; ++i) row[i] = p[i] + vn[i] * mu;
      std::vector<double> cum(n, 0.0);
      for (size_t i = 1; i < n; ++i) cum[i] = cum[i - 1] + (row[i] - row[i - 1]).norm();
      const double L = cum.back();
      if (L <= 0) return;
      const int m = std::max(1, static_cast<int>(std::ceil(L / spacing)));
      const double step = L / m;
      for (int j = 0; j <= m; ++j) {
        const double s = (j + (odd ? 0.5 : 0.0)) * step;
        if (s > L + 1e-12 * L) break;
        const Vec2d q = pointAt(row, cum, s);
        if (inside.inside(q)) accept(q);
      }
    };
    const int kIn = static_cast<int>(std::floor(b.captureInside / dr)) + 1;
    const int kOut = static_cast<int>(std::floor(b.captureOutside / dr)) + 1;
    for (int k = -kIn; k <= kOut; ++k) {
      if (k == 0) continue;  // the seam line itself is a constraint
      seedRow(k * dr, rs, (k % 2) != 0, [&](const Vec2d& q) {
        bool nearConstraint = false;
        constraintGrid.visit(q, 0.35 * r, [&](const SegmentGrid::Seg&, double, double) { nearConstraint = true; });
        if (nearConstraint || accepted.near(q, 0.55 * r)) return;
        accepted.add(q, 0.55 * r);
        points.emplace_back(q[0], q[1]);
      });
    }
    // Beyond the band, rows keep going with the size field's spacing (size r + g·(d − μ)
    // up to the coarse size), so that the graded zone is seeded too and Delaunay_mesher_2
    // (~20 µs per point it adds, against ~2 µs per bulk-inserted point) only repairs.
    // Rows are accepted point by point against the local size, so where the graded zones
    // of several bands or a corner overlap the first row wins.
    for (int side : {-1, 1}) {
      const double capture = side < 0 ? b.captureInside : b.captureOutside;
      double d = (side < 0 ? kIn : kOut) * dr;
      for (int k = 0; d <= capture + field.gradedReach(); ++k) {
        const double size = std::min(coarse, r + opt.grading * std::max(0.0, d - capture));
        d += 0.97 * size * std::sqrt(3.0) / 2;
        const double rowSize = std::min(coarse, r + opt.grading * std::max(0.0, d - capture));
        seedRow(side * d, 0.97 * rowSize, (k % 2) != 0, [&](const Vec2d& q) {
          const double sq = field.size(q);
          bool nearConstraint = false;
          constraintGrid.visit(q, 0.35 * sq, [&](const SegmentGrid::Seg&, double, double) { nearConstraint = true; });
          if (nearConstraint || accepted.near(q, 0.55 * r) || graded.near(q, 0.55 * sq)) return;
          graded.add(q, 0.55 * sq);
          points.emplace_back(q[0], q[1]);
        });
      }
    }
  }
  clock.lap("strip points");
  {
    // Bulk insertion (CGAL's own insert(range) does the same: spatial sort, then each
    // point located from the previous one's face), keeping the constraint points' handles.
    std::vector<size_t> order(points.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = i;
    CGAL::Spatial_sort_traits_adapter_2<K, CGAL::Pointer_property_map<KPoint>::type> traits(
        CGAL::make_property_map(points));
    CGAL::spatial_sort(order.begin(), order.end(), traits);
    std::vector<CDT::Vertex_handle> vh(nConstraintPoints);
    CDT::Face_handle hint;
    for (size_t i : order) {
      const CDT::Vertex_handle v = cdt.insert(points[i], hint);
      hint = v->face();
      if (i < nConstraintPoints) vh[i] = v;
    }
    for (const auto& [a, b] : constraintIndex)
      if (vh[a] != vh[b]) cdt.insert_constraint(vh[a], vh[b]);
  }
  const size_t stripPoints = points.size() - nConstraintPoints;
  clock.lap("insertion");

  // Seeds in the cut's holes keep them empty.
  std::vector<KPoint> seeds;
  for (const auto& h : outline.cutHoles) {
    for (size_t i = 0; i < h.size(); ++i) {
      const Vec2d a = h[i], bb = h[(i + 1) % h.size()];
      const Vec2d d = bb - a;
      if (d.norm() <= 0) continue;
      const Vec2d nrm = Vec2d(d[1], -d[0]).normalized();  // right of a clockwise hole edge = the void
      const Vec2d c = (a + bb) * 0.5;
      bool found = false;
      for (double e = 1e-3; e >= 1e-9 && !found; e *= 0.1) {
        const Vec2d q = c + nrm * (e * d.norm());
        if (!inside.inside(q)) {
          seeds.emplace_back(q[0], q[1]);
          found = true;
        }
      }
      if (found) break;
    }
  }
  CGAL::Delaunay_mesher_2<CDT, GradedCriteria> mesher(cdt, GradedCriteria(opt.aspectBound, &field));
  mesher.set_seeds(seeds.begin(), seeds.end(), false);
  mesher.init();
  clock.lap("mesher init");
  // Work budget. The seeding already holds the bands and graded zones, and the coarse fill
  // adds about 2 A / (√3 c²) nodes, so a healthy refinement ends below ~2x that estimate
  // (fixtures and the skirt: see docs/benchmarks); far more means it is fighting a
  // degenerate outline, and is stopped within seconds rather than exhausting memory.
  const double estimate = static_cast<double>(cdt.number_of_vertices()) + referenceNodeCount(std::abs(outline.area), 0, r, coarse);
  const double budget = opt.budgetFactor * estimate + 10000;
  size_t steps = 0, lastCount = 0, stalled = 0;
  bool capped = false;
  while (!mesher.is_refinement_done()) {
    mesher.try_one_step_refine_mesh();
    // Delaunay_mesher_2 can cycle on a face it cannot improve (its refinement point is
    // rejected every time); when the vertex count stops growing, stop.
    const size_t count = cdt.number_of_vertices();
    if (count == lastCount) {
      if (++stalled > 100000) {
        out.warnings.push_back("fabric mesh: refinement stalled at " + std::to_string(count) +
                               " vertices (a near-degenerate outline vertex); some triangles may be poor");
        break;
      }
    } else {
      stalled = 0;
      lastCount = count;
    }
    if ((++steps & 0xfffff) == 0 && clock.on())
      std::fprintf(stderr, "fabric: step %zu, %zu vertices\n", steps, static_cast<size_t>(cdt.number_of_vertices()));
    if ((steps & 1023) == 0 && (static_cast<double>(cdt.number_of_vertices()) > budget || static_cast<double>(steps) > 20 * budget)) {
      capped = true;
      break;
    }
  }
  if (clock.on())
    std::fprintf(stderr, "fabric: %zu strip points, %zu vertices after %zu steps (%.2f x estimate)%s\n", stripPoints,
                 static_cast<size_t>(cdt.number_of_vertices()), steps, cdt.number_of_vertices() / estimate,
                 capped ? " (capped)" : "");
  if (capped) {
    out.status = Status::failure(ExitCode::BadInput, runawayMessage(cdt, rings, piece, budget, estimate, r));
    return out;
  }

  clock.lap("refinement");
  // Extract the domain.
  // (Node indices live in the vertex info: a hash map from handles cost a third of this.)
  // A node lies on a constraint when it ends a constrained edge: marked from the edges,
  // once, instead of circling each vertex's edges (are_there_incident_constraints: 0.2 s
  // of the skirt's two pieces).
  for (auto e = cdt.constrained_edges_begin(); e != cdt.constrained_edges_end(); ++e) {
    e->first->vertex(CDT::cw(e->second))->info().onConstraint = true;
    e->first->vertex(CDT::ccw(e->second))->info().onConstraint = true;
  }
  out.positions.reserve(cdt.number_of_vertices());
  out.onSeamLine.reserve(cdt.number_of_vertices());
  out.triangles.reserve(2 * cdt.number_of_vertices());
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
    if (!f->is_in_domain()) continue;
    std::array<int, 3> t{};
    for (int k = 0; k < 3; ++k) {
      auto v = f->vertex(k);
      if (v->info().index < 0) {
        v->info().index = static_cast<int>(out.positions.size());
        out.positions.emplace_back(CGAL::to_double(v->point().x()), CGAL::to_double(v->point().y()));
        out.onSeamLine.push_back(v->info().onConstraint ? 1 : 0);
      }
      t[k] = v->info().index;
    }
    if (orient2d(out.positions[t[0]], out.positions[t[1]], out.positions[t[2]]) < 0) std::swap(t[1], t[2]);
    out.triangles.push_back(t);
  }
  // Delaunay_mesher_2 can run away from a domain it misreads (seen on a T-shape with 4 mm
  // supports: points at 1e102 and NaN). Refuse such a mesh rather than hand it on.
  {
    double lo0 = std::numeric_limits<double>::max(), lo1 = lo0, hi0 = -lo0, hi1 = -lo0;
    for (const auto& ring : rings)
      for (const auto& q : ring) {
        lo0 = std::min(lo0, q[0]); hi0 = std::max(hi0, q[0]);
        lo1 = std::min(lo1, q[1]); hi1 = std::max(hi1, q[1]);
      }
    const double slack = 1e-6 * std::max(diag, r);
    for (const Vec2d q : out.positions)
      if (!std::isfinite(q[0]) || !std::isfinite(q[1]) || q[0] < lo0 - slack || q[0] > hi0 + slack ||
          q[1] < lo1 - slack || q[1] > hi1 + slack) {
        out = FabricMesh{};
        out.piece = outline.piece;
        out.status = Status::failure(ExitCode::NotConverged,
                                     "fabric mesh: the refinement left the cut outline (a node at (" +
                                         std::to_string(q[0]) + ", " + std::to_string(q[1]) + ")); try another resolution");
        return out;
      }
  }
  // CGAL hands the nodes over in its face order: a triangle's nodes lay a median 10^5
  // indices apart on the GarmentCode skirt.
  renumberForLocality(out);
  clock.lap("extraction");
  const size_t nv = out.positions.size();
  out.height.assign(nv, 0.0);
  out.band.resize(nv);
  for (size_t i = 0; i < nv; ++i) out.band[i] = field.band(out.positions[i], 1e-9 * std::max(diag, r));
  clock.lap("band labels");
  if (piece && opt.computeSupport && piece->mesh.n_faces() > 0) {
    const SupportLocator locator(*piece, outline.piece, outline.foldLine);
    out.support.reserve(nv);
    for (const auto& p : out.positions) out.support.push_back(locator.locate(p));
  }
  clock.lap("support");
  return out;
}

}  // namespace

FabricMesh meshFabric(const Piece& piece, const AllowanceOutline& outline, const std::vector<SeamBand>& bands,
                      const FabricMeshOptions& options) {
  return meshImpl(&piece, outline, bands, options);
}

FabricMesh meshFabricOutline(const AllowanceOutline& outline, const std::vector<SeamBand>& bands,
                             const FabricMeshOptions& options) {
  return meshImpl(nullptr, outline, bands, options);
}

std::vector<int> renumberForLocality(FabricMesh& m) {
  const size_t n = m.positions.size();
  std::vector<int> to(n);
  for (size_t i = 0; i < n; ++i) to[i] = static_cast<int>(i);
  if (n < 2) return to;
  Vec2d lo = m.positions[0], hi = lo;
  for (const Vec2d& q : m.positions) {
    lo.minimize(q);
    hi.maximize(q);
  }
  const double span = std::max(hi[0] - lo[0], hi[1] - lo[1]);
  const double scale = span > 0 ? 65535.0 / span : 0.0;
  std::vector<std::pair<std::uint64_t, int>> key(n);
  for (size_t i = 0; i < n; ++i) {
    const auto x = static_cast<std::uint32_t>((m.positions[i][0] - lo[0]) * scale);
    const auto y = static_cast<std::uint32_t>((m.positions[i][1] - lo[1]) * scale);
    key[i] = {mortonKey(x & 0xffff, y & 0xffff), static_cast<int>(i)};
  }
  // Made in increasing node: sorted stably by key, the order std::sort gives (the
  // triangles' sort below likewise: a stable sort by the lowest corner, not a comparison
  // sort of ~10^6 of them).
  radixSortStable(key);
  for (size_t k = 0; k < n; ++k) to[key[k].second] = static_cast<int>(k);
  auto permute = [&](auto& values) {
    if (values.size() != n) return;  // not filled (yet)
    std::remove_reference_t<decltype(values)> out(n);
    for (size_t k = 0; k < n; ++k) out[k] = values[key[k].second];
    values = std::move(out);
  };
  permute(m.positions);
  permute(m.support);
  permute(m.height);
  permute(m.band);
  permute(m.onSeamLine);
  for (auto& t : m.triangles)
    for (int& v : t) v = to[v];
  radixSortStable(m.triangles,
                  [](const std::array<int, 3>& t) { return static_cast<std::uint64_t>(std::min({t[0], t[1], t[2]})); });
  return to;
}

FabricMeshStats fabricMeshStats(const FabricMesh& m) {
  FabricMeshStats s;
  s.nodes = m.positions.size();
  s.triangles = m.triangles.size();
  for (int b : m.band) s.bandNodes += b >= 0;
  // The smallest angle has the largest cosine: one acos for the mesh, not one a corner
  // (4.8 M of them on the skirt were most of report.json's measuring).
  double maxCos = -2;
  for (const auto& t : m.triangles) {
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3], c = t[(k + 2) % 3];
      const double len = (m.positions[b] - m.positions[a]).norm();
      s.maxEdge = std::max(s.maxEdge, len);
      if (!m.band.empty() && m.band[a] >= 0 && m.band[b] >= 0) s.maxBandEdge = std::max(s.maxBandEdge, len);
      const Vec2d u = m.positions[b] - m.positions[a], v = m.positions[c] - m.positions[a];
      const double nu = u.norm(), nv = v.norm();
      if (nu > 0 && nv > 0) maxCos = std::max(maxCos, std::clamp((u | v) / (nu * nv), -1.0, 1.0));
    }
    s.area += 0.5 * orient2d(m.positions[t[0]], m.positions[t[1]], m.positions[t[2]]);
  }
  const double minAngle = maxCos >= -1 ? std::acos(maxCos) : M_PI;
  s.minAngleDeg = m.triangles.empty() ? 0 : minAngle * 180 / M_PI;
  return s;
}

double referenceNodeCount(double cutArea, double bandArea, double resolution, double coarseSize) {
  const double k = 2.0 / std::sqrt(3.0);
  return k * bandArea / (resolution * resolution) + k * std::max(0.0, cutArea - bandArea) / (coarseSize * coarseSize);
}

std::vector<SeamBand> bandsFromSpecs(const Piece& piece, const std::vector<AllowanceSpec>& specs, double captureInside) {
  std::vector<SeamBand> out;
  for (size_t s = 0; s < specs.size(); ++s) {
    const auto& sp = specs[s];
    if (sp.range.loop < 0 || sp.range.loop >= static_cast<int>(piece.boundary.size())) continue;
    if (sp.width <= 0 && captureInside <= 0) continue;
    SeamBand b;
    b.operation = static_cast<int>(s);
    for (int v : rangeVertices(piece, sp.range)) b.seamLine.push_back(piece.pattern(v));
    b.captureInside = captureInside;
    b.captureOutside = sp.width;
    out.push_back(std::move(b));
  }
  return out;
}

}  // namespace trueseams
