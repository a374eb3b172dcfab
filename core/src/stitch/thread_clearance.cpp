#include "trueseams/stitch/thread_clearance.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <map>
#include <set>
#include <tuple>

#include "trueseams/geometry/segment_closest.h"
#include "trueseams/util/error.h"
#include "trueseams/util/parallel.h"
#include "trueseams/util/radix_sort.h"

namespace trueseams {
namespace stitch {
namespace {

using Cell = std::array<long long, 3>;


struct Box {
  Vec3d lo, hi;
};

bool overlap(const Box& a, const Box& b) {
  for (int k = 0; k < 3; ++k)
    if (a.hi[k] < b.lo[k] || b.hi[k] < a.lo[k]) return false;
  return true;
}

/// Segments filed by the cells of their boxes (cell edge `size`, doubled until the filed
/// cells' bounds hold at most 2^24 blocks of 8 x 8 x 8 cells); a segment whose box spans more
/// than `limit` cells, or that `take` refuses, is not filed (`filed` says which are). A pair
/// met in several cells is taken in the first they share: the lowest corner of the overlap
/// of the two cell ranges. The entries are sorted by block and cell within it, with an
/// occupancy bitmap and a table of where each cell's entries start per block, so that a
/// query over a garment's every triangle reads bits where no thread is and goes straight
/// to a cell's entries (each with its segment's first cell, to tell the first shared one)
/// where one is.
class BoxGrid {
 public:
  template <class Take>
  void build(const std::vector<Box>& boxes, double size, long long limit, Take&& take) {
    in_.assign(boxes.size(), 0);
    std::vector<Cell> low(boxes.size());  // each box's first cell
    Vec3d lo(std::numeric_limits<double>::max()), hi(-std::numeric_limits<double>::max());
    size_ = size;
    for (size_t k = 0; k < boxes.size(); ++k) {
      const Cell a = cell(boxes[k].lo), b = cell(boxes[k].hi);
      if ((b[0] - a[0] + 1) * (b[1] - a[1] + 1) * (b[2] - a[2] + 1) > limit || !take(k)) continue;
      in_[k] = 1;
      lo.minimize(boxes[k].lo);
      hi.maximize(boxes[k].hi);
    }
    if (!(lo[0] <= hi[0])) return;
    for (;;) {
      long long blocks = 1;
      for (int k = 0; k < 3; ++k) {
        blo_[k] = block(cell(lo)[k]);
        bhi_[k] = block(cell(hi)[k]);
        blocks *= bhi_[k] - blo_[k] + 1;
      }
      if (blocks <= (1LL << 24)) break;
      size_ *= 2;
    }
    std::vector<std::pair<std::uint64_t, int>> entries;  // (block << 9 | bit, segment)
    for (size_t k = 0; k < boxes.size(); ++k) {
      const Cell a = cell(boxes[k].lo), b = cell(boxes[k].hi);
      low[k] = a;
      if (!in_[k]) continue;
      for (long long x = a[0]; x <= b[0]; ++x)
        for (long long y = a[1]; y <= b[1]; ++y)
          for (long long z = a[2]; z <= b[2]; ++z) entries.push_back({key(Cell{x, y, z}), static_cast<int>(k)});
    }
    // Made in increasing segment: the order std::sort gives.
    radixSortStable(entries);
    keys_.resize(entries.size());
    entries_.resize(entries.size());
    for (int k = 0; k < 3; ++k) origin_[k] = 8 * blo_[k];
    for (size_t e = 0; e < entries.size(); ++e) {
      keys_[e] = entries[e].first;
      const int id = entries[e].second;
      const Cell& l = low[id];
      // A filed box's low cell lies in the blocks' bounds, under 2^27 cells from their corner.
      entries_[e] = {id, {static_cast<int>(l[0] - origin_[0]), static_cast<int>(l[1] - origin_[1]), static_cast<int>(l[2] - origin_[2])}};
    }
    // Occupied blocks numbered in increasing block (the keys are sorted: a block's entries
    // lie together).
    for (size_t e = 0; e < keys_.size(); ++e) {
      if (e == 0 || keys_[e] >> 9 != keys_[e - 1] >> 9) masks_.push_back({}), begin_.push_back(static_cast<int>(e));
      const int bit = static_cast<int>(keys_[e] & 511);
      masks_.back()[bit >> 6] |= 1ULL << (bit & 63);
    }
    begin_.push_back(static_cast<int>(keys_.size()));
    long long blocks = 1;
    for (int k = 0; k < 3; ++k) blocks *= bhi_[k] - blo_[k] + 1;
    occupiedBits_.assign(static_cast<size_t>((blocks + 63) / 64), 0);
    for (size_t b = 0; b < masks_.size(); ++b) {
      const std::uint64_t block = keys_[static_cast<size_t>(begin_[b])] >> 9;
      occupiedBits_[block >> 6] |= 1ULL << (block & 63);
    }
    occupiedBefore_.assign(occupiedBits_.size(), 0);
    for (size_t w = 1; w < occupiedBits_.size(); ++w)
      occupiedBefore_[w] = occupiedBefore_[w - 1] + __builtin_popcountll(occupiedBits_[w - 1]);
    // Per occupied block, where each of its 512 cells' entries start (and the block's end):
    // a query finds a cell's segments without a search.
    cellStart_.assign(masks_.size() * 513, 0);
    for (size_t b = 0; b < masks_.size(); ++b)
      for (int e = begin_[b]; e < begin_[b + 1]; ++e) ++cellStart_[b * 513 + (keys_[static_cast<size_t>(e)] & 511) + 1];
    for (size_t b = 0; b < masks_.size(); ++b) {
      int* cs = &cellStart_[b * 513];
      cs[0] = begin_[b];
      for (int bit = 1; bit <= 512; ++bit) cs[bit] += cs[bit - 1];
    }
  }
  Cell cell(const Vec3d& p) const {
    return {static_cast<long long>(std::floor(p[0] / size_)), static_cast<long long>(std::floor(p[1] / size_)),
            static_cast<long long>(std::floor(p[2] / size_))};
  }
  bool filed(int k) const { return in_[k] != 0; }
  /// Calls f(k) once for every filed segment whose cells meet cells a..b.
  template <class F>
  void visit(const Cell& a, const Cell& b, F&& f) const {
    occupied(a, b, [&](int bi, int bit, long long x, long long y, long long z) {
      const int* cs = &cellStart_[static_cast<size_t>(bi) * 513 + bit];
      // A segment is met in its first cell among a..b: per axis, where its box starts, or
      // a's own where it starts before.
      const long long rx = x - origin_[0], ry = y - origin_[1], rz = z - origin_[2];
      const bool fx = x == a[0], fy = y == a[1], fz = z == a[2];
      for (int e = cs[0]; e < cs[1]; ++e) {
        const Entry& en = entries_[e];
        if ((en.lo[0] == rx || (fx && en.lo[0] < rx)) && (en.lo[1] == ry || (fy && en.lo[1] < ry)) &&
            (en.lo[2] == rz || (fz && en.lo[2] < rz)))
          f(en.id);
      }
      return false;
    });
  }
  /// Whether a filed segment's cells meet cells a..b (whether visit would find one).
  bool meets(const Cell& a, const Cell& b) const {
    return occupied(a, b, [](int, int, long long, long long, long long) { return true; });
  }
  /// Calls f(j, k), j < k, once for every two filed segments sharing a cell.
  template <class F>
  void pairs(F&& f) const {
    for (size_t e0 = 0; e0 < keys_.size();) {
      size_t e1 = e0;
      while (e1 < keys_.size() && keys_[e1] == keys_[e0]) ++e1;
      const Cell c = cellOf(keys_[e0]);
      for (size_t e = e0; e < e1; ++e)
        for (size_t g = e + 1; g < e1; ++g) {
          const int *a = entries_[e].lo, *b = entries_[g].lo;
          if (std::max(a[0], b[0]) == c[0] - origin_[0] && std::max(a[1], b[1]) == c[1] - origin_[1] &&
              std::max(a[2], b[2]) == c[2] - origin_[2])
            f(std::min(entries_[e].id, entries_[g].id), std::max(entries_[e].id, entries_[g].id));
        }
      e0 = e1;
    }
  }

 private:
  static long long block(long long c) { return c >= 0 ? c / 8 : -((-c + 7) / 8); }
  static int bitOf(const Cell& c) {
    auto m = [](long long v) { return static_cast<int>(((v % 8) + 8) % 8); };
    return (m(c[0]) * 8 + m(c[1])) * 8 + m(c[2]);
  }
  /// Calls g(occupied block, cell bit, x, y, z) for every cell of a..b a segment is filed
  /// in, until it returns true; whether it did.
  template <class G>
  bool occupied(const Cell& a, const Cell& b, G&& g) const {
    if (keys_.empty()) return false;
    long long lo[3], hi[3];
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::max(block(a[k]), blo_[k]);
      hi[k] = std::min(block(b[k]), bhi_[k]);
      if (lo[k] > hi[k]) return false;
    }
    for (long long bx = lo[0]; bx <= hi[0]; ++bx)
      for (long long by = lo[1]; by <= hi[1]; ++by)
        for (long long bz = lo[2]; bz <= hi[2]; ++bz) {
          const int bi = slotOf(static_cast<std::uint64_t>(blockIndex(bx, by, bz)));
          if (bi < 0) continue;
          const auto& m = masks_[bi];
          // A block's bit is (x·8 + y)·8 + z: one word per x, and the cells of a..b in it a
          // byte pattern (z's bits in each of y's bytes), so the occupied ones are found by
          // mask and count-trailing-zeros, not cell by cell.
          const int x0 = static_cast<int>(std::max(a[0], 8 * bx) - 8 * bx), x1 = static_cast<int>(std::min(b[0], 8 * bx + 7) - 8 * bx);
          const int y0 = static_cast<int>(std::max(a[1], 8 * by) - 8 * by), y1 = static_cast<int>(std::min(b[1], 8 * by + 7) - 8 * by);
          const int z0 = static_cast<int>(std::max(a[2], 8 * bz) - 8 * bz), z1 = static_cast<int>(std::min(b[2], 8 * bz + 7) - 8 * bz);
          const std::uint64_t zBits = ((1ULL << (z1 - z0 + 1)) - 1) << z0;
          std::uint64_t yBytes = 0;
          for (int y = y0; y <= y1; ++y) yBytes |= 1ULL << (8 * y);
          const std::uint64_t select = zBits * yBytes;  // zBits < 2^8: no carries
          for (int x = x0; x <= x1; ++x)
            for (std::uint64_t w = m[x] & select; w != 0; w &= w - 1) {
              const int low = __builtin_ctzll(w);
              if (g(bi, x * 64 + low, 8 * bx + x, 8 * by + (low >> 3), 8 * bz + (low & 7))) return true;
            }
        }
    return false;
  }
  size_t blockIndex(long long x, long long y, long long z) const {
    return static_cast<size_t>(((x - blo_[0]) * (bhi_[1] - blo_[1] + 1) + (y - blo_[1])) * (bhi_[2] - blo_[2] + 1) +
                               (z - blo_[2]));
  }
  std::uint64_t key(const Cell& c) const {
    return static_cast<std::uint64_t>(blockIndex(block(c[0]), block(c[1]), block(c[2]))) << 9 |
           static_cast<std::uint64_t>(bitOf(c));
  }
  Cell cellOf(std::uint64_t k) const {
    const long long dy = bhi_[1] - blo_[1] + 1, dz = bhi_[2] - blo_[2] + 1;
    const long long b = static_cast<long long>(k >> 9), bit = static_cast<long long>(k & 511);
    const long long bx = b / (dy * dz) + blo_[0], by = (b / dz) % dy + blo_[1], bz = b % dz + blo_[2];
    return {8 * bx + bit / 64, 8 * by + (bit / 8) % 8, 8 * bz + bit % 8};
  }
  double size_ = 1;
  std::vector<char> in_;
  std::vector<std::uint64_t> keys_;
  struct Entry {
    int id;     // the segment
    int lo[3];  // its box's first cell, from origin_
  };
  std::vector<Entry> entries_;  // in keys_' order
  long long origin_[3] = {0, 0, 0};  // the first cell of the first block
  long long blo_[3] = {0, 0, 0}, bhi_[3] = {0, 0, 0};
  // One bit per block over the bounds (at most 2^24: 2 MB), and per 64 of them the occupied
  // blocks before: an occupied block's number is its rank, as they are numbered in
  // increasing block. (An array of numbers over the bounds was 40 MB on the skirt, 10^7
  // blocks with 2,458 occupied, the largest part of the threads stage's peak memory; a
  // hash table of the occupied ones was probed by every query in an empty block.)
  std::vector<std::uint64_t> occupiedBits_;
  std::vector<int> occupiedBefore_;
  int slotOf(std::uint64_t block) const {
    if (occupiedBits_.empty()) return -1;  // not built
    const std::uint64_t word = occupiedBits_[block >> 6], bit = 1ULL << (block & 63);
    if (!(word & bit)) return -1;
    return occupiedBefore_[block >> 6] + __builtin_popcountll(word & (bit - 1));
  }
  std::vector<int> begin_;  // per occupied block, its first entry (and one past the last)
  std::vector<int> cellStart_;  // per occupied block, 513 entry offsets: cell bit's entries are [bit, bit + 1)
  std::vector<std::array<std::uint64_t, 8>> masks_;
};

/// Where segment a-b meets triangle (p0, p1, p2), as a fraction along it; -1 where it does
/// not (Möller-Trumbore, edges included).
double segmentTriangle(const Vec3d& a, const Vec3d& b, const Vec3d& p0, const Vec3d& p1, const Vec3d& p2) {
  const Vec3d d = b - a, e1 = p1 - p0, e2 = p2 - p0, pv = d % e2;
  const double det = e1 | pv;
  const double scale = d.norm() * e1.norm() * e2.norm();
  if (!(std::abs(det) > 1e-12 * scale)) return -1;
  const Vec3d tv = a - p0, qv = tv % e1;
  const double u = (tv | pv) / det, v = (d | qv) / det, s = (e2 | qv) / det;
  if (u < 0 || v < 0 || u + v > 1 || s < 0 || s > 1) return -1;
  return s;
}

std::string at(const Vec3d& p) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%.1f, %.1f, %.1f)", p[0], p[1], p[2]);
  return buf;
}

std::string mm(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

}  // namespace

std::vector<std::pair<int, int>> keptRuns(const std::vector<std::vector<char>>& kept, size_t t, size_t points) {
  std::vector<std::pair<int, int>> runs;
  const int n = static_cast<int>(points);
  if (kept.empty()) {
    if (n >= 2) runs.push_back({0, n});
    return runs;
  }
  TRUESEAMS_ASSERT(t < kept.size() && kept[t].size() == points, "a thread's kept mask does not match its points");
  for (int i = 0; i < n;) {
    if (!kept[t][i]) {
      ++i;
      continue;
    }
    int j = i;
    while (j < n && kept[t][j]) ++j;
    if (j - i >= 2) runs.push_back({i, j});
    i = j;
  }
  return runs;
}

ThreadClearance clearThreads(const StitchResult& result, const std::vector<std::vector<Vec3d>>& world,
                             const std::vector<FabricMesh>& fabric, const std::vector<int>& nodeOffset,
                             const std::vector<Vec3d>& positions, const std::vector<std::string>& operationNames,
                             const ThreadClearanceOptions& options) {
  ThreadClearance out;
  out.removed.assign(result.operations.size(), 0);
  const size_t nt = result.threads.size();
  TRUESEAMS_ASSERT(world.size() == nt, "one world polyline per thread");
  for (size_t t = 0; t < nt; ++t)
    TRUESEAMS_ASSERT(world[t].size() == result.threads[t].points.size(), "one world point per thread point");

  // Every segment, its box grown by half the thickest thread and the slack (two segments
  // that touch share a cell).
  struct Seg {
    int thread, index;
  };
  std::vector<Seg> segs;
  std::vector<Box> boxes;
  double thickest = 0, length = 0;
  for (size_t t = 0; t < nt; ++t) thickest = std::max(thickest, result.threads[t].thickness);
  const double grow = 0.5 * (thickest + std::max(options.writtenSlack, 0.0));
  auto finite = [](const Vec3d& p) { return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]); };
  for (size_t t = 0; t < nt; ++t)
    for (size_t i = 0; i + 1 < world[t].size(); ++i) {
      const Vec3d &a = world[t][i], &b = world[t][i + 1];
      if (!finite(a) || !finite(b)) continue;  // a lift that failed there: nothing to place
      Box bx{a, a};
      bx.lo.minimize(b);
      bx.hi.maximize(b);
      bx.lo -= Vec3d(grow);
      bx.hi += Vec3d(grow);
      segs.push_back({static_cast<int>(t), static_cast<int>(i)});
      boxes.push_back(bx);
      length += (b - a).norm();
    }
  if (segs.empty()) return out;
  // Cells of about two segments (a thread is sampled at half the resolution), never under
  // four threads across: scale-free, as the garment's own sampling is.
  const double cell = std::max({2 * length / segs.size(), 4 * thickest, 1e-9});
  // The short segments in fine cells, the long ones (a chord a later fold pulled across
  // the layers) in coarse ones, a thread pulled across the garment in neither.
  BoxGrid fine, coarse;
  fine.build(boxes, cell, 512, [](size_t) { return true; });
  coarse.build(boxes, 16 * cell, 4096, [&](size_t k) { return !fine.filed(static_cast<int>(k)); });
  std::vector<int> giant;
  for (size_t k = 0; k < segs.size(); ++k)
    if (!fine.filed(static_cast<int>(k)) && !coarse.filed(static_cast<int>(k))) giant.push_back(static_cast<int>(k));
  Box all = boxes[0];
  for (const Box& b : boxes) all.lo.minimize(b.lo), all.hi.maximize(b.hi);

  // Every crossing of a segment with a fabric triangle, whatever its distance to a stitch
  // node (that is judged below, per pass, on the runs kept): the fabric and the points do
  // not move, so one geometric pass serves every round of removals.
  struct Crossing {
    int seg;
    Vec3d x;
  };
  std::vector<std::vector<Crossing>> perMesh(fabric.size());
  parallelFor(fabric.size(), options.threads, [&](size_t m) {
    const int o = nodeOffset[m];
    auto test = [&](int k, const Vec3d& p0, const Vec3d& p1, const Vec3d& p2) {
      const Vec3d &a = world[segs[k].thread][segs[k].index], &b = world[segs[k].thread][segs[k].index + 1];
      if (a == b) return;
      const double s = segmentTriangle(a, b, p0, p1, p2);
      if (s >= 0) perMesh[m].push_back({k, a + s * (b - a)});
    };
    const auto& tris = fabric[m].triangles;
    // Runs of triangles consecutive in the mesh lie close together (a few mm for 32 of 1 mm
    // on the skirt), and most of a garment is far from its threads: a run whose box meets
    // no thread's cells is passed over whole (two in three on the skirt).
    constexpr size_t kRun = 32;
    for (size_t r0 = 0; r0 < tris.size(); r0 += kRun) {
      const size_t r1 = std::min(tris.size(), r0 + kRun);
      if (giant.empty()) {
        Box rb{positions[o + tris[r0][0]], positions[o + tris[r0][0]]};
        for (size_t t = r0; t < r1; ++t)
          for (int k = 0; k < 3; ++k) rb.lo.minimize(positions[o + tris[t][k]]), rb.hi.maximize(positions[o + tris[t][k]]);
        // (A point not finite leaves the run's box unknown: its triangles are looked at one by one.)
        if (finite(rb.lo) && finite(rb.hi) &&
            (!overlap(rb, all) ||
             (!fine.meets(fine.cell(rb.lo), fine.cell(rb.hi)) && !coarse.meets(coarse.cell(rb.lo), coarse.cell(rb.hi)))))
          continue;
      }
      for (size_t t = r0; t < r1; ++t) {
        const Vec3d &p0 = positions[o + tris[t][0]], &p1 = positions[o + tris[t][1]], &p2 = positions[o + tris[t][2]];
        Box tb{p0, p0};
        tb.lo.minimize(p1), tb.lo.minimize(p2), tb.hi.maximize(p1), tb.hi.maximize(p2);
        if (!overlap(tb, all) || !finite(tb.lo) || !finite(tb.hi)) continue;
        auto near = [&](int k) {
          if (overlap(tb, boxes[k])) test(k, p0, p1, p2);
        };
        fine.visit(fine.cell(tb.lo), fine.cell(tb.hi), near);
        coarse.visit(coarse.cell(tb.lo), coarse.cell(tb.hi), near);
        for (int k : giant) near(k);
      }
    }
  });
  std::vector<Crossing> crossings;
  for (const auto& v : perMesh) crossings.insert(crossings.end(), v.begin(), v.end());

  // Every two segments closer than their threads' mean thickness (as written), but those
  // sharing a point.
  struct Touch {
    int u, v;
    Vec3d x;
    double distance;
  };
  std::vector<Touch> touches;
  auto pair = [&](int u, int v) {
    const Seg &a = segs[u], &b = segs[v];
    if (a.thread == b.thread && std::abs(a.index - b.index) <= 1) return;
    if (!overlap(boxes[u], boxes[v])) return;
    const double d = 0.5 * (result.threads[a.thread].thickness + result.threads[b.thread].thickness) + std::max(options.writtenSlack, 0.0);
    const Vec3d &a0 = world[a.thread][a.index], &a1 = world[a.thread][a.index + 1];
    const geometry::SegmentClosest c = geometry::closestPoints(a0, a1, world[b.thread][b.index], world[b.thread][b.index + 1]);
    const double dist = c.gap.norm();
    if (dist < d) touches.push_back({u, v, a0 + c.s * (a1 - a0) - 0.5 * c.gap, dist});
  };
  // Short against short in the fine cells, each long one against the short ones its box
  // meets there, long against long in the coarse cells, and a giant against every long one.
  fine.pairs(pair);
  coarse.pairs(pair);
  for (size_t k = 0; k < segs.size(); ++k) {
    const int ki = static_cast<int>(k);
    if (fine.filed(ki)) continue;
    fine.visit(fine.cell(boxes[k].lo), fine.cell(boxes[k].hi), [&](int j) { pair(std::min(j, ki), std::max(j, ki)); });
  }
  for (int k : giant)
    for (size_t j = 0; j < segs.size(); ++j) {
      const int ji = static_cast<int>(j);
      if (ji != k && !fine.filed(ji) && (coarse.filed(ji) || ji > k)) pair(std::min(ji, k), std::max(ji, k));
    }
  std::sort(touches.begin(), touches.end(), [](const Touch& a, const Touch& b) { return std::tie(a.u, a.v) < std::tie(b.u, b.v); });

  // Arc length along each thread, for the exemption of a run's near neighbours.
  std::vector<std::vector<double>> arc(nt);
  for (size_t t = 0; t < nt; ++t) {
    arc[t].assign(world[t].size(), 0.0);
    for (size_t i = 1; i < world[t].size(); ++i) arc[t][i] = arc[t][i - 1] + (world[t][i] - world[t][i - 1]).norm();
  }
  std::map<std::pair<int, int>, std::vector<int>> rowThreads;  // (operation, row) -> threads
  for (size_t t = 0; t < nt; ++t) rowThreads[{result.threads[t].operation, result.threads[t].row}].push_back(static_cast<int>(t));
  std::map<int, int> stitched;  // SewResult operation -> its StitchResult::operations entry
  for (size_t k = 0; k < result.operations.size(); ++k) stitched[result.operations[k].operation] = static_cast<int>(k);

  std::vector<std::vector<char>> kept(nt);
  for (size_t t = 0; t < nt; ++t) kept[t].assign(world[t].size(), 1);
  std::vector<std::vector<int>> runOf(nt);  // per point, the first point of its kept run (-1: left out)
  auto findRuns = [&] {
    for (size_t t = 0; t < nt; ++t) {
      runOf[t].assign(world[t].size(), -1);
      int start = -1;
      for (size_t i = 0; i < world[t].size(); ++i) {
        if (!kept[t][i]) {
          start = -1;
          continue;
        }
        if (start < 0) start = static_cast<int>(i);
        runOf[t][i] = start;
      }
    }
  };
  auto segKept = [&](int k) { return kept[segs[k].thread][segs[k].index] && kept[segs[k].thread][segs[k].index + 1]; };
  // The repeat a segment is in: its second point's (the run joining two repeats is the
  // later one's).
  auto repeatOf = [&](int k) {
    const auto& pts = result.threads[segs[k].thread].points;
    const int r = pts[segs[k].index + 1].repeat;
    return r != kNoRepeat ? r : pts[segs[k].index].repeat;
  };
  std::set<std::tuple<int, int, int>> gone;  // (operation, row, repeat)
  for (int round = 0;; ++round) {
    findRuns();
    struct Offence {
      int seg;
      std::string why;
    };
    std::vector<Offence> found;
    for (const Crossing& c : crossings) {
      if (!segKept(c.seg)) continue;
      const int t = segs[c.seg].thread;
      const Thread& th = result.threads[t];
      const double hole = th.layerThickness > 0 ? th.layerThickness : th.thickness;
      // Its run's stitch nodes, outwards from the segment: the nearest lies by it, unless
      // the crossing is an offence, which scans the run.
      const int i0 = segs[c.seg].index, run = runOf[t][i0], n = static_cast<int>(world[t].size());
      double best = std::numeric_limits<double>::infinity();
      auto node = [&](int i) {
        if (th.points[i].kind == ThreadPointKind::Puncture) best = std::min(best, (world[t][i] - c.x).norm());
      };
      for (int j = 0; best > hole; ++j) {
        const int down = i0 - j, up = i0 + 1 + j;
        const bool inDown = down >= 0 && runOf[t][down] == run, inUp = up < n && runOf[t][up] == run;
        if (!inDown && !inUp) break;
        if (inDown) node(down);
        if (inUp) node(up);
      }
      if (best > hole)
        found.push_back({c.seg, "its " + th.name + " thread would cross fabric at " + at(c.x) + ", " +
                                    (std::isfinite(best) ? mm(best) + " mm from its stitch nodes" : "with no stitch node") +
                                    " (world mm)"});
    }
    for (const Touch& p : touches) {
      if (!segKept(p.u) || !segKept(p.v)) continue;
      const Seg &a = segs[p.u], &b = segs[p.v];
      if (a.thread == b.thread && runOf[a.thread][a.index] == runOf[b.thread][b.index]) {
        const int lo = std::min(a.index, b.index), hi = std::max(a.index, b.index);
        if (arc[a.thread][hi] - arc[a.thread][lo + 1] < 2 * result.threads[a.thread].thickness) continue;
      }
      // Of two, the repeat sewn later goes: operations are in construction order.
      auto order = [&](int k) {
        const Thread& th = result.threads[segs[k].thread];
        return std::make_tuple(th.operation, th.row, repeatOf(k));
      };
      const bool second = order(p.v) > order(p.u);
      const int k = second ? p.v : p.u, other = second ? p.u : p.v;
      const Thread& ot = result.threads[segs[other].thread];
      found.push_back({k, "its " + result.threads[segs[k].thread].name + " thread would touch " +
                              (ot.operation == result.threads[segs[k].thread].operation
                                   ? "its own " + ot.name + " thread"
                                   : operationNames.at(ot.operation) + "'s " + ot.name + " thread") +
                              " at " + at(p.x) + ", " + mm(p.distance) + " mm apart (world mm)"});
    }
    if (found.empty()) break;
    if (round >= options.rounds) {
      out.left = static_cast<int>(found.size());
      break;
    }
    for (const Offence& f : found) {
      const Thread& th = result.threads[segs[f.seg].thread];
      const int r = repeatOf(f.seg);
      if (r == kNoRepeat || !gone.insert({th.operation, th.row, r}).second) continue;
      double sigma = std::numeric_limits<double>::quiet_NaN();
      for (int t : rowThreads[{th.operation, th.row}])
        for (size_t i = 0; i < world[t].size(); ++i)
          if (result.threads[t].points[i].repeat == r) {
            if (std::isnan(sigma)) sigma = result.threads[t].points[i].seam[0];
            kept[t][i] = 0;
          }
      ++out.removedTotal;
      auto it = stitched.find(th.operation);
      if (it == stitched.end()) continue;
      if (out.removed[it->second]++ < options.warningsPerOperation) {
        if (static_cast<int>(out.warnings.size()) >= options.warningsInAll) continue;
        const OperationStitching& os = result.operations[it->second];
        out.warnings.push_back(operationNames.at(th.operation) + ": stitch " + std::to_string(os.stitchType) + ", row " +
                               std::to_string(th.row) + ": a repeat at " + mm(sigma) +
                               " mm along the seamline left out of the lifted garment: " + f.why);
      }
    }
  }
  const int unsaid = out.removedTotal - static_cast<int>(out.warnings.size());
  if (unsaid > 0)
    out.warnings.push_back("... and " + std::to_string(unsaid) + (unsaid == 1 ? " more repeat" : " more repeats") +
                           " left out (report.json: each operation's repeats_left_out_after_lift)");
  if (out.removedTotal > 0) out.kept = std::move(kept);
  return out;
}

}  // namespace stitch
}  // namespace trueseams
