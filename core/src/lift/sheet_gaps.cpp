#include "trueseams/lift/sheet_gaps.h"

#include <algorithm>
#include <cmath>

#include "trueseams/util/error.h"
#include "trueseams/util/radix_sort.h"

namespace trueseams {
namespace lift {

Vec3d closestPointOnTriangle(const Vec3d& p, const Vec3d& a, const Vec3d& b, const Vec3d& c) {
  const Vec3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab | ap, d2 = ac | ap;
  if (d1 <= 0 && d2 <= 0) return a;
  const Vec3d bp = p - b;
  const double d3 = ab | bp, d4 = ac | bp;
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + (d1 / (d1 - d3)) * ab;
  const Vec3d cp = p - c;
  const double d5 = ab | cp, d6 = ac | cp;
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + (d2 / (d2 - d6)) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  const double den = va + vb + vc;
  if (!(std::abs(den) > 0)) return a;  // degenerate triangle: its first corner
  return a + (vb / den) * ab + (vc / den) * ac;
}

std::vector<SheetGap> facingSheetGaps(const SeamedSurface& surface, const std::vector<Vec3d>& reference,
                                      const std::vector<double>& below, const std::vector<double>& above,
                                      const SheetGapOptions& options) {
  const size_t nt = surface.triangles.size(), nv = surface.points.size();
  TRUESEAMS_ASSERT(reference.size() == nv, "one reference normal per surface vertex");
  TRUESEAMS_ASSERT(below.size() == nt && above.size() == nt, "one height range per surface triangle");
  TRUESEAMS_ASSERT(options.fraction > 0 && options.fraction <= 1, "SheetGapOptions::fraction in (0, 1]");
  std::vector<SheetGap> out;
  // Per vertex, the deepest and highest node its triangles carry.
  std::vector<double> hb(nv, 0.0), ha(nv, 0.0);
  for (size_t t = 0; t < nt; ++t) {
    TRUESEAMS_ASSERT(std::isfinite(below[t]) && below[t] >= 0 && std::isfinite(above[t]) && above[t] >= 0,
                     "height ranges must be finite and >= 0");
    for (int v : surface.triangles[t]) {
      hb[v] = std::max(hb[v], below[t]);
      ha[v] = std::max(ha[v], above[t]);
    }
  }
  // Beyond h/κ a facing sheet cannot bind (the bound reaches 1).
  double reach = 0;
  for (size_t v = 0; v < nv; ++v) reach = std::max(reach, std::max(hb[v], ha[v]) / options.fraction);
  if (!(reach > 0)) return out;

  // Triangles filed in a uniform grid, as sorted (cell, triangle): one no wider than 99
  // triangles in 100 under the cell of its bounding box's low corner (a query looks that
  // much further down), a wider one under every cell its box touches. Cells at least
  // `reach` and that typical width wide: a triangle in one cell or a few, a drape's rare
  // large ones (a CAD export's flat panel) in a few, not in thousands.
  std::vector<std::array<Vec3d, 2>> box(nt);  // bounding box per triangle
  std::vector<double> extent(nt);
  for (size_t t = 0; t < nt; ++t) {
    const auto& tri = surface.triangles[t];
    Vec3d lo = surface.points[tri[0]], hi = lo;
    for (int k = 1; k < 3; ++k) {
      lo.minimize(surface.points[tri[k]]);
      hi.maximize(surface.points[tri[k]]);
    }
    box[t] = {lo, hi};
    extent[t] = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
  }
  double typical = 0;
  if (!extent.empty()) {
    std::vector<double> sorted = extent;
    auto at = sorted.begin() + static_cast<std::ptrdiff_t>(0.99 * (sorted.size() - 1));
    std::nth_element(sorted.begin(), at, sorted.end());
    typical = *at;
  }
  const double cell = std::max(reach, typical);
  auto key = [](long long i, long long j, long long k) {
    return ((i & 0x1FFFFF) << 42) | ((j & 0x1FFFFF) << 21) | (k & 0x1FFFFF);
  };
  auto coord = [&](double x) { return static_cast<long long>(std::floor(x / cell)); };
  std::vector<Vec3d> normal(nt, Vec3d(0, 0, 0));
  std::vector<std::pair<long long, int>> filed;
  for (size_t t = 0; t < nt; ++t) {
    const auto& tri = surface.triangles[t];
    const Vec3d& a = surface.points[tri[0]];
    const Vec3d& b = surface.points[tri[1]];
    const Vec3d& c = surface.points[tri[2]];
    const Vec3d n = OpenMesh::cross(b - a, c - a);
    const double l = n.norm();
    if (!(l > 0)) continue;  // degenerate: no side to face
    normal[t] = n / l;
    const auto& [lo, hi] = box[t];
    if (extent[t] <= typical) {
      filed.push_back({key(coord(lo[0]), coord(lo[1]), coord(lo[2])), static_cast<int>(t)});
      continue;
    }
    for (long long i = coord(lo[0]); i <= coord(hi[0]); ++i)
      for (long long j = coord(lo[1]); j <= coord(hi[1]); ++j)
        for (long long k = coord(lo[2]); k <= coord(hi[2]); ++k) filed.push_back({key(i, j, k), static_cast<int>(t)});
  }
  // Keys are >= 0 (21 bits an axis), made in increasing triangle: the order std::sort gives.
  radixSortStable(filed, [](const std::pair<long long, int>& e) { return static_cast<std::uint64_t>(e.first); });
  // Per cell, the cone of its triangles' normals: a cell whose every normal lies within
  // acos(facingDot) of N̄_v holds nothing facing v (on a smooth drape: every cell).
  const double facingAngle = std::acos(std::clamp(options.facingDot, -1.0, 1.0));
  struct Cell {
    long long key;
    int begin, end;
    Vec3d axis;
    double spread;  // radians: no normal of the cell lies farther from axis
    double minCos;  // skip the cell for an N̄ with N̄·axis >= minCos (2: never)
  };
  std::vector<Cell> cells;
  for (size_t i = 0; i < filed.size();) {
    size_t j = i;
    Vec3d sum(0, 0, 0);
    for (; j < filed.size() && filed[j].first == filed[i].first; ++j) sum += normal[filed[j].second];
    Cell c{filed[i].first, static_cast<int>(i), static_cast<int>(j), Vec3d(0, 0, 0), M_PI, 2.0};
    if (sum.norm() > 1e-9) {
      c.axis = sum / sum.norm();
      double minDot = 1;
      for (size_t k = i; k < j; ++k) minDot = std::min(minDot, c.axis | normal[filed[k].second]);
      // Every normal lies within `spread` of the axis; none faces N̄ when
      // angle(axis, N̄) + spread <= facingAngle.
      c.spread = std::acos(std::clamp(minDot, -1.0, 1.0));
      if (c.spread < facingAngle) c.minCos = std::cos(facingAngle - c.spread);
    }
    cells.push_back(c);
    i = j;
  }

  auto findCell = [&](long long kk) -> const Cell* {
    auto ct = std::lower_bound(cells.begin(), cells.end(), kk, [](const Cell& c, long long q) { return c.key < q; });
    return ct != cells.end() && ct->key == kk ? &*ct : nullptr;
  };
  // A vertex's query reaches from its cell 2 cells down to 1 up (r + typical <= 2 cells).
  // One cone round every normal filed there, per cell of vertices: a vertex whose N̄ lies
  // within acos(facingDot) of all of it meets nothing facing it, with one test (a smooth
  // drape: every vertex).
  auto around = [&](long long ci, long long cj, long long ck) {
    Vec3d sum(0, 0, 0);
    std::vector<const Cell*> in;
    for (long long i = ci - 2; i <= ci + 1; ++i)
      for (long long j = cj - 2; j <= cj + 1; ++j)
        for (long long k = ck - 2; k <= ck + 1; ++k)
          if (const Cell* c = findCell(key(i, j, k))) {
            in.push_back(c);
            sum += c->axis * static_cast<double>(c->end - c->begin);
          }
    Cell cone{0, 0, 0, Vec3d(0, 0, 0), 0.0, in.empty() ? -2.0 : 2.0};  // nothing filed: skip all
    if (!(sum.norm() > 1e-9)) return cone;
    cone.axis = sum / sum.norm();
    for (const Cell* c : in) cone.spread = std::max(cone.spread, std::acos(std::clamp(cone.axis | c->axis, -1.0, 1.0)) + c->spread);
    if (cone.spread < facingAngle) cone.minCos = std::cos(facingAngle - cone.spread);
    return cone;
  };
  std::vector<std::pair<long long, int>> queries;
  for (size_t v = 0; v < nv; ++v)
    if (hb[v] > 0 || ha[v] > 0)
      queries.push_back({key(coord(surface.points[v][0]), coord(surface.points[v][1]), coord(surface.points[v][2])), static_cast<int>(v)});
  radixSortStable(queries, [](const std::pair<long long, int>& e) { return static_cast<std::uint64_t>(e.first); });
  Cell cone{};
  for (size_t qi = 0; qi < queries.size(); ++qi) {
    const size_t v = static_cast<size_t>(queries[qi].second);
    if (qi == 0 || queries[qi].first != queries[qi - 1].first) {
      const Vec3d& x = surface.points[v];
      cone = around(coord(x[0]), coord(x[1]), coord(x[2]));
    }
    if ((cone.axis | reference[v]) >= cone.minCos) continue;
    const Vec3d& x = surface.points[v];
    const Vec3d& nref = reference[v];
    const double r = std::max(hb[v], ha[v]) / options.fraction;
    // Nearest facing point on each side: [0] below v, [1] above.
    std::array<double, 2> best{{r, r}};
    std::array<Vec3d, 2> dir{{Vec3d(0, 0, 0), Vec3d(0, 0, 0)}};
    std::array<bool, 2> found{{false, false}};
    std::array<int, 2> bestTriangle{{-1, -1}};
    // The cells that can hold a triangle within r of x (at most three per axis).
    const double down = r + typical;
    for (long long i = coord(x[0] - down); i <= coord(x[0] + r); ++i)
      for (long long j = coord(x[1] - down); j <= coord(x[1] + r); ++j)
        for (long long k = coord(x[2] - down); k <= coord(x[2] + r); ++k) {
          const Cell* ct = findCell(key(i, j, k));
          if (!ct || (ct->axis | nref) >= ct->minCos) continue;
          for (int at = ct->begin; at < ct->end; ++at) {
            const int t = filed[at].second;
            const auto& tri = surface.triangles[t];
            if (tri[0] == int(v) || tri[1] == int(v) || tri[2] == int(v)) continue;
            const Vec3d& nt3 = normal[t];
            if (!((nt3 | nref) < options.facingDot)) continue;  // v's own sheet, or not facing
            // A triangle whose box lies farther than both sides' best cannot beat either
            // (nor tie: ties need the same distance).
            {
              const auto& [blo, bhi] = box[t];
              double d2 = 0;
              for (int c = 0; c < 3; ++c) {
                const double e = std::max({0.0, blo[c] - x[c], x[c] - bhi[c]});
                d2 += e * e;
              }
              const double worst = std::max(best[0], best[1]);
              if (d2 > worst * worst) continue;
            }
            const Vec3d q = closestPointOnTriangle(x, surface.points[tri[0]], surface.points[tri[1]],
                                                   surface.points[tri[2]]);
            const Vec3d d = q - x;
            const double g = d.norm();
            // Coincident sheets: the gap has no direction; the sheet's own normal gives it
            // (below v when the sheet's outside faces away from v's inside).
            const Vec3d u = g > 1e-12 ? d / g : -nref;
            const int side = (u | nref) < 0 ? 0 : 1;
            // Facing: v lies on the triangle's inner side for a sheet below (insides face
            // each other), on its outer side for a sheet above.
            const double across = u | nt3;
            if (side == 0 ? !(across > 0) : !(across < 0)) continue;
            // Ties go to the lowest triangle: the same answer in any filing order.
            if (g < best[side] || (g == best[side] && (!found[side] || t < bestTriangle[side]))) {
              best[side] = g;
              dir[side] = u;
              bestTriangle[side] = t;
              found[side] = true;
            }
          }
        }
    for (int side = 0; side < 2; ++side) {
      if (!found[side]) continue;
      const double h = side == 0 ? hb[v] : ha[v];
      if (!(h > 0)) continue;
      const double bound = options.fraction * best[side] / h;
      if (bound >= 1) continue;
      SheetGap sg;
      sg.vertex = static_cast<int>(v);
      // Below: the offset moves along −N, towards the sheet when N·(x − q) > 0.
      sg.direction = side == 0 ? -dir[side] : dir[side];
      sg.bound = bound;
      sg.gap = best[side];
      out.push_back(sg);
      // ... and the layer's depth under (or height over) its own sheet, N·N̄ on both
      // sides: on a wedge opening into the fold the nearest point's direction leans off
      // v's normal, and a layer bounded along it alone still reaches through the other
      // sheet (the flat-packed shirt's right underarm at κ = 0.5: 69 intersecting pairs
      // with the first bound alone, 17 with both).
      sg.direction = nref;
      out.push_back(sg);
    }
  }
  std::stable_sort(out.begin(), out.end(), [](const SheetGap& a, const SheetGap& b) { return a.vertex < b.vertex; });
  return out;
}

}  // namespace lift
}  // namespace trueseams
