#include "trueseams/allowance/allowance.h"

#include <CGAL/Boolean_set_operations_2.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Polygon_2.h>
#include <CGAL/Polygon_set_2.h>
#include <CGAL/Polygon_with_holes_2.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <string>

#include "trueseams/garment/piece.h"
#include "trueseams/util/error.h"

namespace trueseams {
namespace {

using K = CGAL::Exact_predicates_exact_constructions_kernel;
using EPoint = K::Point_2;
using EPolygon = CGAL::Polygon_2<K>;
using EPolygonWH = CGAL::Polygon_with_holes_2<K>;
using EPolygonSet = CGAL::Polygon_set_2<K>;

double cross(const Vec2d& a, const Vec2d& b) { return a[0] * b[1] - a[1] * b[0]; }
Vec2d rightNormal(const Vec2d& d) { return Vec2d(d[1], -d[0]); }  // outward: piece on the left

/// A boundary edge with its allowance. `clip*` are half-planes {x : (x - p)·n <= 0} that
/// trim the edge's quad at a fold-back corner (the mirrored region replaces that part).
struct Edge {
  Vec2d a, b, d, n;
  double len = 0;
  double w = 0;
  AllowanceCorner corner = AllowanceCorner::Mitre;
  bool foldsBack = false;
  bool endsRange = true;
  int order = 0;  // construction order of the edge's seam
  /// A half-plane {x : (x - p)·n <= 0} and the point on its line where the neighbouring
  /// shape's edge ends: clipped vertices within a rounding of it are moved onto it exactly.
  struct Clip {
    Vec2d p, n, shared;
  };
  std::vector<Clip> clips;
  std::vector<Vec2d> via;  // boundary vertices between a and b of a merged edge, in order
};

/// Sutherland–Hodgman clip of a convex (or nearly convex: a merged edge's quad) polygon by
/// the half-plane (x - p)·n <= 0.
std::vector<Vec2d> clipHalfPlane(const std::vector<Vec2d>& poly, const Vec2d& p, const Vec2d& n) {
  std::vector<Vec2d> out;
  const size_t m = poly.size();
  for (size_t i = 0; i < m; ++i) {
    const Vec2d& c = poly[i];
    const Vec2d& q = poly[(i + 1) % m];
    const double sc = (c - p) | n, sq = (q - p) | n;
    if (sc <= 0) out.push_back(c);
    if ((sc < 0 && sq > 0) || (sc > 0 && sq < 0)) out.push_back(c + (q - c) * (sc / (sc - sq)));
  }
  return out;
}

/// Rounding slack of points computed twice at a corner of allowances totalling `width`.
double snapDistance(double width) { return 1e-6 * width; }

/// Moves the vertices of `poly` within `d` of `q` onto it.
void snapTo(std::vector<Vec2d>& poly, const Vec2d& q, double d) {
  for (auto& p : poly)
    if ((p - q).norm() <= d) p = q;
}

/// Adds `poly` as a counter-clockwise exact polygon if it has a non-negligible area and is
/// simple (degenerate slivers are dropped: their area is below `minArea`).
void addShape(std::vector<EPolygonWH>& shapes, std::vector<Vec2d> poly, double minArea) {
  // Drop repeated points.
  std::vector<Vec2d> q;
  for (const auto& p : poly)
    if (q.empty() || (p - q.back()).sqrnorm() > 0) q.push_back(p);
  while (q.size() > 1 && (q.front() - q.back()).sqrnorm() == 0) q.pop_back();
  if (q.size() < 3) return;
  const double a = signedArea(q);
  if (std::abs(a) <= minArea) return;
  EPolygon e;
  for (const auto& p : q) e.push_back(EPoint(p[0], p[1]));
  if (!e.is_simple()) return;  // only tiny wedges of nearly collinear corners can fail; skip them
  if (e.orientation() == CGAL::CLOCKWISE) e.reverse_orientation();
  shapes.emplace_back(e);
}

/// CGAL's Boolean operations return "relatively simple" boundaries that may touch
/// themselves at a vertex. Split such a boundary at its repeated vertices: clockwise
/// pockets (gaps enclosed by overlapping allowances, which a cutter cannot cut anyway) are
/// filled, and of counter-clockwise lobes joined at a point the largest is kept.
EPolygon removePinches(const EPolygon& p) {
  std::vector<EPoint> pts(p.vertices_begin(), p.vertices_end());
  bool changed = true;
  while (changed && pts.size() >= 3) {
    changed = false;
    for (size_t i = 0; i < pts.size() && !changed; ++i)
      for (size_t j = i + 1; j < pts.size() && !changed; ++j) {
        if (pts[i] != pts[j]) continue;
        EPolygon inner(pts.begin() + i, pts.begin() + j);
        std::vector<EPoint> rest(pts.begin(), pts.begin() + i);
        rest.insert(rest.end(), pts.begin() + j, pts.end());
        EPolygon outer(rest.begin(), rest.end());
        if (inner.size() >= 3 && inner.area() > 0 && inner.area() > outer.area())
          pts.assign(inner.vertices_begin(), inner.vertices_end());
        else
          pts = rest;
        changed = true;
      }
  }
  return EPolygon(pts.begin(), pts.end());
}

std::vector<Vec2d> toDouble(const EPolygon& p0) {
  const EPolygon p = removePinches(p0);
  std::vector<Vec2d> out;
  const size_t n = p.size();
  for (size_t i = 0; i < n; ++i) {
    // Drop exactly collinear vertices (the union leaves them where quads meet).
    const EPoint& prev = p[(i + n - 1) % n];
    const EPoint& cur = p[i];
    const EPoint& next = p[(i + 1) % n];
    if (CGAL::collinear(prev, cur, next) && CGAL::collinear_are_ordered_along_line(prev, cur, next))
      continue;
    Vec2d v(CGAL::to_double(cur.x()), CGAL::to_double(cur.y()));
    if (!out.empty() && (out.back() - v).sqrnorm() == 0) continue;
    out.push_back(v);
  }
  while (out.size() > 1 && (out.front() - out.back()).sqrnorm() == 0) out.pop_back();
  return out;
}

/// Exact points, for telling which vertices two loops share.
using PointSet = std::set<std::pair<double, double>>;
bool contains(const PointSet* set, const Vec2d& p) { return set && set->count({p[0], p[1]}) != 0; }

/// Rounding exact intersection points to doubles can leave clusters of vertices a few ulps
/// apart (where several offset lines cross almost at one point) and hairline spikes.
/// Collapses vertices closer than `tol` and drops spikes (|turn area| tiny with a reversal).
/// Vertices in `keep` are never dropped.
std::vector<Vec2d> cleanRounded(std::vector<Vec2d> p, double tol, const PointSet* keep = nullptr) {
  bool changed = true;
  while (changed && p.size() >= 3) {
    changed = false;
    std::vector<Vec2d> q;
    for (const auto& v : p)
      if (q.empty() || (v - q.back()).norm() > tol) {
        q.push_back(v);
      } else if (!contains(keep, q.back()) || !contains(keep, v)) {
        if (contains(keep, v)) q.back() = v;
        changed = true;
      } else {
        q.push_back(v);
      }
    while (q.size() > 1 && (q.front() - q.back()).norm() <= tol &&
           !(contains(keep, q.front()) && contains(keep, q.back()))) {
      if (contains(keep, q.back())) q.front() = q.back();
      q.pop_back();
      changed = true;
    }
    p.swap(q);
    const size_t n = p.size();
    if (n < 3) break;
    for (size_t i = 0; i < n; ++i) {
      const Vec2d& a = p[(i + n - 1) % n];
      const Vec2d& b = p[i];
      const Vec2d& c = p[(i + 1) % n];
      if (contains(keep, b)) continue;
      const double h = std::abs(cross(b - a, c - a)) / std::max((c - a).norm(), tol);
      // A hairline spike, or a vertex within tol of the chord of its neighbours (the
      // near-collinear crumbs that mitres of almost straight corners leave; they would force
      // the fabric mesher down to their size).
      if (h <= tol) {
        p.erase(p.begin() + i);
        changed = true;
        break;
      }
    }
  }
  return p;
}

/// Cleans one loop into edges: zero-length edges are dropped and their range-end flag and
/// corner treatment passed to the previous edge (the corner vertex is the same point).
std::vector<Edge> makeEdges(const std::vector<Vec2d>& poly, const std::vector<double>& width,
                            const std::vector<AllowanceCorner>& corner,
                            const std::vector<char>& foldsBack, const std::vector<char>& endsRange,
                            const std::vector<int>& order, double eps, double straight) {
  std::vector<Edge> edges;
  const size_t n = poly.size();
  for (size_t i = 0; i < n; ++i) {
    Edge e;
    e.a = poly[i];
    e.b = poly[(i + 1) % n];
    e.len = (e.b - e.a).norm();
    e.w = i < width.size() ? std::max(0.0, width[i]) : 0.0;
    e.corner = i < corner.size() ? corner[i] : AllowanceCorner::Mitre;
    e.foldsBack = i < foldsBack.size() && foldsBack[i];
    e.endsRange = endsRange.empty() ? true : (i < endsRange.size() && endsRange[i]);
    e.order = i < order.size() ? order[i] : 0;
    if (e.len <= eps) {
      if (!edges.empty() && e.endsRange) {
        edges.back().endsRange = true;
        edges.back().corner = e.corner;
      }
      continue;
    }
    e.d = (e.b - e.a) / e.len;
    e.n = rightNormal(e.d);
    edges.push_back(e);
  }
  // Make the chain closed exactly: each edge starts where the previous one ends.
  for (size_t i = 0; i < edges.size(); ++i) edges[i].a = edges[(i + edges.size() - 1) % edges.size()].b;
  for (auto& e : edges) {
    e.len = (e.b - e.a).norm();
    if (e.len > 0) {
      e.d = (e.b - e.a) / e.len;
      e.n = rightNormal(e.d);
    }
  }
  // Runs of nearly collinear edges with the same allowance are one edge, every dropped
  // vertex within `straight` of it. Support refinement (§9.3) splits pattern edges at their
  // midpoints, so a refined 2 m seam brings a thousand collinear 2 mm edges whose thousand
  // quads would otherwise all go through the exact union; and a near-duplicate vertex (a
  // 0.05 mm edge pointing anywhere, as simulators' exports have) would tilt the mitre or
  // the mirrored corner next to it into a hook.
  std::vector<Edge> merged;
  for (auto& f : edges) {
    if (!merged.empty()) {
      Edge& e = merged.back();
      // The quad of a merged edge follows the boundary through `via` on its inner side, so
      // there `via` must run monotonically along the chord and stay well inside the
      // allowance; a free edge has no quad, only its direction matters.
      const bool quad = e.w > 0;
      const double tol = quad ? std::min(straight, 0.25 * e.w) : straight;
      // At most 256 edges per merge: each merge re-checks every vertex it dropped.
      if (!e.endsRange && e.w == f.w && e.foldsBack == f.foldsBack && e.order == f.order && e.via.size() < 256) {
        const Vec2d chord = f.b - e.a;
        const double cl = chord.norm();
        std::vector<Vec2d> via = e.via;
        via.push_back(e.b);
        bool ok = cl > eps;
        double lastT = 0;
        for (size_t k = 0; ok && k < via.size(); ++k) {
          const double t = ((via[k] - e.a) | chord) / (cl * cl);
          ok = quad ? t > lastT && t < 1 && std::abs(cross(chord, via[k] - e.a)) / cl <= tol
                    : (via[k] - (e.a + chord * std::clamp(t, 0.0, 1.0))).norm() <= tol;
          lastT = t;
        }
        if (ok) {
          e.b = f.b;
          e.len = cl;
          e.d = chord / cl;
          e.n = rightNormal(e.d);
          e.endsRange = f.endsRange;
          e.corner = f.corner;
          e.via = std::move(via);
          continue;
        }
      }
    }
    merged.push_back(f);
  }
  return merged;
}

/// How far the loop runs straight from the corner at the end of edges[i] (back: along
/// edges i, i−1, …) or at its start (on: along i, i+1, …), within `tol` of that edge's
/// line, mm.
double straightRun(const std::vector<Edge>& edges, size_t i, bool on, double tol) {
  const size_t m = edges.size();
  const Edge& first = edges[i];
  const Vec2d v = on ? first.a : first.b;
  const Vec2d d = on ? first.d : Vec2d(-first.d);
  double run = 0;
  for (size_t k = 0; k < m; ++k) {
    const Edge& x = edges[on ? (i + k) % m : (i + m - k) % m];
    const Vec2d r = (on ? x.b : x.a) - v;
    if (std::abs(cross(d, r)) > tol || (r | d) <= run) break;  // leaves the line, or turns back
    run = r | d;
  }
  return run;
}

/// The corner shape between edge e (arriving at v) and edge f (leaving v), convex corners
/// only. `straightBack` and `straightOn`: how far the loop runs straight from v along e
/// and along f (straightRun), mm.
void addCorner(std::vector<EPolygonWH>& shapes, Edge& e, Edge& f, double straightBack, double straightOn,
               const AllowanceOptions& opt, double minArea) {
  const Vec2d v = e.b;
  const double s = cross(e.d, f.d);  // sin of the turning angle, > 0 at convex corners
  const double c = e.d | f.d;
  const double wmax = std::max(e.w, f.w);
  if (wmax <= 0) return;
  const Vec2d p1 = v + e.n * e.w, p2 = v + f.n * f.w;
  const double angleEps = 1e-9;
  if (s <= angleEps && c > 0) return;  // reflex or straight: the quads' union trims it
  if (s <= angleEps) {
    // A needle (turn of ~180°): cap it square at the larger width.
    addShape(shapes, {v, p1, p1 + e.d * wmax, p2 + e.d * wmax, p2}, minArea);
    return;
  }
  // Fold-back (mirrored) corner, at a range boundary where one edge's allowance folds back
  // first: the other's does not fold back, or is sewn later. A seam pressed open before a
  // hem crosses it is cut so that its pressed allowance ends on the hem's cut line; mitred,
  // an off-square corner's pressed allowance would overrun that line by about twice the
  // angle off square times the allowance (1.8 mm on the GarmentCode skirt's hem).
  const bool eFirst = e.foldsBack && (!f.foldsBack || e.order < f.order);
  const bool fFirst = f.foldsBack && (!e.foldsBack || f.order < e.order);
  Edge& g = eFirst ? e : f;  // the edge whose allowance folds back first
  Edge& o = eFirst ? f : e;  // its neighbour
  // Direction along g pointing away from the piece side of the corner (beyond v).
  const Vec2d ahead = eFirst ? e.d : Vec2d(-f.d);
  const Vec2d m = g.d * (2.0 * (o.n | g.d)) - o.n;  // mirrored neighbour cut line: (x - v)·m <= o.w
  const double sm = m | ahead;                       // = sin θ > 0
  // The mirror copies the neighbour's cut line as a straight line: it holds as far as the
  // neighbour runs straight. A corner whose mirrored end would reach further along g than
  // that (a neckline curving on from a pressed shoulder at 137°: a 25 mm spur where the
  // curve leaves its first 15 mm segment's line) is mitred instead.
  const double spur = sm > 1e-12 ? std::max(o.w, o.w - g.w * (g.n | m)) / sm : std::numeric_limits<double>::infinity();
  if (e.endsRange && (eFirst || fFirst) && spur <= (eFirst ? straightOn : straightBack)) {
    // Beyond the mitre limit the mirrored corner is cut square like a mitre: a neighbour
    // leaving almost straight on would mirror into a long thin spur.
    const double limit = std::max(1.0, opt.mitreLimit) * std::max(g.w, o.w);
    const double reach = std::min((o.w + g.w * std::abs(m | g.n)) / std::max(sm, 1e-12) + g.w + o.w, limit);
    std::vector<Vec2d> region = {v, v + g.n * g.w, v + g.n * g.w + ahead * reach, v + ahead * reach};
    region = clipHalfPlane(region, v + m * o.w, m);
    addShape(shapes, region, minArea);
    // On the piece side of g's seam line the neighbour's allowance runs up to the point Q
    // where its cut line crosses g's line (the triangle v, Q, neighbour's offset start).
    const double on = o.n | ahead;  // = sin θ > 0
    // The shapes that meet along g's line from v to Q (the region, the triangle, the
    // neighbour's clipped quad) must share Q to the last bit: each clip computes it a
    // rounding apart, and the exact union would keep the crack between them, an antenna
    // from Q to the corner that the mesher cannot refine.
    Vec2d Q = v;
    if (o.w > 0 && on > 1e-12) {
      Q = v + ahead * (o.w / on);
      if (region.size() >= 3 && (region.back() - Q).norm() <= snapDistance(g.w + o.w)) Q = region.back();
      std::vector<Vec2d> tri = clipHalfPlane({v, Q, v + o.n * o.w}, v, g.n);
      snapTo(tri, Q, snapDistance(g.w + o.w));
      addShape(shapes, tri, minArea);
    }
    // The neighbour's allowance stops at g's seam line; beyond it the mirrored region rules.
    o.clips.push_back({v, g.n, Q});
    return;
  }
  const AllowanceCorner type = e.endsRange ? e.corner : AllowanceCorner::Mitre;
  if (type == AllowanceCorner::Bevel) {
    addShape(shapes, {v, p1, p2}, minArea);
    return;
  }
  if (type == AllowanceCorner::Round) {
    const double a0 = std::atan2(e.n[1], e.n[0]);
    double a1 = std::atan2(f.n[1], f.n[0]);
    while (a1 < a0) a1 += 2 * M_PI;
    const double tol = std::min(opt.roundTolerance, 0.25 * wmax);
    const double step = 2.0 * std::acos(std::max(-1.0, 1.0 - tol / wmax));
    const int k = std::max(1, static_cast<int>(std::ceil((a1 - a0) / std::max(step, 1e-3))));
    // The arc ends on the quads' own corners p1 and p2, not on cos/sin of their angles: a
    // rounding apart, the exact union would keep a crack from there to the corner.
    std::vector<Vec2d> poly = {v, p1};
    for (int i = 1; i < k; ++i) {
      const double t = static_cast<double>(i) / k;
      const double a = a0 + t * (a1 - a0), r = e.w + t * (f.w - e.w);
      poly.push_back(v + Vec2d(std::cos(a), std::sin(a)) * r);
    }
    poly.push_back(p2);
    addShape(shapes, poly, minArea);
    return;
  }
  // Mitre: intersection of the two offset lines p1 + t e.d and p2 + u f.d.
  const double t = cross(p2 - p1, f.d) / s;
  const double u = cross(p2 - p1, e.d) / s;
  if (t < 0 || u > 0) {  // very different widths: the mitre point falls behind; bevel instead
    addShape(shapes, {v, p1, p2}, minArea);
    return;
  }
  const Vec2d M = p1 + e.d * t;
  const double limit = std::max(1.0, opt.mitreLimit) * wmax;
  if ((M - v).norm() <= limit) {
    addShape(shapes, {v, p1, M, p2}, minArea);
    return;
  }
  // Cut square: perpendicular to the bisector at distance `limit` from v.
  Vec2d b = e.n + f.n;
  if (b.norm() < 1e-12) b = e.d;
  b.normalize();
  auto cutOn = [&](const Vec2d& p) {
    const double den = (M - p) | b;
    const double tt = den > 0 ? (limit - ((p - v) | b)) / den : 0.0;
    return p + (M - p) * std::clamp(tt, 0.0, 1.0);
  };
  addShape(shapes, {v, p1, cutOn(p1), cutOn(p2), p2}, minArea);
}

void addLoopShapes(std::vector<EPolygonWH>& shapes, std::vector<Edge>& edges,
                   const AllowanceOptions& opt, double minArea) {
  const size_t m = edges.size();
  if (m < 2) return;
  double wmax = 0;
  for (const auto& e : edges) wmax = std::max(wmax, e.w);
  // A hundredth of the allowances off the line (0.2 mm at 10 + 10 mm): still flush when pressed.
  const double tol = 0.01 * 2 * wmax;
  for (size_t i = 0; i < m; ++i) {
    const size_t j = (i + 1) % m;
    addCorner(shapes, edges[i], edges[j], straightRun(edges, i, false, tol), straightRun(edges, j, true, tol), opt,
              minArea);
  }
  for (const auto& e : edges) {
    if (e.w <= 0) continue;
    std::vector<Vec2d> quad = {e.a, e.a + e.n * e.w, e.b + e.n * e.w, e.b};
    quad.insert(quad.end(), e.via.rbegin(), e.via.rend());
    for (const auto& c : e.clips) {
      quad = clipHalfPlane(quad, c.p, c.n);
      snapTo(quad, c.shared, snapDistance(e.w));
    }
    addShape(shapes, quad, minArea);
  }
}

EPolygon toExact(const std::vector<Vec2d>& poly) {
  EPolygon e;
  for (const auto& p : poly) e.push_back(EPoint(p[0], p[1]));
  return e;
}

std::vector<Vec2d> dedupe(const std::vector<Vec2d>& poly, double eps) {
  std::vector<Vec2d> q;
  for (const auto& p : poly)
    if (q.empty() || (p - q.back()).norm() > eps) q.push_back(p);
  while (q.size() > 1 && (q.front() - q.back()).norm() <= eps) q.pop_back();
  return q;
}

}  // namespace

double signedArea(const std::vector<Vec2d>& poly) {
  double a = 0;
  const size_t n = poly.size();
  for (size_t i = 0; i < n; ++i) a += cross(poly[i], poly[(i + 1) % n]);
  return 0.5 * a;
}

bool isSimplePolygon(const std::vector<Vec2d>& polygon) {
  if (polygon.size() < 3) return false;
  using EK = CGAL::Exact_predicates_exact_constructions_kernel;
  CGAL::Polygon_2<EK> p;
  for (const auto& v : polygon) p.push_back(EK::Point_2(v[0], v[1]));
  return p.is_simple();
}

Vec2d reflectAcross(const Vec2d& p, const Vec2d& a, const Vec2d& b) {
  Vec2d d = b - a;
  const double len = d.norm();
  if (len == 0) return p;
  d /= len;
  const Vec2d r = p - a;
  const double along = r | d;
  const Vec2d foot = a + d * along;
  const Vec2d off = p - foot;
  // Points on the line stay put exactly, so mirrored halves share their fold edge.
  if (off.norm() <= 1e-12 * std::max(1.0, r.norm())) return p;
  return foot - off;
}

AllowanceOutline computePolygonAllowance(const PolygonAllowanceInput& in, const AllowanceOptions& opt) {
  AllowanceOutline out;
  // Scale of the problem, for tolerances that work from microns to kilometres.
  double diag = 0;
  {
    Vec2d lo(std::numeric_limits<double>::max()), hi(-std::numeric_limits<double>::max());
    for (const auto& p : in.polygon) {
      lo.minimize(p);
      hi.maximize(p);
    }
    if (!in.polygon.empty()) diag = (hi - lo).norm();
    double wmax = 0;
    for (double w : in.width) wmax = std::max(wmax, w);
    diag = std::max(diag, wmax);
  }
  for (double w : in.width)
    if (!(w >= 0) || !std::isfinite(w)) {
      out.status = Status::failure(ExitCode::BadInput, "allowance width must be a finite number >= 0");
      return out;
    }
  const double eps = 1e-12 * std::max(diag, 1e-300);
  std::vector<Vec2d> seam = dedupe(in.polygon, eps);
  if (seam.size() < 3 || !(diag > 0) || std::abs(signedArea(seam)) <= 1e-12 * diag * diag) {
    out.status = Status::failure(ExitCode::BadInput, "piece outline is degenerate (fewer than 3 distinct points or zero area)");
    return out;
  }
  if (!isSimplePolygon(seam)) {
    out.status = Status::failure(ExitCode::BadInput, "piece outline is not a simple polygon in pattern space");
    return out;
  }
  const double minArea = 1e-14 * diag * diag;

  std::vector<EPolygonWH> shapes;
  {
    EPolygon outer = toExact(seam);
    if (outer.orientation() == CGAL::CLOCKWISE) outer.reverse_orientation();
    EPolygonWH pwh(outer);
    for (const auto& h : in.holes) {
      auto hh = dedupe(h, eps);
      if (hh.size() < 3 || !isSimplePolygon(hh)) continue;
      EPolygon eh = toExact(hh);
      if (eh.orientation() == CGAL::COUNTERCLOCKWISE) eh.reverse_orientation();
      pwh.add_hole(eh);
    }
    shapes.push_back(pwh);
  }
  // Corner directions see through wiggles below a hundredth of the allowance (0.1 mm at
  // 10 mm: far below cutting precision).
  auto straightFor = [&](const std::vector<double>& w) {
    double wmax = 0;
    for (double x : w) wmax = std::max(wmax, x);
    return std::max(1e3 * eps, std::max(0.0, opt.simplify) * wmax);
  };
  auto outerEdges = makeEdges(in.polygon, in.width, in.corner, in.foldsBack, in.endsRange, in.order, eps, straightFor(in.width));
  addLoopShapes(shapes, outerEdges, opt, minArea);
  for (size_t h = 0; h < in.holes.size(); ++h) {
    const std::vector<double> w = h < in.holeWidth.size() ? in.holeWidth[h] : std::vector<double>();
    auto holeEdges = makeEdges(in.holes[h], w, {}, {}, {}, {}, eps, straightFor(w));
    addLoopShapes(shapes, holeEdges, opt, minArea);
  }

  std::vector<EPolygonWH> seamShapes = {shapes.front()};
  if (in.fold) {
    const Vec2d a = (*in.fold)[0], b = (*in.fold)[1];
    auto mirrorShape = [&](const EPolygonWH& s) {
      auto mirrorPoly = [&](const EPolygon& p) {
        EPolygon q;
        for (auto it = p.vertices_begin(); it != p.vertices_end(); ++it) {
          const Vec2d r = reflectAcross(Vec2d(CGAL::to_double(it->x()), CGAL::to_double(it->y())), a, b);
          q.push_back(EPoint(r[0], r[1]));
        }
        q.reverse_orientation();
        return q;
      };
      EPolygonWH m(mirrorPoly(s.outer_boundary()));
      for (auto h = s.holes_begin(); h != s.holes_end(); ++h) m.add_hole(mirrorPoly(*h));
      return m;
    };
    const size_t count = shapes.size();
    for (size_t i = 0; i < count; ++i) {
      EPolygonWH m = mirrorShape(shapes[i]);
      if (m.outer_boundary().is_simple()) shapes.push_back(m);
    }
    EPolygonWH ms = mirrorShape(seamShapes.front());
    if (ms.outer_boundary().is_simple()) seamShapes.push_back(ms);
    out.foldLine = std::array<Vec2d, 2>{a, b};
  }

  auto unite = [](const std::vector<EPolygonWH>& parts, std::vector<Vec2d>& outerOut,
                  std::vector<std::vector<Vec2d>>& holesOut) {
    EPolygonSet set;
    set.join(parts.begin(), parts.end());
    std::vector<EPolygonWH> res;
    set.polygons_with_holes(std::back_inserter(res));
    // A piece is connected and every shape touches it, so there is one component; keep the
    // largest should rounding ever leave a crumb.
    const EPolygonWH* best = nullptr;
    K::FT bestArea = 0;
    for (const auto& r : res) {
      if (r.is_unbounded()) continue;
      const K::FT ar = r.outer_boundary().area();
      if (!best || ar > bestArea) {
        best = &r;
        bestArea = ar;
      }
    }
    if (!best) return false;
    outerOut = toDouble(best->outer_boundary());
    for (auto h = best->holes_begin(); h != best->holes_end(); ++h) holesOut.push_back(toDouble(*h));
    return true;
  };

  std::vector<Vec2d> cut, seamOuter;
  std::vector<std::vector<Vec2d>> cutHoles, seamHoles;
  if (!unite(shapes, cut, cutHoles) || !unite(seamShapes, seamOuter, seamHoles)) {
    out.status = Status::failure(ExitCode::Internal, "allowance union produced no polygon");
    return out;
  }
  // 1e-6 of the piece size (a few µm on a garment piece): far below cutting precision.
  const double tol = 1e-6 * diag;
  // The seam line is cleaned first and the cut keeps its vertices; then the seam line gets
  // back the piece vertices the cut kept. So where the cut runs on the seam line (free
  // edges cut on the line) both have the same vertices. Cleaned independently they
  // differed by up to `tol` there: two constraints a hair apart, which fabric meshing
  // resolved with millions of nodes (a tee-like panel turned by 33°, 1 µm input noise).
  const std::vector<Vec2d> rawSeam = seamOuter;
  const std::vector<std::vector<Vec2d>> rawSeamHoles = seamHoles;
  {
    auto cleaned = cleanRounded(seamOuter, tol);
    if (cleaned.size() >= 3 && isSimplePolygon(cleaned)) seamOuter = std::move(cleaned);
    for (auto& h : seamHoles) {
      auto c = cleanRounded(h, tol);
      if (c.size() >= 3 && isSimplePolygon(c)) h = std::move(c);
    }
  }
  PointSet onSeam;
  for (const auto& q : seamOuter) onSeam.insert({q[0], q[1]});
  for (const auto& h : seamHoles)
    for (const auto& q : h) onSeam.insert({q[0], q[1]});
  {
    auto cleaned = cleanRounded(cut, tol, &onSeam);
    if (cleaned.size() >= 3 && isSimplePolygon(cleaned)) cut = std::move(cleaned);
    else cut = cleanRounded(std::move(cut), 1e-12 * diag, &onSeam);
  }
  {
    // A hole that cleaning collapses (fewer than 3 vertices left) is a hairline gap, not a
    // hole: two offset shapes whose common side was computed twice in doubles leave a slit
    // a few ulps wide between them (seen on the collar yoke's neckline allowance: ~30 radial
    // slits 8 mm long and 1e-13 mm wide). Nobody can cut it, and the fabric mesher would
    // refine towards its width without end, so the cut piece fills it.
    // A hole that holds no hole of the piece is a pocket enclosed by allowances (or the
    // thin gap between a merged edge's quad and its boundary): no cutter cuts it either.
    std::vector<EPolygon> pieceHoles;
    for (const auto& h : seamHoles) pieceHoles.push_back(toExact(h));
    auto holdsPieceHole = [&](const std::vector<Vec2d>& h) {
      const EPoint p(h[0][0], h[0][1]);
      for (const auto& ph : pieceHoles)
        if (ph.size() >= 3 && ph.is_simple() && ph.bounded_side(p) != CGAL::ON_UNBOUNDED_SIDE) return true;
      return false;
    };
    std::vector<std::vector<Vec2d>> kept;
    for (auto& h : cutHoles) {
      auto cleaned = cleanRounded(h, tol, &onSeam);
      if (cleaned.size() < 3 || !holdsPieceHole(cleaned)) continue;
      kept.push_back(isSimplePolygon(cleaned) ? std::move(cleaned) : std::move(h));
    }
    cutHoles = std::move(kept);
  }
  {
    PointSet onCut;
    for (const auto& q : cut) onCut.insert({q[0], q[1]});
    for (const auto& h : cutHoles)
      for (const auto& q : h) onCut.insert({q[0], q[1]});
    auto restore = [&](const std::vector<Vec2d>& raw, std::vector<Vec2d>& cleaned) {
      if (raw.size() == cleaned.size()) return;
      PointSet have;
      for (const auto& q : cleaned) have.insert({q[0], q[1]});
      std::vector<Vec2d> back;
      for (const auto& q : raw)
        if (contains(&have, q) || contains(&onCut, q)) back.push_back(q);
      if (back.size() != cleaned.size() && isSimplePolygon(back)) cleaned = std::move(back);
    };
    restore(rawSeam, seamOuter);
    for (size_t h = 0; h < seamHoles.size(); ++h) restore(rawSeamHoles[h], seamHoles[h]);
  }
  if (signedArea(cut) < 0) std::reverse(cut.begin(), cut.end());
  if (!isSimplePolygon(cut)) {
    out.cut = cut;
    out.status = Status::failure(ExitCode::Internal, "allowance outline is not simple after rounding");
    return out;
  }
  out.cut = std::move(cut);
  out.cutHoles = std::move(cutHoles);
  out.seamLine = std::move(seamOuter);
  out.seamHoles = std::move(seamHoles);
  out.area = signedArea(out.cut);
  for (const auto& h : out.cutHoles) out.area -= std::abs(signedArea(h));
  return out;
}

AllowanceOutline computeAllowanceOutline(const Piece& piece, int pieceIndex,
                                         const PieceAllowanceInput& input,
                                         const AllowanceOptions& options) {
  AllowanceOutline fail;
  fail.piece = pieceIndex;
  const std::string where = "piece '" + piece.name + "'";
  if (!(input.defaultWidth >= 0) || !std::isfinite(input.defaultWidth)) {
    fail.status = Status::failure(ExitCode::BadInput, where + ": default allowance must be >= 0");
    return fail;
  }
  int outerLoop = -1;
  for (size_t l = 0; l < piece.boundary.size(); ++l)
    if (piece.boundary[l].outer) outerLoop = static_cast<int>(l);
  if (outerLoop < 0) {
    fail.status = Status::failure(ExitCode::BadInput, where + ": has no boundary loop");
    return fail;
  }
  const size_t nl = piece.boundary.size();
  std::vector<std::vector<double>> width(nl);
  std::vector<std::vector<AllowanceCorner>> corner(nl);
  std::vector<std::vector<char>> folds(nl), ends(nl);
  std::vector<std::vector<int>> order(nl);
  for (size_t l = 0; l < nl; ++l) {
    const size_t n = piece.boundary[l].vertices.size();
    width[l].assign(n, input.defaultWidth);
    corner[l].assign(n, AllowanceCorner::Mitre);
    folds[l].assign(n, 0);
    ends[l].assign(n, 0);
    order[l].assign(n, 0);
  }
  // Edges not covered by any spec form free runs; a corner between a spec and a free run
  // (or between two specs) is a range boundary.
  std::vector<std::vector<int>> owner(nl);
  for (size_t l = 0; l < nl; ++l) owner[l].assign(piece.boundary[l].vertices.size(), -1);
  auto checkRange = [&](const BoundaryRange& r, const std::string& what) -> bool {
    if (r.loop < 0 || r.loop >= static_cast<int>(nl)) {
      fail.status = Status::failure(ExitCode::BadInput, where + ": " + what + " names boundary loop " +
                                                            std::to_string(r.loop) + ", which does not exist");
      return false;
    }
    const int n = static_cast<int>(piece.boundary[r.loop].vertices.size());
    if (r.start < 0 || r.start >= n || r.segments < 1 || r.segments > n) {
      fail.status = Status::failure(ExitCode::BadInput, where + ": " + what + " is outside its boundary loop (start " +
                                                            std::to_string(r.start) + ", " + std::to_string(r.segments) +
                                                            " segments, loop has " + std::to_string(n) + ")");
      return false;
    }
    return true;
  };
  for (size_t s = 0; s < input.specs.size(); ++s) {
    const auto& sp = input.specs[s];
    const std::string what = "allowance " + std::to_string(s);
    if (!checkRange(sp.range, what)) return fail;
    if (!(sp.width >= 0) || !std::isfinite(sp.width)) {
      fail.status = Status::failure(ExitCode::BadInput, where + ": " + what + ": width must be >= 0 mm");
      return fail;
    }
    const int n = static_cast<int>(piece.boundary[sp.range.loop].vertices.size());
    for (int k = 0; k < sp.range.segments; ++k) {
      const int e = (sp.range.start + k) % n;
      width[sp.range.loop][e] = sp.width;
      corner[sp.range.loop][e] = sp.corner;
      folds[sp.range.loop][e] = sp.foldsBack;
      order[sp.range.loop][e] = sp.order;
      owner[sp.range.loop][e] = static_cast<int>(s);
    }
  }
  std::optional<std::array<Vec2d, 2>> foldLine;
  if (input.folds.size() > 1) {
    fail.status = Status::failure(ExitCode::BadInput, where + ": more than one cut-on-fold line");
    return fail;
  }
  double diag = 0;
  {
    Vec2d lo(1e300), hi(-1e300);
    for (int v : piece.boundary[outerLoop].vertices) {
      lo.minimize(piece.pattern(v));
      hi.maximize(piece.pattern(v));
    }
    diag = (hi - lo).norm();
  }
  for (const auto& f : input.folds) {
    if (!checkRange(f, "cut-on-fold line")) return fail;
    if (f.loop != outerLoop) {
      fail.status = Status::failure(ExitCode::BadInput, where + ": cut-on-fold line must lie on the outer boundary");
      return fail;
    }
    const auto vs = rangeVertices(piece, f);
    const Vec2d a = piece.pattern(vs.front()), b = piece.pattern(vs.back());
    const double len = (b - a).norm();
    if (len <= 1e-9 * diag || f.segments == static_cast<int>(piece.boundary[outerLoop].vertices.size())) {
      fail.status = Status::failure(ExitCode::BadInput, where + ": cut-on-fold line has no length");
      return fail;
    }
    for (int v : vs)
      if (std::abs(cross(b - a, piece.pattern(v) - a)) / len > 1e-4 * diag + 1e-9) {
        fail.status = Status::failure(ExitCode::BadInput, where + ": cut-on-fold range is not straight");
        return fail;
      }
    const int n = static_cast<int>(piece.boundary[outerLoop].vertices.size());
    for (int k = 0; k < f.segments; ++k) {
      const int e = (f.start + k) % n;
      width[outerLoop][e] = 0;
      folds[outerLoop][e] = 0;
      owner[outerLoop][e] = -2;
    }
    foldLine = std::array<Vec2d, 2>{a, b};
  }
  for (size_t l = 0; l < nl; ++l) {
    const size_t n = owner[l].size();
    for (size_t e = 0; e < n; ++e) ends[l][e] = owner[l][e] != owner[l][(e + 1) % n];
    // A loop owned by one spec has its range end at the spec's start.
    bool any = false;
    for (size_t e = 0; e < n; ++e) any = any || ends[l][e];
    if (!any && n > 0) {
      for (const auto& sp : input.specs)
        if (sp.range.loop == static_cast<int>(l)) ends[l][(sp.range.start + n - 1) % n] = 1;
    }
  }
  PolygonAllowanceInput pin;
  for (int v : piece.boundary[outerLoop].vertices) pin.polygon.push_back(piece.pattern(v));
  pin.width = width[outerLoop];
  pin.corner = corner[outerLoop];
  pin.foldsBack = folds[outerLoop];
  pin.order = order[outerLoop];
  pin.endsRange = ends[outerLoop];
  for (size_t l = 0; l < nl; ++l) {
    if (static_cast<int>(l) == outerLoop) continue;
    std::vector<Vec2d> h;
    for (int v : piece.boundary[l].vertices) h.push_back(piece.pattern(v));
    pin.holes.push_back(h);
    pin.holeWidth.push_back(width[l]);
  }
  pin.fold = foldLine;
  AllowanceOutline out = computePolygonAllowance(pin, options);
  out.piece = pieceIndex;
  if (!out.status.ok()) {
    out.status.message = where + ": " + out.status.message;
    return out;
  }
  // Notches at both ends of every seam run with an allowance.
  for (const auto& sp : input.specs) {
    if (sp.width <= 0) continue;
    const auto vs = rangeVertices(piece, sp.range);
    const bool closed = sp.range.segments == static_cast<int>(piece.boundary[sp.range.loop].vertices.size());
    if (closed) continue;  // a whole loop has no ends
    auto addNotch = [&](int v0, int v1, int atIndex) {
      const Vec2d p0 = piece.pattern(v0), p1 = piece.pattern(v1);
      Vec2d d = p1 - p0;
      if (d.norm() <= 0) return;
      d.normalize();
      const Vec2d n = rightNormal(d);
      Notch nt;
      nt.seamPoint = piece.pattern(atIndex);
      nt.cutPoint = nt.seamPoint + n * sp.width;
      nt.inward = -n;
      nt.length = std::min(options.notchLength, sp.width);
      out.notches.push_back(nt);
    };
    // First non-degenerate edge at each end.
    size_t i0 = 0;
    while (i0 + 1 < vs.size() && (piece.pattern(vs[i0 + 1]) - piece.pattern(vs[i0])).norm() == 0) ++i0;
    if (i0 + 1 < vs.size()) addNotch(vs[i0], vs[i0 + 1], vs.front());
    size_t i1 = vs.size() - 1;
    while (i1 > 0 && (piece.pattern(vs[i1]) - piece.pattern(vs[i1 - 1])).norm() == 0) --i1;
    if (i1 > 0) addNotch(vs[i1 - 1], vs[i1], vs.back());
  }
  if (foldLine) {
    const size_t n = out.notches.size();
    for (size_t i = 0; i < n; ++i) {
      Notch m = out.notches[i];
      m.seamPoint = reflectAcross(m.seamPoint, (*foldLine)[0], (*foldLine)[1]);
      m.cutPoint = reflectAcross(m.cutPoint, (*foldLine)[0], (*foldLine)[1]);
      m.inward = reflectAcross(m.inward, Vec2d(0, 0), (*foldLine)[1] - (*foldLine)[0]);
      out.notches.push_back(m);
    }
  }
  return out;
}

}  // namespace trueseams
