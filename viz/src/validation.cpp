// The checks behind trueseams-validate. Broad phase: a hashed uniform grid over per-face
// boxes (see forEachBoxPair), in parallel with TBB. Narrow phase: cheap exact rejections
// on shared vertices and plane sides first, then CGAL's exact do_intersect on Epick
// triangles, the same decision procedure as Polygon_mesh_processing::self_intersections
// (shared edge: coplanar fold; shared vertex: opposite edge pierces the other face).
#include "trueseams/validate/validation.h"

#include "trueseams/geometry/triangle_crossing.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/box_intersection_d.h>
#include <CGAL/intersections.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>
#include <numeric>
#include <set>

#ifdef TRUESEAMS_HAVE_TBB
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>
#endif

namespace trueseams::validate {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_3;
using Triangle = K::Triangle_3;
using Segment = K::Segment_3;
using V3 = std::array<double, 3>;

V3 sub(const V3& a, const V3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
V3 add(const V3& a, const V3& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
V3 mul(const V3& a, double s) { return {a[0] * s, a[1] * s, a[2] * s}; }
double dot(const V3& a, const V3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
V3 cross(const V3& a, const V3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double norm(const V3& a) { return std::sqrt(dot(a, a)); }

Point toPoint(const V3& p) { return Point(p[0], p[1], p[2]); }

// An axis-aligned box in float with outward rounding, 28 bytes: the segment tree sorts
// and copies these many times, so their size matters.
struct FaceBox {
  using NT = float;
  using ID = std::uint32_t;
  float lo[3], hi[3];
  std::uint32_t fid;
  static int dimension() { return 3; }
  float min_coord(int d) const { return lo[d]; }
  float max_coord(int d) const { return hi[d]; }
  std::uint32_t id() const { return fid; }
};

FaceBox makeBox(const V3* p, int n, double inflate, std::uint32_t id) {
  FaceBox b;
  for (int d = 0; d < 3; ++d) {
    double lo = p[0][d], hi = p[0][d];
    for (int k = 1; k < n; ++k) lo = std::min(lo, p[k][d]), hi = std::max(hi, p[k][d]);
    lo -= inflate;
    hi += inflate;
    float flo = static_cast<float>(lo), fhi = static_cast<float>(hi);
    if (static_cast<double>(flo) > lo) flo = std::nextafter(flo, -std::numeric_limits<float>::infinity());
    if (static_cast<double>(fhi) < hi) fhi = std::nextafter(fhi, std::numeric_limits<float>::infinity());
    b.lo[d] = flo;
    b.hi[d] = fhi;
  }
  b.fid = id;
  return b;
}

// Closest points between segments p1q1 and p2q2 (Ericson, Real-Time Collision Detection 5.1.9).
double segmentSegmentDistance(const V3& p1, const V3& q1, const V3& p2, const V3& q2, V3* c1 = nullptr,
                              V3* c2 = nullptr) {
  const V3 d1 = sub(q1, p1), d2 = sub(q2, p2), r = sub(p1, p2);
  const double a = dot(d1, d1), e = dot(d2, d2), f = dot(d2, r);
  double s = 0, t = 0;
  const double eps = 1e-300;
  if (a <= eps && e <= eps) {
    s = t = 0;
  } else if (a <= eps) {
    s = 0;
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = dot(d1, r);
    if (e <= eps) {
      t = 0;
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = dot(d1, d2), denom = a * e - b * b;
      s = denom > 0 ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0) t = 0, s = std::clamp(-c / a, 0.0, 1.0);
      else if (t > 1) t = 1, s = std::clamp((b - c) / a, 0.0, 1.0);
    }
  }
  const V3 x1 = add(p1, mul(d1, s)), x2 = add(p2, mul(d2, t));
  if (c1) *c1 = x1;
  if (c2) *c2 = x2;
  return norm(sub(x1, x2));
}

// Closest point on triangle abc to p (Ericson 5.1.5).
V3 closestOnTriangle(const V3& p, const V3& a, const V3& b, const V3& c) {
  const V3 ab = sub(b, a), ac = sub(c, a), ap = sub(p, a);
  const double d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const V3 bp = sub(p, b);
  const double d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return add(a, mul(ab, d1 / (d1 - d3)));
  const V3 cp = sub(p, c);
  const double d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return add(a, mul(ac, d2 / (d2 - d6)));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return add(b, mul(sub(c, b), (d4 - d3) / ((d4 - d3) + (d5 - d6))));
  const double denom = 1.0 / (va + vb + vc);
  return add(a, add(mul(ab, vb * denom), mul(ac, vc * denom)));
}

// Distance between two triangles known not to intersect, with the closest points.
double triangleDistance(const V3* A, const V3* B, V3& ca, V3& cb) {
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 3; ++i) {
    V3 q = closestOnTriangle(A[i], B[0], B[1], B[2]);
    double d = norm(sub(A[i], q));
    if (d < best) best = d, ca = A[i], cb = q;
    q = closestOnTriangle(B[i], A[0], A[1], A[2]);
    d = norm(sub(B[i], q));
    if (d < best) best = d, ca = q, cb = B[i];
  }
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      V3 x1, x2;
      const double d = segmentSegmentDistance(A[i], A[(i + 1) % 3], B[j], B[(j + 1) % 3], &x1, &x2);
      if (d < best) best = d, ca = x1, cb = x2;
    }
  return best;
}

// f(i) for i < n, in parallel (chunks of `grain`) when asked and n exceeds `serialUpTo`.
template <typename F>
void forRange(std::size_t n, bool parallel, F&& f, std::size_t grain = 1024, std::size_t serialUpTo = 4096) {
#ifdef TRUESEAMS_HAVE_TBB
  if (parallel && n > serialUpTo) {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, grain), [&](const tbb::blocked_range<std::size_t>& r) {
      for (std::size_t i = r.begin(); i != r.end(); ++i) f(i);
    });
    return;
  }
#endif
  for (std::size_t i = 0; i < n; ++i) f(i);
}

template <typename T, typename Cmp>
void sortAll(std::vector<T>& v, bool parallel, Cmp cmp) {
#ifdef TRUESEAMS_HAVE_TBB
  if (parallel && v.size() > 10000) {
    tbb::parallel_sort(v.begin(), v.end(), cmp);
    return;
  }
#endif
  std::sort(v.begin(), v.end(), cmp);
}

struct Timer {
  std::chrono::steady_clock::time_point t = std::chrono::steady_clock::now();
  double lap() {
    auto now = std::chrono::steady_clock::now();
    double s = std::chrono::duration<double>(now - t).count();
    t = now;
    return s;
  }
};

// Broad phase: a hashed uniform grid. CGAL's segment tree (box_intersection_d) degrades
// badly on meshes whose boxes share many identical coordinates (any regular grid: 25 s
// for 2 M triangles here), so pairs are found by binning boxes into cells of about two
// typical box sizes, counting-sorted by cell hash. A pair is reported once,
// in the cell holding the low corner of the two boxes' overlap. Boxes spanning very many
// cells (rare: huge triangles next to tiny ones) go through CGAL's segment tree.
bool boxesOverlap(const FaceBox& a, const FaceBox& b) {
  return a.lo[0] <= b.hi[0] && b.lo[0] <= a.hi[0] && a.lo[1] <= b.hi[1] && b.lo[1] <= a.hi[1] &&
         a.lo[2] <= b.hi[2] && b.lo[2] <= a.hi[2];
}

template <typename Local, typename Test>
void forEachBoxPair(const std::vector<FaceBox>& boxes, bool parallel, std::vector<Local>& locals, Test&& test,
                    const std::function<void(double)>& tick = {}) {
  const std::size_t n = boxes.size();
  if (n < 2) return;
  // Cell size from the median box extent.
  std::vector<float> ext(n);
  for (std::size_t i = 0; i < n; ++i)
    ext[i] = std::max({boxes[i].hi[0] - boxes[i].lo[0], boxes[i].hi[1] - boxes[i].lo[1], boxes[i].hi[2] - boxes[i].lo[2]});
  std::nth_element(ext.begin(), ext.begin() + static_cast<std::ptrdiff_t>(n / 2), ext.end());
  double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
  for (const auto& b : boxes)
    for (int d = 0; d < 3; ++d) lo[d] = std::min(lo[d], double(b.lo[d])), hi[d] = std::max(hi[d], double(b.hi[d]));
  double cell = 2.0 * double(ext[n / 2]);
  const double span = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
  // At most 2^20 cells per axis (the packed key holds 21 bits per axis).
  cell = std::max({cell, span / double(1 << 20), 1e-30});
  std::vector<float>().swap(ext);
  const double inv = 1.0 / cell;
  auto cellOf = [&](double x, int d) {
    return static_cast<std::int64_t>(std::clamp(std::floor((x - lo[d]) * inv), 0.0, double((1 << 21) - 1)));
  };
  auto keyOf = [](std::int64_t x, std::int64_t y, std::int64_t z) {
    return static_cast<std::uint64_t>(x) | (static_cast<std::uint64_t>(y) << 21) | (static_cast<std::uint64_t>(z) << 42);
  };
  constexpr std::int64_t kMaxCells = 512;
  std::vector<std::uint32_t> count(n);
  std::vector<std::uint32_t> big;
  for (std::size_t i = 0; i < n; ++i) {
    std::int64_t c = 1;
    for (int d = 0; d < 3; ++d) c *= cellOf(boxes[i].hi[d], d) - cellOf(boxes[i].lo[d], d) + 1;
    if (c > kMaxCells) big.push_back(static_cast<std::uint32_t>(i)), c = 0;
    count[i] = static_cast<std::uint32_t>(c);
  }
  std::vector<std::uint64_t> first(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) first[i + 1] = first[i] + count[i];
  const std::size_t m = first[n];
  struct Entry {
    std::uint64_t key;
    std::uint32_t box;
  };
  // The sorted entries carry their box, so that the pair pass reads memory in order.
  struct SortedEntry {
    std::uint64_t key;
    FaceBox box;
  };
  std::vector<Entry> raw(m);
  // Buckets follow the cells' linear index (x fastest) modulo a table size, so that
  // neighbouring cells sit in neighbouring buckets and the pass walks memory in order.
  std::size_t tableSize = 2 * m + 1;
  const std::uint64_t nxCells = static_cast<std::uint64_t>(cellOf(hi[0], 0)) + 1,
                      nyCells = static_cast<std::uint64_t>(cellOf(hi[1], 1)) + 1;
  auto bucketOf = [&](std::uint64_t key) {
    const std::uint64_t x = key & 0x1FFFFF, y = (key >> 21) & 0x1FFFFF, z = key >> 42;
    return static_cast<std::size_t>((x + nxCells * (y + nyCells * z)) % tableSize);
  };
  forRange(n, parallel, [&](std::size_t i) {
    if (!count[i]) return;
    std::uint64_t w = first[i];
    const FaceBox& b = boxes[i];
    for (std::int64_t z = cellOf(b.lo[2], 2); z <= cellOf(b.hi[2], 2); ++z)
      for (std::int64_t y = cellOf(b.lo[1], 1); y <= cellOf(b.hi[1], 1); ++y)
        for (std::int64_t x = cellOf(b.lo[0], 0); x <= cellOf(b.hi[0], 0); ++x)
          raw[w++] = {keyOf(x, y, z), static_cast<std::uint32_t>(i)};
  });
  std::vector<std::uint32_t>().swap(count);
  std::vector<std::uint64_t>().swap(first);
  // Counting sort by bucket, moving the entries themselves.
  std::vector<std::uint32_t> bucketStart(tableSize + 1, 0);
  std::vector<std::uint32_t> bucketOfRaw(m);
  forRange(m, parallel, [&](std::size_t k) { bucketOfRaw[k] = static_cast<std::uint32_t>(bucketOf(raw[k].key)); });
  for (std::size_t k = 0; k < m; ++k) ++bucketStart[bucketOfRaw[k] + 1];
  for (std::size_t b = 0; b < tableSize; ++b) bucketStart[b + 1] += bucketStart[b];
  std::vector<SortedEntry> entries(m);
  {
    std::vector<std::uint32_t> fill(bucketStart.begin(), bucketStart.end() - 1);
    for (std::size_t k = 0; k < m; ++k) entries[fill[bucketOfRaw[k]]++] = {raw[k].key, boxes[raw[k].box]};
  }
  std::vector<Entry>().swap(raw);
  std::vector<std::uint32_t>().swap(bucketOfRaw);
  if (locals.empty()) locals.resize(1);
  auto runBuckets = [&](std::size_t b0, std::size_t b1, Local& out) {
    for (std::size_t b = b0; b < b1; ++b) {
      const std::uint32_t s = bucketStart[b], e = bucketStart[b + 1];
      for (std::uint32_t i = s; i < e; ++i) {
        const SortedEntry& ei = entries[i];
        const FaceBox& bi = ei.box;
        for (std::uint32_t j = i + 1; j < e; ++j) {
          const SortedEntry& ej = entries[j];
          if (ej.key != ei.key) continue;  // another cell hashed to this bucket
          const FaceBox& bj = ej.box;
          if (!boxesOverlap(bi, bj)) continue;
          const std::uint64_t home = keyOf(cellOf(std::max(bi.lo[0], bj.lo[0]), 0), cellOf(std::max(bi.lo[1], bj.lo[1]), 1),
                                           cellOf(std::max(bi.lo[2], bj.lo[2]), 2));
          if (home != ei.key) continue;  // reported in another cell
          test(bi.fid, bj.fid, out);
        }
      }
    }
  };
  // Progress in tenths of the entries, from whichever worker crosses the mark.
  std::atomic<std::size_t> done{0};
  std::atomic<int> reported{0};
  auto advance = [&](std::size_t count) {
    if (!tick) return;
    const std::size_t now = done += count;
    const int tenth = static_cast<int>(10 * now / std::max<std::size_t>(m, 1));
    int prev = reported.load();
    while (tenth > prev && tenth < 10)
      if (reported.compare_exchange_weak(prev, tenth)) {
        tick(tenth / 10.0);
        break;
      }
  };
#ifdef TRUESEAMS_HAVE_TBB
  if (parallel) {
    tbb::enumerable_thread_specific<Local> tls;
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, tableSize, 4096), [&](const tbb::blocked_range<std::size_t>& r) {
      runBuckets(r.begin(), r.end(), tls.local());
      advance(bucketStart[r.end()] - bucketStart[r.begin()]);
    });
    for (auto& l : tls) locals.push_back(std::move(l));
  } else
#endif
  {
    for (std::size_t b = 0; b < tableSize; b += 65536) {
      runBuckets(b, std::min(tableSize, b + 65536), locals.front());
      advance(bucketStart[std::min(tableSize, b + 65536)] - bucketStart[b]);
    }
  }
  // Big boxes (spanning many cells: huge triangles beside tiny ones) go through CGAL's
  // segment tree instead, against the small ones and among themselves: its worst case
  // (many equal coordinates) matters little for a minority of boxes, and it avoids a
  // quadratic scan when there are many.
  if (!big.empty()) {
    std::vector<std::uint8_t> isBig(n, 0);
    for (auto i : big) isBig[i] = 1;
    std::vector<FaceBox> bigBoxes, smallBoxes;
    for (std::size_t i = 0; i < n; ++i) (isBig[i] ? bigBoxes : smallBoxes).push_back(boxes[i]);
    Local& out = locals.front();
    auto cb = [&](const FaceBox& a, const FaceBox& b) { test(a.fid, b.fid, out); };
    CGAL::box_intersection_d(bigBoxes.begin(), bigBoxes.end(), smallBoxes.begin(), smallBoxes.end(), cb);
    CGAL::box_self_intersection_d(bigBoxes.begin(), bigBoxes.end(), cb);
  }
}

// Query form of the same grid, built once over `boxes` (fabric faces) and asked box by
// box (thread segments) from any number of threads: query(q, f) calls f(box) once for
// every box overlapping q. Boxes spanning very many cells, and queries spanning very many
// cells, are tested directly.
class BoxQueryGrid {
 public:
  explicit BoxQueryGrid(const std::vector<FaceBox>& boxes) : boxes_(boxes) {
    const std::size_t n = boxes.size();
    if (n == 0) return;
    std::vector<float> ext(n);
    for (std::size_t i = 0; i < n; ++i)
      ext[i] = std::max({boxes[i].hi[0] - boxes[i].lo[0], boxes[i].hi[1] - boxes[i].lo[1], boxes[i].hi[2] - boxes[i].lo[2]});
    std::nth_element(ext.begin(), ext.begin() + static_cast<std::ptrdiff_t>(n / 2), ext.end());
    for (int d = 0; d < 3; ++d) lo_[d] = 1e300, hi_[d] = -1e300;
    for (const auto& b : boxes)
      for (int d = 0; d < 3; ++d) lo_[d] = std::min(lo_[d], double(b.lo[d])), hi_[d] = std::max(hi_[d], double(b.hi[d]));
    const double span = std::max({hi_[0] - lo_[0], hi_[1] - lo_[1], hi_[2] - lo_[2]});
    const double cell = std::max({2.0 * double(ext[n / 2]), span / double(1 << 20), 1e-30});
    inv_ = 1.0 / cell;
    std::size_t m = 0;
    std::vector<std::uint8_t> isBig(n, 0);
    for (std::size_t i = 0; i < n; ++i) {
      const std::int64_t c = cellsOf(boxes[i]);
      if (c > kMaxCells) big_.push_back(static_cast<std::uint32_t>(i)), isBig[i] = 1;
      else m += static_cast<std::size_t>(c);
    }
    tableSize_ = 2 * m + 1;
    start_.assign(tableSize_ + 1, 0);
    for (std::size_t i = 0; i < n; ++i)
      if (!isBig[i]) forCells(boxes[i], [&](std::uint64_t k) { ++start_[bucketOf(k) + 1]; });
    for (std::size_t b = 0; b < tableSize_; ++b) start_[b + 1] += start_[b];
    items_.resize(m);
    std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
    for (std::size_t i = 0; i < n; ++i)
      if (!isBig[i])
        forCells(boxes[i], [&](std::uint64_t k) { items_[fill[bucketOf(k)]++] = {k, static_cast<std::uint32_t>(i)}; });
  }

  /// Calls f(box) for the boxes overlapping q until f returns true; whether it did.
  template <typename F>
  bool query(const FaceBox& q, F&& f) const {
    if (boxes_.empty()) return false;
    if (cellsOf(q) > kMaxCells) {
      for (const FaceBox& b : boxes_)
        if (boxesOverlap(q, b) && f(b)) return true;
      return false;
    }
    if (forCells(q, [&](std::uint64_t k) {
          const std::size_t bk = bucketOf(k);
          for (std::uint32_t t = start_[bk]; t < start_[bk + 1]; ++t) {
            if (items_[t].key != k) continue;
            const FaceBox& b = boxes_[items_[t].box];
            if (!boxesOverlap(q, b)) continue;
            // Once per pair: in the cell holding the low corner of the overlap.
            const std::uint64_t home = keyOf(cellOf(std::max(q.lo[0], b.lo[0]), 0), cellOf(std::max(q.lo[1], b.lo[1]), 1),
                                             cellOf(std::max(q.lo[2], b.lo[2]), 2));
            if (home == k && f(b)) return true;
          }
          return false;
        }))
      return true;
    for (auto i : big_)
      if (boxesOverlap(q, boxes_[i]) && f(boxes_[i])) return true;
    return false;
  }

 private:
  static constexpr std::int64_t kMaxCells = 4096;
  struct Item {
    std::uint64_t key;
    std::uint32_t box;
  };
  std::int64_t cellOf(double x, int d) const {
    return static_cast<std::int64_t>(std::clamp(std::floor((x - lo_[d]) * inv_), 0.0, double((1 << 21) - 1)));
  }
  static std::uint64_t keyOf(std::int64_t x, std::int64_t y, std::int64_t z) {
    return static_cast<std::uint64_t>(x) | (static_cast<std::uint64_t>(y) << 21) | (static_cast<std::uint64_t>(z) << 42);
  }
  std::int64_t cellsOf(const FaceBox& b) const {
    std::int64_t c = 1;
    for (int d = 0; d < 3; ++d) c *= cellOf(b.hi[d], d) - cellOf(b.lo[d], d) + 1;
    return c;
  }
  std::size_t bucketOf(std::uint64_t key) const { return static_cast<std::size_t>((key * 0x9E3779B97F4A7C15ull) % tableSize_); }
  // Calls g(cell key) for the cells of b until it returns true (if g returns bool).
  template <typename G>
  bool forCells(const FaceBox& b, G&& g) const {
    for (std::int64_t z = cellOf(b.lo[2], 2); z <= cellOf(b.hi[2], 2); ++z)
      for (std::int64_t y = cellOf(b.lo[1], 1); y <= cellOf(b.hi[1], 1); ++y)
        for (std::int64_t x = cellOf(b.lo[0], 0); x <= cellOf(b.hi[0], 0); ++x) {
          if constexpr (std::is_same_v<decltype(g(std::uint64_t{})), bool>) {
            if (g(keyOf(x, y, z))) return true;
          } else {
            g(keyOf(x, y, z));
          }
        }
    return false;
  }

  const std::vector<FaceBox>& boxes_;
  double lo_[3] = {0, 0, 0}, hi_[3] = {0, 0, 0}, inv_ = 1;
  std::size_t tableSize_ = 1;
  std::vector<std::uint32_t> start_;
  std::vector<Item> items_;
  std::vector<std::uint32_t> big_;
};

struct PairHits {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> intersections;
  std::vector<FacePair> near;
};

std::uint32_t findRoot(std::vector<std::uint32_t>& parent, std::uint32_t x) {
  while (parent[x] != x) parent[x] = parent[parent[x]], x = parent[x];
  return x;
}

}  // namespace

ValidationResult validateMesh(const TriangleSoup& mesh, const ValidationOptions& opt, const ThreadSet* threads) {
  ValidationResult res;
  Timer timer;
  auto progress = [&](const char* stage, double f) {
    if (opt.progress) opt.progress(stage, f);
  };
  const std::size_t nf = mesh.faces.size(), nv = mesh.points.size();
  res.vertices = nv;
  res.faces = nf;
  res.clearance = opt.effectiveClearance();
  res.punctureTolerance = opt.effectivePunctureTolerance();
  res.looseDistance = opt.effectiveLooseDistance();
  if (!(opt.thickness > 0) || res.clearance < 0 || !(opt.needleRatio > 1) || opt.threadRadius < 0 ||
      !std::isfinite(res.looseDistance)) {
    res.status = Status::failure(ExitCode::BadInput,
                                 "validation options: thickness must be > 0, clearance >= 0, needle ratio > 1, "
                                 "thread radius >= 0, loose distance a number");
    return res;
  }
  if (nf == 0) {
    res.status = Status::failure(ExitCode::BadInput, "the mesh has no faces");
    return res;
  }
  for (const auto& f : mesh.faces)
    for (int k = 0; k < 3; ++k)
      if (f[k] >= nv) {
        res.status = Status::failure(ExitCode::BadInput, "a face index is out of range");
        return res;
      }
  const bool par = opt.parallel;
  const auto& P = mesh.points;

  // --- weld -----------------------------------------------------------------------------
  progress("weld", 0);
  const std::vector<std::uint32_t> canon = weldExactDuplicates(P);
  std::vector<std::array<std::uint32_t, 3>> F(nf);
  forRange(nf, par, [&](std::size_t f) {
    for (int k = 0; k < 3; ++k) F[f][k] = canon[mesh.faces[f][k]];
  });
  // Two pieces of fabric whose seam nodes coincide are still two sheets: manifoldness and
  // components are judged per piece (FP), adjacency for the pair tests on the full weld (F),
  // so pieces touching exactly at a shared seam node are not a crossing.
  std::vector<std::array<std::uint32_t, 3>> FPieces;
  {
    std::vector<std::int32_t> label = mesh.vertexPiece;
    if (label.empty() && !mesh.facePiece.empty()) {
      label.assign(nv, -1);
      for (std::size_t f = nf; f-- > 0;)
        for (int k = 0; k < 3; ++k) label[mesh.faces[f][k]] = mesh.facePiece[f];
    }
    if (!label.empty()) {
      const std::vector<std::uint32_t> canonPiece = weldExactDuplicates(P, &label);
      FPieces.resize(nf);
      forRange(nf, par, [&](std::size_t f) {
        for (int k = 0; k < 3; ++k) FPieces[f][k] = canonPiece[mesh.faces[f][k]];
      });
    }
  }
  const auto& FP = FPieces.empty() ? F : FPieces;
  {
    std::size_t w = 0;
    for (std::size_t v = 0; v < nv; ++v) w += canon[v] == v;
    res.weldedVertices = w;
  }
  for (int d = 0; d < 3; ++d) {
    res.bboxMin[d] = std::numeric_limits<double>::infinity();
    res.bboxMax[d] = -std::numeric_limits<double>::infinity();
  }
  for (const auto& f : F)
    for (int k = 0; k < 3; ++k)
      for (int d = 0; d < 3; ++d)
        res.bboxMin[d] = std::min(res.bboxMin[d], P[f[k]][d]), res.bboxMax[d] = std::max(res.bboxMax[d], P[f[k]][d]);
  res.timings.emplace_back("weld", timer.lap());

  // --- per-face checks ----------------------------------------------------------------
  progress("faces", 0);
  std::vector<std::uint8_t> degenerate(nf, 0);
  std::vector<float> needleRatio(nf, 0.f);
  std::vector<V3> centroid(nf), normal(nf);
  forRange(nf, par, [&](std::size_t f) {
    const auto& t = F[f];
    const V3 &a = P[t[0]], &b = P[t[1]], &c = P[t[2]];
    centroid[f] = mul(add(add(a, b), c), 1.0 / 3.0);
    const V3 n = cross(sub(b, a), sub(c, a));
    const double len = norm(n);
    normal[f] = len > 0 ? mul(n, 1.0 / len) : V3{0, 0, 0};
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2] || CGAL::collinear(toPoint(a), toPoint(b), toPoint(c))) {
      degenerate[f] = 1;
      return;
    }
    const double e0 = norm(sub(b, a)), e1 = norm(sub(c, b)), e2 = norm(sub(a, c));
    const double lo = std::min({e0, e1, e2}), hi = std::max({e0, e1, e2});
    needleRatio[f] = lo > 0 ? static_cast<float>(hi / lo) : std::numeric_limits<float>::infinity();
  });
  {
    std::vector<FaceFinding> deg, nee;
    for (std::size_t f = 0; f < nf; ++f) {
      if (degenerate[f]) {
        ++res.degenerateFaces;
        const V3 &a = P[F[f][0]], &b = P[F[f][1]], &c = P[F[f][2]];
        deg.push_back({static_cast<std::uint32_t>(f), mesh.pieceOf(f), centroid[f], 0.5 * norm(cross(sub(b, a), sub(c, a)))});
      } else if (needleRatio[f] > opt.needleRatio) {
        ++res.needleFaces;
        nee.push_back({static_cast<std::uint32_t>(f), mesh.pieceOf(f), centroid[f], needleRatio[f]});
      }
    }
    std::stable_sort(nee.begin(), nee.end(), [](const FaceFinding& x, const FaceFinding& y) { return x.value > y.value; });
    if (deg.size() > opt.maxOffenders) deg.resize(opt.maxOffenders);
    if (nee.size() > opt.maxOffenders) nee.resize(opt.maxOffenders);
    res.degenerates = std::move(deg);
    res.needles = std::move(nee);
  }
  res.timings.emplace_back("faces", timer.lap());

  // --- edges: manifoldness and orientation ----------------------------------------------
  progress("edges", 0);
  std::vector<std::uint32_t> start(nv + 1, 0), incident;
  for (std::size_t f = 0; f < nf; ++f)
    if (!degenerate[f])
      for (int k = 0; k < 3; ++k) ++start[FP[f][k] + 1];
  for (std::size_t v = 0; v < nv; ++v) start[v + 1] += start[v];
  incident.resize(start[nv]);
  {
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (std::size_t f = 0; f < nf; ++f)
      if (!degenerate[f])
        for (int k = 0; k < 3; ++k) incident[fill[FP[f][k]]++] = static_cast<std::uint32_t>(f);
  }
  {
    std::atomic<std::size_t> boundary{0}, nonManifold{0}, flipped{0};
    std::mutex m;
    std::vector<EdgeFinding> nmList, flList;
    forRange(nf, par, [&](std::size_t f) {
      if (degenerate[f]) return;
      for (int k = 0; k < 3; ++k) {
        const std::uint32_t u = FP[f][k], v = FP[f][(k + 1) % 3];
        // Faces around u that also hold v; the edge is handled by its smallest face.
        std::uint32_t owners[64];
        int n = 0, sameDir = 0;
        bool mine = true;
        for (std::uint32_t i = start[u]; i < start[u + 1]; ++i) {
          const std::uint32_t g = incident[i];
          const auto& t = FP[g];
          int iu = -1, iv = -1;
          for (int q = 0; q < 3; ++q) {
            if (t[q] == u) iu = q;
            if (t[q] == v) iv = q;
          }
          if (iv < 0) continue;
          if (g < f) mine = false;
          if (n < 64) owners[n] = g;
          ++n;
          if (g != f && (iu + 1) % 3 == iv) ++sameDir;
        }
        if (!mine) continue;
        if (n == 1) {
          ++boundary;
        } else if (n > 2) {
          ++nonManifold;
          std::lock_guard<std::mutex> lock(m);
          if (nmList.size() < 4 * opt.maxOffenders)
            nmList.push_back({std::min(u, v), std::max(u, v), std::vector<std::uint32_t>(owners, owners + std::min(n, 64)),
                              mul(add(P[u], P[v]), 0.5)});
        } else if (n == 2 && sameDir > 0) {
          ++flipped;
          std::lock_guard<std::mutex> lock(m);
          if (flList.size() < 4 * opt.maxOffenders)
            flList.push_back({std::min(u, v), std::max(u, v), std::vector<std::uint32_t>(owners, owners + 2),
                              mul(add(P[u], P[v]), 0.5)});
        }
      }
    });
    res.boundaryEdges = boundary;
    res.nonManifoldEdges = nonManifold;
    res.flippedEdges = flipped;
    auto byFace = [](const EdgeFinding& a, const EdgeFinding& b) { return a.faces < b.faces; };
    std::sort(nmList.begin(), nmList.end(), [](const EdgeFinding& a, const EdgeFinding& b) {
      return a.faces.size() != b.faces.size() ? a.faces.size() > b.faces.size() : a.faces < b.faces;
    });
    std::sort(flList.begin(), flList.end(), byFace);
    if (nmList.size() > opt.maxOffenders) nmList.resize(opt.maxOffenders);
    if (flList.size() > opt.maxOffenders) flList.resize(opt.maxOffenders);
    res.nonManifold = std::move(nmList);
    res.flipped = std::move(flList);
  }
  // Connected components: `component` per sheet of fabric (reported; stacked layers and
  // separate pieces differ), `sheetOf` over the full weld (pieces joined at coincident seam
  // nodes form one surface, whose side-by-side neighbours are not near-contacts).
  auto components = [&](const std::vector<std::array<std::uint32_t, 3>>& faces, std::vector<std::uint32_t>& out) {
    std::vector<std::uint32_t> parent(nv);
    std::iota(parent.begin(), parent.end(), 0u);
    for (const auto& t : faces) {
      std::uint32_t a = findRoot(parent, t[0]);
      for (int k = 1; k < 3; ++k) {
        std::uint32_t b = findRoot(parent, t[k]);
        if (a != b) parent[std::max(a, b)] = std::min(a, b), a = std::min(a, b);
      }
    }
    std::size_t comps = 0;
    std::vector<std::uint32_t> seen(nv, UINT32_MAX);
    out.resize(nf);
    for (std::size_t f = 0; f < nf; ++f) {
      const std::uint32_t r = findRoot(parent, faces[f][0]);
      if (seen[r] == UINT32_MAX) seen[r] = static_cast<std::uint32_t>(comps++);
      out[f] = seen[r];
    }
    return comps;
  };
  std::vector<std::uint32_t> component, sheetOf;
  {
    res.components = components(FP, component);
    if (FPieces.empty()) sheetOf = component;
    else components(F, sheetOf);
    std::set<int> pieces;
    for (std::size_t f = 0; f < nf; ++f) pieces.insert(mesh.pieceOf(f));
    res.pieces = (pieces.size() == 1 && *pieces.begin() == -1) ? 0 : pieces.size();
  }
  res.timings.emplace_back("edges", timer.lap());

  // --- pairs: exact self-intersections and near-contacts ---------------------------------
  progress("intersections", 0);
  const double clearance = res.clearance;
  std::vector<FaceBox> boxes;
  boxes.reserve(nf);
  for (std::size_t f = 0; f < nf; ++f) {
    if (degenerate[f]) continue;  // CGAL's predicates need proper triangles; reported above
    const V3 tri[3] = {P[F[f][0]], P[F[f][1]], P[F[f][2]]};
    boxes.push_back(makeBox(tri, 3, 0.5 * clearance, static_cast<std::uint32_t>(f)));
  }
  const double cosFacing = 0.5;  // closest-point direction within 60 degrees of a normal
  auto testPair = [&](std::uint32_t fa, std::uint32_t fb, PairHits& out) {
    if (fa > fb) std::swap(fa, fb);
    const auto &ta = F[fa], &tb = F[fb];
    int shared = 0;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) shared += ta[i] == tb[j];
    const std::array<int, 3> ia{{int(ta[0]), int(ta[1]), int(ta[2])}}, ib{{int(tb[0]), int(tb[1]), int(tb[2])}};
    auto vec = [](const V3& p) { return Vec3d(p[0], p[1], p[2]); };
    if (geometry::trianglesCross(ia, {{vec(P[ta[0]]), vec(P[ta[1]]), vec(P[ta[2]])}}, ib,
                                 {{vec(P[tb[0]]), vec(P[tb[1]]), vec(P[tb[2]])}})) {
      out.intersections.emplace_back(fa, fb);
      return;
    }
    if (shared > 0) return;
    const V3 VA[3] = {P[ta[0]], P[ta[1]], P[ta[2]]}, VB[3] = {P[tb[0]], P[tb[1]], P[tb[2]]};
    if (clearance <= 0) return;
    const bool sameSheet = sheetOf[fa] == sheetOf[fb];
    if (sameSheet && dot(normal[fa], normal[fb]) > cosFacing) {
      // Side-by-side neighbours on a smooth sheet: centroids apart in the tangent plane.
      const V3 dc = sub(centroid[fb], centroid[fa]);
      if (std::abs(dot(dc, normal[fa])) < cosFacing * norm(dc)) return;
    }
    // Plane-distance bound: if all of B is farther than the clearance from A's plane on
    // one side (or vice versa), the faces are at least that far apart.
    auto farFromPlane = [&](const V3* T, const V3& n, const V3* Q) {
      double lo = std::numeric_limits<double>::infinity(), hi = -lo;
      for (int k = 0; k < 3; ++k) {
        const double s = dot(sub(Q[k], T[0]), n);
        lo = std::min(lo, s), hi = std::max(hi, s);
      }
      return lo >= clearance || hi <= -clearance;
    };
    if (farFromPlane(VA, normal[fa], VB) || farFromPlane(VB, normal[fb], VA)) return;
    V3 ca{0, 0, 0}, cb{0, 0, 0};
    const double dist = triangleDistance(VA, VB, ca, cb);
    if (!(dist < clearance)) return;
    if (sameSheet) {
      const V3 dir = sub(cb, ca);
      const double len = norm(dir);
      if (len > 0 && std::abs(dot(dir, normal[fa])) < cosFacing * len && std::abs(dot(dir, normal[fb])) < cosFacing * len)
        return;
    }
    out.near.push_back({fa, fb, mesh.pieceOf(fa), mesh.pieceOf(fb), mul(add(ca, cb), 0.5), dist});
  };

  PairHits hits;
  {
    std::vector<PairHits> locals;
    std::function<void(double)> tick;
    if (opt.progress) tick = [&](double f) { opt.progress("intersections", f); };
    forEachBoxPair(boxes, par, locals, testPair, tick);
    for (auto& l : locals) {
      hits.intersections.insert(hits.intersections.end(), l.intersections.begin(), l.intersections.end());
      hits.near.insert(hits.near.end(), l.near.begin(), l.near.end());
    }
  }
  std::vector<FaceBox>().swap(boxes);
  res.timings.emplace_back("pairs", timer.lap());

  progress("collect", 0);
  sortAll(hits.intersections, par, std::less<>());
  hits.intersections.erase(std::unique(hits.intersections.begin(), hits.intersections.end()), hits.intersections.end());
  res.intersectingPairs = hits.intersections.size();
  res.faceIntersects.assign(nf, 0);
  for (const auto& [a, b] : hits.intersections) {
    res.faceIntersects[a] = res.faceIntersects[b] = 1;
    if (component[a] != component[b]) ++res.intersectingPairsBetweenComponents;
  }
  {
    // Worst offenders: spread over the mesh (the first pair of each new place), so the
    // close-ups show different spots rather than one cluster many times.
    std::vector<FacePair> list;
    const double dx = res.bboxMax[0] - res.bboxMin[0], dy = res.bboxMax[1] - res.bboxMin[1],
                 dz = res.bboxMax[2] - res.bboxMin[2];
    const double spread = 0.02 * std::sqrt(dx * dx + dy * dy + dz * dz);
    std::vector<FacePair> rest;
    for (const auto& [a, b] : hits.intersections) {
      FacePair fp{a, b, mesh.pieceOf(a), mesh.pieceOf(b), mul(add(centroid[a], centroid[b]), 0.5), 0.0};
      bool fresh = list.size() < opt.maxOffenders;
      for (const auto& q : list)
        if (norm(sub(q.position, fp.position)) < spread) fresh = false;
      if (fresh) list.push_back(fp);
      else if (rest.size() < opt.maxOffenders) rest.push_back(fp);
    }
    for (const auto& fp : rest)
      if (list.size() < opt.maxOffenders) list.push_back(fp);
    res.intersections = std::move(list);
  }
  sortAll(hits.near, par, [](const FacePair& x, const FacePair& y) {
    return x.distance != y.distance ? x.distance < y.distance : std::make_pair(x.a, x.b) < std::make_pair(y.a, y.b);
  });
  res.nearContactPairs = hits.near.size();
  res.faceNearContact.assign(nf, 0);
  for (const auto& fp : hits.near) res.faceNearContact[fp.a] = res.faceNearContact[fp.b] = 1;
  res.minNearContactDistance = hits.near.empty() ? 0 : hits.near.front().distance;
  if (hits.near.size() > opt.maxOffenders) hits.near.resize(opt.maxOffenders);
  res.nearContacts = std::move(hits.near);
  res.timings.emplace_back("collect", timer.lap());

  // --- threads ---------------------------------------------------------------------------
  if (threads) {
    progress("threads", 0);
    res.threadsChecked = true;
    const ThreadSet& ts = *threads;
    res.threadPolylines = ts.polylines.size();
    for (auto p : ts.isPuncture) res.threadPunctures += p;
    struct Seg {
      std::uint32_t pl, i, v0, v1;
      double s0, s1;  // arc length at both ends along the polyline, mm
    };
    std::vector<Seg> segs;
    for (std::uint32_t pl = 0; pl < ts.polylines.size(); ++pl) {
      double s = 0;
      const auto& L = ts.polylines[pl];
      for (std::uint32_t i = 0; i + 1 < L.size(); ++i) {
        const double len = norm(sub(ts.points[L[i + 1]], ts.points[L[i]]));
        segs.push_back({pl, i, L[i], L[i + 1], s, s + len});
        s += len;
      }
    }
    res.threadSegments = segs.size();
    // Punctures per polyline, to explain crossings.
    std::vector<std::vector<std::uint32_t>> punct(ts.polylines.size());
    for (std::uint32_t pl = 0; pl < ts.polylines.size(); ++pl)
      for (auto v : ts.polylines[pl])
        if (ts.isPuncture[v]) punct[pl].push_back(v);

    // Thread against fabric: crossings away from punctures, and threads in air (a segment
    // point farther than D from every face, sampled every D/4: a loose stretch shorter than
    // that can be missed). A face within D of a sample has its box within the segment's box
    // grown by D; the faces in the box grown by D/2 (every face a crossing can involve) come
    // first and settle most samples, the rest of the D box is asked only for samples still
    // open. The loose ones are measured again with boxes grown by 2 D, so that how far they
    // are is known up to 2 D without every segment paying for the larger boxes. Segments in
    // blocks side by side, the blocks' findings joined in order: the same for any --jobs.
    const double D = res.looseDistance;
    std::vector<FaceBox> fboxes;
    for (std::size_t f = 0; f < nf; ++f) {
      if (degenerate[f]) continue;
      const V3 tri[3] = {P[F[f][0]], P[F[f][1]], P[F[f][2]]};
      fboxes.push_back(makeBox(tri, 3, 0.0, static_cast<std::uint32_t>(f)));
    }
    const BoxQueryGrid grid(fboxes);
    const double tol = res.punctureTolerance;
    struct Found {
      std::vector<ThreadFinding> crossing, loose;
      std::vector<std::uint32_t> looseIds;
      std::size_t used = 0;
    };
    // Is the segment crossing face f away from its punctures? Counted or listed in `out`.
    auto crossTest = [&](std::uint32_t sid, std::uint32_t f, Found& out) {
      const Seg& sg = segs[sid];
      const V3 &p0 = ts.points[sg.v0], &p1 = ts.points[sg.v1];
      if (p0 == p1) return;
      const auto& t = F[f];
      const Triangle T(toPoint(P[t[0]]), toPoint(P[t[1]]), toPoint(P[t[2]]));
      if (!CGAL::do_intersect(Segment(toPoint(p0), toPoint(p1)), T)) return;
      // Where the segment meets the face's plane (its midpoint if parallel).
      const V3& n = normal[f];
      const double d0 = dot(sub(p0, P[t[0]]), n), d1 = dot(sub(p1, P[t[0]]), n);
      const double a = (d0 - d1) != 0 ? std::clamp(d0 / (d0 - d1), 0.0, 1.0) : 0.5;
      const V3 x = add(p0, mul(sub(p1, p0), a));
      double best = std::numeric_limits<double>::infinity();
      for (auto v : punct[sg.pl]) best = std::min(best, norm(sub(ts.points[v], x)));
      if (best <= tol) {
        ++out.used;
        return;
      }
      out.crossing.push_back({sg.pl, sg.i, -1, -1, static_cast<std::int64_t>(f), mesh.pieceOf(f), x, best, ""});
    };
    // Segment sid against the faces near it (box grown by `grow`): crossings when `cross`,
    // and whether it hangs in air (D > 0).
    auto scanSegment = [&](std::uint32_t sid, double grow, bool cross, Found& out) {
      const Seg& sg = segs[sid];
      const V3 &p0 = ts.points[sg.v0], &p1 = ts.points[sg.v1];
      const V3 e[2] = {p0, p1};
      const FaceBox raw = makeBox(e, 2, 0.0, sid), q = makeBox(e, 2, grow, sid);
      // The samples no face has come within D of yet, with the nearest face so far.
      struct Sample {
        V3 x;
        double best;
        std::int64_t face;
      };
      std::vector<Sample> open;
      if (D > 0) {
        // (At most 4096 steps: a segment longer than 1000 D is no stitch, and is loose anyway.)
        const int n = static_cast<int>(std::clamp(std::ceil(norm(sub(p1, p0)) / (0.25 * D)), 1.0, 4096.0));
        for (int k = 0; k <= n; ++k)
          open.push_back({add(p0, mul(sub(p1, p0), double(k) / n)), std::numeric_limits<double>::infinity(), -1});
      }
      auto offer = [&](std::uint32_t f) {
        const auto& t = F[f];
        for (std::size_t k = 0; k < open.size();) {
          const double d = norm(sub(closestOnTriangle(open[k].x, P[t[0]], P[t[1]], P[t[2]]), open[k].x));
          if (d <= D) {
            open[k] = open.back();
            open.pop_back();
            continue;
          }
          if (d < open[k].best) open[k].best = d, open[k].face = f;
          ++k;
        }
        return open.empty();
      };
      const FaceBox close = makeBox(e, 2, 0.5 * grow, sid);
      grid.query(cross ? close : raw, [&](const FaceBox& b) {
        if (cross && boxesOverlap(raw, b)) crossTest(sid, b.fid, out);
        if (!open.empty()) offer(b.fid);
        return false;
      });
      if (!open.empty()) grid.query(q, [&](const FaceBox& b) { return offer(b.fid); });
      if (open.empty()) return;
      const Sample* w = &open[0];
      for (const auto& o : open)
        if (o.best > w->best || (o.best == w->best && (o.x[0] < w->x[0] || (o.x[0] == w->x[0] && o.x[1] < w->x[1])))) w = &o;
      out.looseIds.push_back(sid);
      out.loose.push_back({sg.pl, sg.i, -1, -1, w->face, w->face >= 0 ? mesh.pieceOf(static_cast<std::size_t>(w->face)) : -1,
                           w->x, w->best, ""});
    };
    auto scanAll = [&](const std::vector<std::uint32_t>& ids, double grow, bool cross) {
      constexpr std::size_t kBlock = 2048;
      std::vector<Found> blocks((ids.size() + kBlock - 1) / kBlock);
      auto block = [&](std::size_t b) {
        for (std::size_t i = b * kBlock; i < std::min(ids.size(), (b + 1) * kBlock); ++i)
          scanSegment(ids[i], grow, cross, blocks[b]);
      };
      forRange(blocks.size(), par, block, 1, 1);  // each block a task
      Found all;
      for (auto& b : blocks) {
        all.crossing.insert(all.crossing.end(), b.crossing.begin(), b.crossing.end());
        all.loose.insert(all.loose.end(), b.loose.begin(), b.loose.end());
        all.looseIds.insert(all.looseIds.end(), b.looseIds.begin(), b.looseIds.end());
        all.used += b.used;
      }
      return all;
    };
    std::vector<std::uint32_t> ids(segs.size());
    for (std::uint32_t s = 0; s < segs.size(); ++s) ids[s] = s;
    Found first = scanAll(ids, std::max(D, 0.0), true);
    std::vector<ThreadFinding> crossing = std::move(first.crossing);
    std::sort(crossing.begin(), crossing.end(), [](const ThreadFinding& x, const ThreadFinding& y) {
      return std::make_tuple(x.polyline, x.segment, x.face) < std::make_tuple(y.polyline, y.segment, y.face);
    });
    res.threadFabricCrossings = crossing.size();
    res.threadPuncturesUsed = first.used;
    if (crossing.size() > opt.maxOffenders) crossing.resize(opt.maxOffenders);
    res.threadFabric = std::move(crossing);
    if (D > 0) {
      std::vector<ThreadFinding> loose = scanAll(first.looseIds, 2 * D, false).loose;
      std::sort(loose.begin(), loose.end(), [](const ThreadFinding& a, const ThreadFinding& b) {
        return a.distance != b.distance ? a.distance > b.distance
                                        : std::make_pair(a.polyline, a.segment) < std::make_pair(b.polyline, b.segment);
      });
      res.threadLooseSegments = loose.size();
      if (loose.size() > opt.maxOffenders) loose.resize(opt.maxOffenders);
      res.threadLoose = std::move(loose);
    }

    // Thread against thread: segments closer than a thread diameter, except neighbours
    // along the same polyline (less than two diameters of thread apart along it).
    const double r = opt.threadRadius;
    std::vector<FaceBox> tboxes;
    for (std::uint32_t s = 0; s < segs.size(); ++s) {
      const V3 e[2] = {ts.points[segs[s].v0], ts.points[segs[s].v1]};
      tboxes.push_back(makeBox(e, 2, r, s));
    }
    std::vector<ThreadFinding> tt;
    CGAL::box_self_intersection_d(tboxes.begin(), tboxes.end(), [&](const FaceBox& x, const FaceBox& y) {
      const Seg *s1 = &segs[x.fid], *s2 = &segs[y.fid];
      if (std::make_pair(s1->pl, s1->i) > std::make_pair(s2->pl, s2->i)) std::swap(s1, s2);
      if (s1->v0 == s2->v0 || s1->v0 == s2->v1 || s1->v1 == s2->v0 || s1->v1 == s2->v1) return;
      if (s1->pl == s2->pl && s2->s0 - s1->s1 < 4 * r) return;
      V3 c1, c2;
      const double d = segmentSegmentDistance(ts.points[s1->v0], ts.points[s1->v1], ts.points[s2->v0],
                                              ts.points[s2->v1], &c1, &c2);
      if (d < 2 * r || (r == 0 && d == 0))
        tt.push_back({s1->pl, s1->i, s2->pl, s2->i, -1, -1, mul(add(c1, c2), 0.5), d, ""});
    });
    std::sort(tt.begin(), tt.end(), [](const ThreadFinding& a, const ThreadFinding& b) {
      return a.distance != b.distance ? a.distance < b.distance
                                      : std::make_tuple(a.polyline, a.segment, a.otherPolyline, a.otherSegment) <
                                            std::make_tuple(b.polyline, b.segment, b.otherPolyline, b.otherSegment);
    });
    res.threadThreadCrossings = tt.size();
    if (tt.size() > opt.maxOffenders) tt.resize(opt.maxOffenders);
    res.threadThread = std::move(tt);
    for (auto* list : {&res.threadFabric, &res.threadThread, &res.threadLoose})
      for (ThreadFinding& f : *list)
        if (f.polyline < ts.names.size()) f.name = ts.names[f.polyline];

    res.timings.emplace_back("threads", timer.lap());
  }
  progress("done", 1);
  return res;
}

}  // namespace trueseams::validate
