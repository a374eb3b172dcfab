#include "trueseams/stitch/thread_output.h"

#include <algorithm>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <map>
#include <set>
#include <unordered_map>
#include <unordered_set>

#include "trueseams/geometry/segment_closest.h"
#include "trueseams/stitch/thread_clearance.h"
#include "trueseams/util/error.h"
#include "trueseams/util/radix_sort.h"

namespace trueseams {
namespace stitch {
namespace {

std::string hex(const Color& c) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "%02x%02x%02x", int(std::lround(std::clamp(c[0], 0.0, 1.0) * 255)),
                int(std::lround(std::clamp(c[1], 0.0, 1.0) * 255)), int(std::lround(std::clamp(c[2], 0.0, 1.0) * 255)));
  return buf;
}

void number(std::string& s, double v) {
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, 5);
  if (r.ec != std::errc()) r = std::to_chars(buf, buf + sizeof buf, v);
  s.append(buf, r.ptr);
}

std::string groupName(const std::string& op, int row, const std::string& thread) {
  std::string g = op + "/row" + std::to_string(row) + "/" + thread;
  for (char& c : g)
    if (c == ' ' || c == '\t') c = '_';
  return g;
}

template <class T>
void put(std::string& s, T v) {
  s.append(reinterpret_cast<const char*>(&v), sizeof v);
}

}  // namespace

std::vector<std::vector<Vec3d>> threadWorldPoints(const StitchResult& result, const std::vector<FabricMesh>& fabric,
                                                  const std::vector<int>& nodeOffset, const std::vector<Vec3d>& positions) {
  std::vector<std::vector<Vec3d>> out;
  out.reserve(result.threads.size());
  for (const auto& t : result.threads) {
    std::vector<Vec3d> w;
    w.reserve(t.points.size());
    for (const auto& p : t.points) w.push_back(evaluateAnchor(p.anchor, fabric, nodeOffset, positions));
    out.push_back(std::move(w));
  }
  return out;
}

namespace {

using Cell = std::array<long long, 3>;
struct CellHash {
  size_t operator()(const Cell& k) const { return std::hash<long long>()(k[0] * 73856093LL ^ k[1] * 19349663LL ^ k[2] * 83492791LL); }
};

Cell cellOf(const Vec3d& p, double size) {
  return Cell{static_cast<long long>(std::floor(p[0] / size)), static_cast<long long>(std::floor(p[1] / size)),
              static_cast<long long>(std::floor(p[2] / size))};
}

/// The box of cells from a to b (either corner first), grown by `by` cells.
std::pair<Cell, Cell> cellBox(const Cell& a, const Cell& b, long long by = 0) {
  Cell lo, hi;
  for (int k = 0; k < 3; ++k) lo[k] = std::min(a[k], b[k]) - by, hi[k] = std::max(a[k], b[k]) + by;
  return {lo, hi};
}

/// The block of 8 x 8 x 8 cells that cell c lies in.
Cell blockOf(const Cell& c) {
  Cell b;
  for (int k = 0; k < 3; ++k) b[k] = c[k] >= 0 ? c[k] / 8 : -((-c[k] + 7) / 8);
  return b;
}

/// Sorts (cell, segment) entries as std::sort would, through 64-bit keys (21 bits a
/// coordinate, order kept) when every cell fits: a frame's round 0 sorts ~5·10^5 of them.
void sortEntries(std::vector<std::pair<Cell, int>>& entries) {
  constexpr long long kBias = 1LL << 20;
  bool fits = true;
  for (const auto& e : entries)
    for (int k = 0; k < 3; ++k) fits = fits && e.first[k] >= -kBias && e.first[k] < kBias;
  if (!fits) {
    std::sort(entries.begin(), entries.end());
    return;
  }
  std::vector<std::pair<std::uint64_t, int>> packed(entries.size());
  for (size_t i = 0; i < entries.size(); ++i) {
    const Cell& c = entries[i].first;
    packed[i] = {static_cast<std::uint64_t>(c[0] + kBias) << 42 | static_cast<std::uint64_t>(c[1] + kBias) << 21 |
                     static_cast<std::uint64_t>(c[2] + kBias),
                 entries[i].second};
  }
  // Entries are made in increasing segment within a cell: the order std::sort gives.
  radixSortStable(packed);
  const std::uint64_t mask = (1ULL << 21) - 1;
  for (size_t i = 0; i < packed.size(); ++i) {
    const std::uint64_t k = packed[i].first;
    entries[i] = {Cell{static_cast<long long>(k >> 42) - kBias, static_cast<long long>((k >> 21) & mask) - kBias,
                       static_cast<long long>(k & mask) - kBias},
                  packed[i].second};
  }
}

/// Calls f(cell) for every cell of the box until it returns true; whether it did.
template <class F>
bool anyCell(const std::pair<Cell, Cell>& box, F&& f) {
  for (long long x = box.first[0]; x <= box.second[0]; ++x)
    for (long long y = box.first[1]; y <= box.second[1]; ++y)
      for (long long z = box.first[2]; z <= box.second[2]; ++z)
        if (f(Cell{x, y, z})) return true;
  return false;
}

}  // namespace

int separateThreads(const StitchResult& result, const std::vector<FabricMesh>& fabric, const std::vector<int>& nodeOffset,
                    const std::vector<Vec3d>& positions, std::vector<std::vector<Vec3d>>& world, int rounds) {
  // A point slides along the layer it is attached to only: a stitch node stays where it
  // pierces the fabric, a thread on a face keeps its distance to it (pushed across, the
  // threads pressed together on the inside of a turn would be pushed into the fabric).
  auto slide = [&](int t, int i, const Vec3d& dv) {
    const auto& p = result.threads[t].points[i];
    const auto& tri = fabric[p.anchor.mesh].triangles[p.anchor.triangle];
    const int o = nodeOffset[p.anchor.mesh];
    const Vec3d n = rightNormal(positions[o + tri[0]], positions[o + tri[1]], positions[o + tri[2]]);
    return dv - (dv | n) * n;
  };

  // The fabric's triangles near the threads as laid, in cells of a few thread thicknesses
  // (at least 1 mm); triangles larger than 8 cells (coarse fabric, a garment at another
  // scale) in blocks of 8 cells (below), if they come near the threads at all. Cells are
  // indexed when a move first asks for them: most threads need no move, and a garment has a
  // million triangles.
  double fcell = 1.0;
  for (const auto& t : result.threads) fcell = std::max(fcell, 4 * t.thickness);
  auto fkey = [&](const Vec3d& p) { return cellOf(p, fcell); };
  std::unordered_set<Cell, CellHash> pointCells;  // cells holding a thread point as laid
  Vec3d tlo(1e300, 1e300, 1e300), thi(-1e300, -1e300, -1e300);
  for (const auto& w : world)
    for (const auto& p : w) {
      tlo.minimize(p);
      thi.maximize(p);
      pointCells.insert(fkey(p));
    }
  auto nearThreads = [&](const Cell& c) {  // within one cell of a thread point
    return anyCell(cellBox(c, c, 1), [&](const Cell& n) { return pointCells.count(n) > 0; });
  };
  std::unordered_map<Cell, std::vector<std::array<int, 3>>, CellHash> fabricCells;  // indexed cells only
  // Large triangles in a grid of 8-cell blocks (a query looks at its segment's blocks
  // only); one over 4096 blocks (a garment-sized facet) in a list every query checks.
  const double lcell = 8 * fcell;
  auto lkey = [&](const Vec3d& p) { return cellOf(p, lcell); };
  std::unordered_map<Cell, std::vector<std::array<int, 3>>, CellHash> largeCells;
  std::vector<std::array<int, 3>> huge;
  // Blocks within two of a thread point: a tested segment is under a block long and starts
  // at a thread point moved by less than a block, so it stays in them. Large triangles
  // beyond are kept apart, for a query that would leave them.
  std::unordered_set<Cell, CellHash> threadBlocks, pointBlocks;
  for (const auto& w : world)
    for (const auto& p : w) pointBlocks.insert(lkey(p));
  for (const Cell& b : pointBlocks)
    anyCell(cellBox(b, b, 2), [&](const Cell& c) {
      threadBlocks.insert(c);
      return false;
    });
  // The thread blocks again as a dense bitmap over their bounding box (when it stays under
  // 2^26 blocks: a garment at any sane scale), so that every test, above all the scans over
  // the fabric below (most of a garment far from the threads), reads an array, not a hash.
  Cell blo{LLONG_MAX, LLONG_MAX, LLONG_MAX}, bhi{LLONG_MIN, LLONG_MIN, LLONG_MIN};
  for (const Cell& c : threadBlocks)
    for (int k = 0; k < 3; ++k) blo[k] = std::min(blo[k], c[k]), bhi[k] = std::max(bhi[k], c[k]);
  std::vector<char> blockMap;
  std::array<long long, 3> bdim{{0, 0, 0}};
  auto blockIndex = [&](const Cell& c) { return ((c[0] - blo[0]) * bdim[1] + (c[1] - blo[1])) * bdim[2] + (c[2] - blo[2]); };
  if (!threadBlocks.empty()) {
    for (int k = 0; k < 3; ++k) bdim[k] = bhi[k] - blo[k] + 1;
    if (bdim[0] * bdim[1] * bdim[2] <= (1LL << 26)) {
      blockMap.assign(static_cast<size_t>(bdim[0] * bdim[1] * bdim[2]), 0);
      for (const Cell& c : threadBlocks) blockMap[blockIndex(c)] = 1;
    }
  }
  auto isThreadBlock = [&](const Cell& c) {
    if (blockMap.empty()) return threadBlocks.count(c) > 0;
    for (int k = 0; k < 3; ++k)
      if (c[k] < blo[k] || c[k] > bhi[k]) return false;
    return blockMap[blockIndex(c)] != 0;
  };
  // May a box of (fine) cells hold a cell near the threads? Near-thread cells lie in
  // thread blocks.
  auto mayBeNear = [&](const Cell& ca, const Cell& cb) { return anyCell(cellBox(blockOf(ca), blockOf(cb)), isThreadBlock); };
  std::vector<std::array<int, 3>> farLarge;
  bool scanned = false;
  // The fabric near the threads filed on the first pass over it, so that a later pass
  // (a fresh cell, near a thread point, lies in a thread block) need only look at what is
  // filed in the fresh cells' blocks (on the sweatshirt the separation passed over the
  // whole fabric 29 times, most of its time). Runs of kRun triangles consecutive in a
  // mesh lie close together (a few mm for 32 of 1 mm on the skirt): a run whose box spans
  // at most 8 cells an axis is filed whole in each thread block its box meets (a triangle
  // of it meets only cells of that box), as (block << 32 | run). The triangles of the
  // other runs, and of runs not finite, one by one: a small one by the block of its first
  // cell (it spans at most two blocks an axis, so it is found from a fresh cell's block
  // and the seven below it), as (block << 32 | triangle), blocks numbered over the thread
  // blocks' bounds and one below. Filing every triangle (the skirt's threads come near
  // almost all of its 1.6 M) was most of a frame's separation. Without the thread blocks'
  // bitmap (a garment at an absurd scale) every pass looks at every triangle.
  constexpr size_t kRun = 32;
  std::vector<int> firstTriangle(fabric.size() + 1, 0);  // global number of mesh m's first
  std::vector<int> firstRun(fabric.size() + 1, 0);       // and of its first run
  for (size_t m = 0; m < fabric.size(); ++m) {
    firstTriangle[m + 1] = firstTriangle[m] + static_cast<int>(fabric[m].triangles.size());
    firstRun[m + 1] = firstRun[m] + static_cast<int>((fabric[m].triangles.size() + kRun - 1) / kRun);
  }
  const bool fileByBlock = !blockMap.empty();
  auto lowBlock = [&](const Cell& b) {
    return static_cast<std::uint64_t>(((b[0] - blo[0] + 1) * (bdim[1] + 1) + (b[1] - blo[1] + 1)) * (bdim[2] + 1) +
                                      (b[2] - blo[2] + 1));
  };
  std::vector<std::uint64_t> blockTriangles, blockRuns;  // sorted
  // Indexes `wanted` (cells not indexed yet): the triangles that meet one, in order.
  auto indexCells = [&](const std::unordered_set<Cell, CellHash>& wanted) {
    for (const Cell& c : wanted) fabricCells[c];
    std::unordered_set<Cell, CellHash> fresh;
    for (const Cell& c : wanted)
      if (nearThreads(c)) fresh.insert(c);
    const bool first = !scanned;
    scanned = true;
    if (fresh.empty() && !first) return;
    Cell flo{LLONG_MAX, LLONG_MAX, LLONG_MAX}, fhi{LLONG_MIN, LLONG_MIN, LLONG_MIN};
    for (const Cell& c : fresh)
      for (int k = 0; k < 3; ++k) flo[k] = std::min(flo[k], c[k]), fhi[k] = std::max(fhi[k], c[k]);
    std::unordered_set<Cell, CellHash> freshBlocks;  // the blocks holding a fresh cell
    for (const Cell& c : fresh) freshBlocks.insert(blockOf(c));
    // The fresh blocks marked 2 in the thread blocks' bitmap for this pass (a fresh cell's
    // block is a thread block): a triangle's cell outside them is no fresh cell, told by
    // an array read instead of a hash lookup (most of the first pass's time on the skirt).
    std::vector<size_t> marked;
    bool byMark = !blockMap.empty();
    for (const Cell& b : freshBlocks) {
      bool in = byMark;
      for (int k = 0; k < 3 && in; ++k) in = b[k] >= blo[k] && b[k] <= bhi[k];
      if (!in || blockMap[blockIndex(b)] != 1) {
        byMark = false;
        break;
      }
      blockMap[blockIndex(b)] = 2;
      marked.push_back(static_cast<size_t>(blockIndex(b)));
    }
    struct Unmark {  // on every way out
      std::vector<char>& map;
      const std::vector<size_t>& at;
      ~Unmark() {
        for (size_t i : at) map[i] = 1;
      }
    } unmark{blockMap, marked};
    auto maybeFresh = [&](const Cell& c) {
      if (!byMark) return true;
      const Cell b = blockOf(c);
      for (int k = 0; k < 3; ++k)
        if (b[k] < blo[k] || b[k] > bhi[k]) return false;
      return blockMap[blockIndex(b)] == 2;
    };
    // Triangle ti of mesh m: a large one filed, a small one's blocks filed (`file`: on the
    // first pass), and it into the fresh cells it meets (`fill`).
    auto triangle = [&](size_t m, size_t ti, bool file, bool fill) {
      const auto& t = fabric[m].triangles[ti];
      const int o = nodeOffset[m];
      const std::array<int, 3> g{{o + t[0], o + t[1], o + t[2]}};
      Vec3d lo = positions[g[0]], hi = lo;
      for (int k = 1; k < 3; ++k) {
        lo.minimize(positions[g[k]]);
        hi.maximize(positions[g[k]]);
      }
      bool apart = false;
      for (int c = 0; c < 3; ++c) apart = apart || hi[c] < tlo[c] - fcell || lo[c] > thi[c] + fcell;
      if (apart) return;
      const Cell ca = fkey(lo), cb = fkey(hi);
      if (cb[0] - ca[0] > 8 || cb[1] - ca[1] > 8 || cb[2] - ca[2] > 8) {
        if (file) {
          const auto blocks = cellBox(lkey(lo), lkey(hi));
          const auto& [la, lb] = blocks;
          if ((lb[0] - la[0] + 1) * (lb[1] - la[1] + 1) * (lb[2] - la[2] + 1) > 4096) {
            huge.push_back(g);
          } else if (!anyCell(blocks, isThreadBlock)) {
            farLarge.push_back(g);
          } else {
            anyCell(blocks, [&](const Cell& c) {
              if (isThreadBlock(c)) largeCells[c].push_back(g);
              return false;
            });
          }
        }
        return;
      }
      if (!mayBeNear(ca, cb)) return;
      if (file && fileByBlock)
        blockTriangles.push_back(lowBlock(blockOf(ca)) << 32 | static_cast<std::uint32_t>(firstTriangle[m] + static_cast<int>(ti)));
      if (!fill || fresh.empty()) return;
      for (int k = 0; k < 3; ++k)
        if (cb[k] < flo[k] || ca[k] > fhi[k]) return;
      anyCell(cellBox(ca, cb), [&](const Cell& c) {
        if (maybeFresh(c) && fresh.count(c)) fabricCells[c].push_back(g);
        return false;
      });
    };
    auto meshOf = [](const std::vector<int>& first, int id) {
      return static_cast<size_t>(std::upper_bound(first.begin(), first.end(), id) - first.begin() - 1);
    };
    // What run [r0, r1) of mesh m is to the threads, told by its box (the tests of
    // `triangle` on it instead of each triangle's): no triangle of it near, near in at most
    // 8 cells an axis (its cells ca..cb), or to be looked at triangle by triangle (a large
    // one may be in it, or a point is not finite).
    enum class Run { Far, Small, Each };
    auto runIs = [&](size_t m, size_t r0, size_t r1, Cell& ca, Cell& cb) {
      const int o = nodeOffset[m];
      const auto& tris = fabric[m].triangles;
      Vec3d lo = positions[o + tris[r0][0]], hi = lo;
      bool finite = true;
      for (size_t t = r0; t < r1; ++t)
        for (int k = 0; k < 3; ++k) {
          const Vec3d& p = positions[o + tris[t][k]];
          finite = finite && std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]);
          lo.minimize(p);
          hi.maximize(p);
        }
      if (!finite) return Run::Each;
      for (int c = 0; c < 3; ++c)
        if (hi[c] < tlo[c] - fcell || lo[c] > thi[c] + fcell) return Run::Far;
      ca = fkey(lo), cb = fkey(hi);
      if (cb[0] - ca[0] > 8 || cb[1] - ca[1] > 8 || cb[2] - ca[2] > 8) return Run::Each;
      return mayBeNear(ca, cb) ? Run::Small : Run::Far;
    };
    if (first && fileByBlock) {
      for (size_t m = 0; m < fabric.size(); ++m)
        for (size_t r0 = 0; r0 < fabric[m].triangles.size(); r0 += kRun) {
          const size_t r1 = std::min(fabric[m].triangles.size(), r0 + kRun);
          Cell ca, cb;
          const Run is = runIs(m, r0, r1, ca, cb);
          if (is == Run::Far) continue;
          if (is == Run::Small) {
            const std::uint64_t run = static_cast<std::uint64_t>(firstRun[m]) + r0 / kRun;
            anyCell(cellBox(blockOf(ca), blockOf(cb)), [&](const Cell& b) {
              if (isThreadBlock(b)) blockRuns.push_back(static_cast<std::uint64_t>(blockIndex(b)) << 32 | run);
              return false;
            });
            continue;
          }
          for (size_t ti = r0; ti < r1; ++ti) triangle(m, ti, true, false);
        }
      radixSortStable(blockRuns);
      radixSortStable(blockTriangles);
    }
    // (Without the bitmap, the first pass files the large triangles below.)
    if (fresh.empty() && (fileByBlock || !first)) return;
    // A fresh cell's block is a thread block (within one of a point's): where the runs it
    // meets are filed. Should one not be, every triangle is looked at.
    bool filed = fileByBlock;
    for (const Cell& b : freshBlocks) filed = filed && isThreadBlock(b);
    if (filed) {
      std::vector<int> near;
      for (const Cell& fb : freshBlocks) {
        const std::uint64_t rk = static_cast<std::uint64_t>(blockIndex(fb));
        for (auto e = std::lower_bound(blockRuns.begin(), blockRuns.end(), rk << 32); e != blockRuns.end() && (*e >> 32) == rk; ++e) {
          const int run = static_cast<int>(*e & 0xffffffffu);
          const size_t m = meshOf(firstRun, run);
          const size_t r0 = static_cast<size_t>(run - firstRun[m]) * kRun, r1 = std::min(fabric[m].triangles.size(), r0 + kRun);
          for (size_t t = r0; t < r1; ++t) near.push_back(firstTriangle[m] + static_cast<int>(t));
        }
        for (long long dx = -1; dx <= 0; ++dx)
          for (long long dy = -1; dy <= 0; ++dy)
            for (long long dz = -1; dz <= 0; ++dz) {
              const std::uint64_t key = lowBlock(Cell{fb[0] + dx, fb[1] + dy, fb[2] + dz});
              auto e = std::lower_bound(blockTriangles.begin(), blockTriangles.end(), key << 32);
              for (; e != blockTriangles.end() && (*e >> 32) == key; ++e) near.push_back(static_cast<int>(*e & 0xffffffffu));
            }
      }
      // In increasing number: each fresh cell's triangles in the order a pass over the
      // fabric gives.
      std::sort(near.begin(), near.end());
      near.erase(std::unique(near.begin(), near.end()), near.end());
      for (int id : near) {
        const size_t m = meshOf(firstTriangle, id);
        triangle(m, static_cast<size_t>(id - firstTriangle[m]), false, true);
      }
      return;
    }
    // Every triangle, but for the runs far from the threads.
    for (size_t m = 0; m < fabric.size(); ++m)
      for (size_t r0 = 0; r0 < fabric[m].triangles.size(); r0 += kRun) {
        const size_t r1 = std::min(fabric[m].triangles.size(), r0 + kRun);
        Cell ca, cb;
        if (runIs(m, r0, r1, ca, cb) == Run::Far) continue;
        for (size_t ti = r0; ti < r1; ++ti) triangle(m, ti, first && !fileByBlock, true);
      }
  };
  auto segmentCells = [&](const Vec3d& a, const Vec3d& b, std::unordered_set<Cell, CellHash>& out) {
    if (!((b - a).norm() < 8 * fcell)) return;  // a long run: never tested (below)
    anyCell(cellBox(fkey(a), fkey(b)), [&](const Cell& c) {
      if (!fabricCells.count(c)) out.insert(c);
      return false;
    });
  };
  // The fabric a segment meets other than at a stitch node at its ends: how many triangles
  // (each once, counted up to `limit`) and how far the farthest crossing lies from the
  // nearest of `nodes` (infinity with none). `count` -1: a segment longer than a few cells,
  // a long run (an overedge looper's way to the edge), never moved.
  struct Hits {
    int count = 0;
    double farthest = 0;
  };
  auto segmentHits = [&](const Vec3d& a, const Vec3d& b, bool aNode, bool bNode, double atNode,
                         const std::vector<Vec3d>& nodes, int limit) {
    Hits h;
    if (!((b - a).norm() < 8 * fcell)) {
      h.count = -1;
      return h;
    }
    std::unordered_set<Cell, CellHash> missing;
    segmentCells(a, b, missing);
    if (!missing.empty() || !scanned) indexCells(missing);
    const double len = (b - a).norm();
    // Where along a–b (0..1) the segment meets triangle g, or -1.
    auto hit = [&](const std::array<int, 3>& g) {
      const Vec3d &p0 = positions[g[0]], &p1 = positions[g[1]], &p2 = positions[g[2]];
      const Vec3d d = b - a, e1 = p1 - p0, e2 = p2 - p0, pv = d % e2;
      const double det = e1 | pv;
      if (std::abs(det) < 1e-18) return -1.0;
      const Vec3d tv = a - p0, qv = tv % e1;
      const double u = (tv | pv) / det, v = (d | qv) / det, sp = (e2 | qv) / det;
      if (u < 0 || v < 0 || u + v > 1 || sp < 0 || sp > 1) return -1.0;
      if ((aNode && sp * len < atNode) || (bNode && (1 - sp) * len < atNode)) return -1.0;
      return sp;
    };
    // A triangle in several cells is tested again (cheaper than a set of those tested) and
    // counted once. True once `limit` are met.
    std::vector<std::array<int, 3>> met;
    auto test = [&](const std::array<int, 3>& g) {
      const double sp = hit(g);
      if (sp < 0 || std::find(met.begin(), met.end(), g) != met.end()) return false;
      met.push_back(g);
      const Vec3d x = a + sp * (b - a);
      double fromNode = std::numeric_limits<double>::infinity();
      for (const Vec3d& n : nodes) fromNode = std::min(fromNode, (x - n).norm());
      h.farthest = std::max(h.farthest, fromNode);
      return static_cast<int>(met.size()) >= limit;
    };
    auto done = [&] {
      h.count = static_cast<int>(met.size());
      return h;
    };
    for (const auto& g : huge)
      if (test(g)) return done();
    auto hitsIn = [&](const auto& cells, const Cell& c) {
      auto it = cells.find(c);
      if (it == cells.end()) return false;
      for (const auto& g : it->second)
        if (test(g)) return true;
      return false;
    };
    bool beyond = false;
    if (anyCell(cellBox(lkey(a), lkey(b)), [&](const Cell& c) {
          beyond = beyond || !isThreadBlock(c);
          return hitsIn(largeCells, c);
        }))
      return done();
    if (beyond)
      for (const auto& g : farLarge)
        if (test(g)) return done();
    anyCell(cellBox(fkey(a), fkey(b)), [&](const Cell& c) { return hitsIn(fabricCells, c); });
    return done();
  };
  // segmentHits of the two segments point i of thread t ends (none: no hits), each up to
  // its limit; a crossing within 1/200 of the thread's thickness of a stitch node (1 µm at
  // 0.2 mm) is that node, and distances are to the thread's stitch nodes within eight
  // points either side, where they are now.
  std::vector<Vec3d> nodes;
  auto fabricHits = [&](int t, int i, std::array<int, 2> limit) {
    const auto& pts = result.threads[t].points;
    const int n = static_cast<int>(world[t].size());
    nodes.clear();
    for (int j = std::max(0, i - 8); j <= std::min(n - 1, i + 8); ++j)
      if (pts[j].kind == ThreadPointKind::Puncture) nodes.push_back(world[t][j]);
    const bool node = pts[i].kind == ThreadPointKind::Puncture;
    const double atNode = 5e-3 * result.threads[t].thickness;
    std::array<Hits, 2> h;
    if (i > 0)
      h[0] = segmentHits(world[t][i - 1], world[t][i], pts[i - 1].kind == ThreadPointKind::Puncture, node, atNode,
                         nodes, limit[0]);
    if (i + 1 < n)
      h[1] = segmentHits(world[t][i], world[t][i + 1], node, pts[i + 1].kind == ThreadPointKind::Puncture, atNode,
                         nodes, limit[1]);
    return h;
  };
  // May point i of thread t move from `old` to where it is now? Not if one of its segments
  // then meets fabric more often than before, or farther from the thread's stitch nodes
  // than before (or than its needle hole's reach: Thread::layerThickness, at least the
  // thread's thickness). A segment through a layer beside a stitch node (a lifted interlock
  // at a tight turn; trueseams-validate counts it as that puncture's) may slide on, but a
  // clean one stays clean, a crossing does not wander off along the thread, and one with no
  // stitch node near stays put. Most moves are clean: the figures before are taken only
  // when needed.
  auto mayMove = [&](int t, int i, const Vec3d& old) {
    std::array<Hits, 2> after = fabricHits(t, i, {{1, 1}});
    if (after[0].count == 0 && after[1].count == 0) return true;
    if (after[0].count < 0 || after[1].count < 0) return false;
    const Vec3d now = world[t][i];
    world[t][i] = old;
    const std::array<Hits, 2> before = fabricHits(t, i, {{INT_MAX, INT_MAX}});
    world[t][i] = now;
    for (int k = 0; k < 2; ++k)
      if (before[k].count == 0 && after[k].count > 0) return false;
    after = fabricHits(t, i, {{before[0].count + 1, before[1].count + 1}});
    const double hole = std::max(result.threads[t].thickness, result.threads[t].layerThickness);
    for (int k = 0; k < 2; ++k)
      if (after[k].count > before[k].count || !(after[k].farthest <= std::max(before[k].farthest, hole)) ||
          after[k].farthest == std::numeric_limits<double>::infinity())
        return false;
    return true;
  };

  struct Seg {
    int thread, index;
  };
  std::vector<Seg> segs;
  std::vector<int> firstSeg(world.size() + 1, 0);
  double cell = 0;
  for (size_t t = 0; t < world.size(); ++t) {
    firstSeg[t] = static_cast<int>(segs.size());
    for (size_t i = 0; i + 1 < world[t].size(); ++i) {
      segs.push_back({static_cast<int>(t), static_cast<int>(i)});
      cell = std::max(cell, result.threads[t].thickness);
    }
  }
  firstSeg[world.size()] = static_cast<int>(segs.size());
  if (segs.empty()) return 0;
  cell = std::max(4 * cell, 0.5);
  const double grow = 0.25 * cell;
  // Two segments of one thread less than `d` of it apart, as it lies now: exempt, as in
  // trueseams-validate (the arc length between them changes as points slide, so a pair
  // exempt as laid may not be after a move).
  auto closeAlong = [&](const Seg& u, const Seg& v, double d) {
    if (u.thread != v.thread) return false;
    const int lo = std::min(u.index, v.index), hi = std::max(u.index, v.index);
    const auto& w = world[u.thread];
    double gap = 0;
    for (int k = lo + 1; k < hi && gap < d; ++k) gap += (w[k + 1] - w[k]).norm();
    return gap < d;
  };
  auto key = [&](double v) { return static_cast<long long>(std::floor(v / cell)); };
  // A pair is looked at again only if one of its segments moved or pushed in the round
  // before: every other pair has the same ends as when it was found far enough apart.
  std::vector<char> active(segs.size(), 1);
  int moved = 0;
  // Each segment's box, grown by a thread thickness (two segments closer than that share a
  // cell), and the segments of every cell in increasing order: built in the first round,
  // then kept up to date for the segments whose points move, so that a later round costs
  // what moved, not every segment again.
  auto segBox = [&](size_t k, Cell& lo, Cell& hi) {
    const Vec3d& a = world[segs[k].thread][segs[k].index];
    const Vec3d& b = world[segs[k].thread][segs[k].index + 1];
    for (int c = 0; c < 3; ++c) {
      lo[c] = key(std::min(a[c], b[c]) - grow);
      hi[c] = key(std::max(a[c], b[c]) + grow);
    }
  };
  auto forCells = [](const Cell& lo, const Cell& hi, const auto& f) {
    anyCell(std::make_pair(lo, hi), [&](const Cell& c) {
      f(c);
      return false;
    });
  };
  std::vector<Cell> boxLo(segs.size()), boxHi(segs.size());
  for (size_t k = 0; k < segs.size(); ++k) segBox(k, boxLo[k], boxHi[k]);
  // The segments of each cell: round 0's sorted entries, and apart from them the lists of
  // the cells whose segments changed since (a few near what moved; a map of every cell's
  // list cost a tenth of a frame's threads to build and free).
  std::vector<std::pair<Cell, int>> laid;
  std::unordered_map<Cell, std::vector<int>, CellHash> changed;
  auto laidIn = [&](const Cell& c) {
    const auto [a, b] = std::equal_range(laid.begin(), laid.end(), std::make_pair(c, 0),
                                         [](const auto& x, const auto& y) { return x.first < y.first; });
    std::vector<int> v;
    for (auto e = a; e != b; ++e) v.push_back(e->second);
    return v;
  };
  auto segmentsIn = [&](const Cell& c) {
    const auto it = changed.find(c);
    return it != changed.end() ? it->second : laidIn(c);
  };
  auto changing = [&](const Cell& c) -> std::vector<int>& {  // the cell's list, to change
    if (auto it = changed.find(c); it != changed.end()) return it->second;
    return changed.emplace(c, laidIn(c)).first->second;
  };
  for (int round = 0; round < rounds; ++round) {
    // (cell, segment) entries of the cells an active segment's box overlaps (every cell in
    // the first round), sorted by cell and within a cell by segment.
    std::vector<std::pair<Cell, int>> entries;
    if (round == 0) {
      // Counted first and held at their size (32 bytes each, ~10^6 on a garment: grown, they
      // were the skirt's peak memory).
      size_t count = 0;
      for (size_t k = 0; k < segs.size(); ++k)
        count += static_cast<size_t>((boxHi[k][0] - boxLo[k][0] + 1) * (boxHi[k][1] - boxLo[k][1] + 1) *
                                     (boxHi[k][2] - boxLo[k][2] + 1));
      laid.reserve(count);
      for (size_t k = 0; k < segs.size(); ++k)
        forCells(boxLo[k], boxHi[k], [&](const Cell& c) { laid.push_back({c, static_cast<int>(k)}); });
      sortEntries(laid);
    } else {
      std::unordered_set<Cell, CellHash> activeCells;
      for (size_t k = 0; k < segs.size(); ++k)
        if (active[k]) forCells(boxLo[k], boxHi[k], [&](const Cell& c) { activeCells.insert(c); });
      if (activeCells.empty()) break;
      for (const Cell& c : activeCells)
        for (int k : segmentsIn(c)) entries.push_back({c, k});
      sortEntries(entries);
    }
    const std::vector<std::pair<Cell, int>>& listed = round == 0 ? laid : entries;
    std::vector<std::pair<Vec3d, std::pair<int, int>>> pushes;  // displacement, (thread, point)
    std::vector<char> pushed(segs.size(), 0);
    std::vector<int> list;
    for (size_t e0 = 0; e0 < listed.size();) {
      size_t e1 = e0;
      list.clear();
      const Cell cell = listed[e0].first;
      while (e1 < listed.size() && listed[e1].first == cell) list.push_back(listed[e1++].second);
      e0 = e1;
      for (size_t i = 0; i < list.size(); ++i)
        for (size_t j = i + 1; j < list.size(); ++j) {
          if (!active[list[i]] && !active[list[j]]) continue;
          const Seg &u = segs[list[i]], &v = segs[list[j]];
          const double d = 0.5 * (result.threads[u.thread].thickness + result.threads[v.thread].thickness);
          if (closeAlong(u, v, 2 * d)) continue;
          // A pair is looked at in the first cell the two boxes share: the lowest corner of
          // their overlap, which the sorted order meets first. It is listed, in round 0
          // because every cell is and later because one of the two is active and every cell
          // of an active segment's box is. So these are the pairs, in the order, that a set
          // of the pairs seen gives, without the set (most of a round's time on a garment's
          // ~10^5 thread segments).
          const Cell& a = boxLo[list[i]];
          const Cell& b = boxLo[list[j]];
          if (Cell{std::max(a[0], b[0]), std::max(a[1], b[1]), std::max(a[2], b[2])} != cell) continue;
          const Vec3d &a0 = world[u.thread][u.index], &a1 = world[u.thread][u.index + 1];
          const Vec3d &b0 = world[v.thread][v.index], &b1 = world[v.thread][v.index + 1];
          const geometry::SegmentClosest cp = geometry::closestPoints(a0, a1, b0, b1);
          const double sa = cp.s, tb = cp.t;
          const Vec3d gap = cp.gap;
          const double dist = gap.norm();
          if (dist >= d || dist < 1e-12) continue;
          // Each side takes half the shortfall at its closest point, its ends in proportion to
          // how close each is (a little more than enough: the pushes of one round add up).
          const Vec3d n = gap / dist * (0.5 * (1.05 * d - dist));
          for (int e = 0; e < 2; ++e) {
            const double wu = e == 0 ? 1 - sa : sa, wv = e == 0 ? 1 - tb : tb;
            pushes.push_back({slide(u.thread, u.index + e, n * wu * 2), {u.thread, u.index + e}});
            pushes.push_back({slide(v.thread, v.index + e, -n * wv * 2), {v.thread, v.index + e}});
          }
          pushed[list[i]] = pushed[list[j]] = 1;
          ++moved;
        }
    }
    if (pushes.empty()) break;
    // Every point's moves of the round together; a point whose move would make one of its
    // two segments meet fabric (away from a stitch node) stays where it was.
    std::map<std::pair<int, int>, Vec3d> total;
    for (const auto& [dv, at] : pushes) total.emplace(at, Vec3d(0, 0, 0)).first->second += dv;
    {
      // The cells the round's fabric tests may ask for, indexed in one pass: each moved
      // point's two segments, either end old or new.
      std::unordered_set<Cell, CellHash> wanted;
      auto ends = [&](int t, int i) {
        const Vec3d p = world[t][i];
        auto it = total.find({t, i});
        return std::make_pair(p, it == total.end() ? p : Vec3d(p + it->second));
      };
      for (const auto& [at, dv] : total)
        for (int nb : {at.second - 1, at.second + 1}) {
          if (nb < 0 || nb >= static_cast<int>(world[at.first].size())) continue;
          const auto [p0, p1] = ends(at.first, at.second);
          const auto [q0, q1] = ends(at.first, nb);
          for (const Vec3d& p : {p0, p1})
            for (const Vec3d& q : {q0, q1}) segmentCells(p, q, wanted);
        }
      if (!wanted.empty() || !scanned) indexCells(wanted);
    }
    std::fill(active.begin(), active.end(), 0);
    for (size_t k = 0; k < segs.size(); ++k) active[k] = pushed[k];
    for (const auto& [at, dv] : total) {
      const Vec3d old = world[at.first][at.second];
      world[at.first][at.second] = old + dv;
      if (!mayMove(at.first, at.second, old)) {
        world[at.first][at.second] = old;
        continue;
      }
      const int k = firstSeg[at.first] + at.second;  // the segments the point ends
      for (int s : {k - 1, k}) {
        if (s < firstSeg[at.first] || s >= firstSeg[at.first + 1]) continue;
        active[s] = 1;
        Cell lo, hi;
        segBox(s, lo, hi);
        if (lo == boxLo[s] && hi == boxHi[s]) continue;
        forCells(boxLo[s], boxHi[s], [&](const Cell& c) {
          auto& v = changing(c);
          const auto it = std::lower_bound(v.begin(), v.end(), s);
          TRUESEAMS_ASSERT(it != v.end() && *it == s, "a segment is missing from a cell of its box");
          v.erase(it);
        });
        boxLo[s] = lo;
        boxHi[s] = hi;
        forCells(lo, hi, [&](const Cell& c) {
          auto& v = changing(c);
          v.insert(std::lower_bound(v.begin(), v.end(), s), s);
        });
      }
    }
  }
  return moved;
}

std::string threadsObj(const StitchResult& result, const std::vector<std::vector<Vec3d>>& world,
                       const std::vector<std::string>& operationNames, const std::string& mtlName,
                       const std::vector<std::vector<char>>& kept) {
  std::string s =
      "# TrueSeams threads (paper §8), world positions in millimetres. One group per operation, needle row and\n"
      "# thread; 'p' names the thread's stitch nodes (where it crosses fabric layers); colours in " + mtlName + ".\n"
      "mtllib " + mtlName + "\n";
  size_t base = 1;
  for (size_t k = 0; k < result.threads.size(); ++k) {
    const Thread& t = result.threads[k];
    const auto runs = keptRuns(kept, k, world[k].size());
    if (runs.empty()) continue;
    s += "g " + groupName(operationNames.at(t.operation), t.row, t.name) + "\n";
    s += "usemtl thread_" + hex(t.colour) + "\n";
    for (const auto& [a, b] : runs)
      for (int i = a; i < b; ++i) {
        const Vec3d& p = world[k][i];
        s += "v ";
        number(s, p[0]);
        s += ' ';
        number(s, p[1]);
        s += ' ';
        number(s, p[2]);
        s += '\n';
      }
    std::string p;
    size_t at = base;
    for (const auto& [a, b] : runs) {
      s += 'l';
      for (int i = a; i < b; ++i) {
        s += ' ' + std::to_string(at + (i - a));
        if (t.points[i].kind == ThreadPointKind::Puncture) p += ' ' + std::to_string(at + (i - a));
      }
      s += '\n';
      at += b - a;
    }
    if (!p.empty()) s += "p" + p + "\n";
    base = at;
  }
  return s;
}

std::string threadsMtl(const StitchResult& result) {
  std::set<std::string> seen;
  std::string s = "# TrueSeams thread colours (sRGB), one material per colour\n";
  for (const auto& t : result.threads) {
    const std::string h = hex(t.colour);
    if (!seen.insert(h).second) continue;
    char buf[128];
    std::snprintf(buf, sizeof buf, "newmtl thread_%s\nKd %.4f %.4f %.4f\n", h.c_str(), t.colour[0], t.colour[1], t.colour[2]);
    s += buf;
  }
  return s;
}

std::string threadTubesPly(const StitchResult& result, const std::vector<std::vector<Vec3d>>& world, int sides,
                           const std::vector<std::vector<char>>& kept) {
  sides = std::max(3, sides);
  std::vector<float> verts;                  // x y z
  std::vector<std::array<std::uint8_t, 3>> colours;
  std::vector<std::array<std::int32_t, 3>> faces;
  for (size_t k = 0; k < result.threads.size(); ++k)
   for (const auto& [from, to] : keptRuns(kept, k, world[k].size())) {
    // Drop repeated points: a tube needs a direction at every ring.
    std::vector<Vec3d> p;
    for (int i = from; i < to; ++i) {
      const Vec3d& q = world[k][i];
      if (p.empty() || (q - p.back()).norm() > 1e-9) p.push_back(q);
    }
    if (p.size() < 2) continue;
    const double r = 0.5 * result.threads[k].thickness;
    const Color& c = result.threads[k].colour;
    const std::array<std::uint8_t, 3> rgb{{std::uint8_t(std::lround(std::clamp(c[0], 0.0, 1.0) * 255)),
                                            std::uint8_t(std::lround(std::clamp(c[1], 0.0, 1.0) * 255)),
                                            std::uint8_t(std::lround(std::clamp(c[2], 0.0, 1.0) * 255))}};
    const int first = static_cast<int>(verts.size() / 3);
    // Parallel transport of a normal along the polyline.
    Vec3d tan0 = (p[1] - p[0]).normalized();
    Vec3d nrm = std::abs(tan0[2]) < 0.9 ? tan0 % Vec3d(0, 0, 1) : tan0 % Vec3d(1, 0, 0);
    nrm.normalize();
    for (size_t i = 0; i < p.size(); ++i) {
      Vec3d tan = i == 0 ? p[1] - p[0] : i + 1 == p.size() ? p[i] - p[i - 1] : (p[i + 1] - p[i]).normalized() + (p[i] - p[i - 1]).normalized();
      if (tan.norm() < 1e-12) tan = p[i] - p[i - 1];
      tan.normalize();
      nrm = nrm - (nrm | tan) * tan;
      if (nrm.norm() < 1e-9) nrm = std::abs(tan[2]) < 0.9 ? tan % Vec3d(0, 0, 1) : tan % Vec3d(1, 0, 0);
      nrm.normalize();
      const Vec3d bin = tan % nrm;
      for (int j = 0; j < sides; ++j) {
        const double a = 2 * M_PI * j / sides;
        const Vec3d q = p[i] + r * (std::cos(a) * nrm + std::sin(a) * bin);
        verts.insert(verts.end(), {float(q[0]), float(q[1]), float(q[2])});
        colours.push_back(rgb);
      }
    }
    const int rings = static_cast<int>(p.size());
    for (int i = 0; i + 1 < rings; ++i)
      for (int j = 0; j < sides; ++j) {
        const int a = first + i * sides + j, b = first + i * sides + (j + 1) % sides;
        const int c2 = a + sides, d2 = b + sides;
        faces.push_back({a, b, d2});
        faces.push_back({a, d2, c2});
      }
    // Caps: a fan from each end ring's first vertex.
    for (int j = 1; j + 1 < sides; ++j) {
      faces.push_back({first, first + j + 1, first + j});
      const int e = first + (rings - 1) * sides;
      faces.push_back({e, e + j, e + j + 1});
    }
  }
  std::string s = "ply\nformat binary_little_endian 1.0\ncomment TrueSeams thread tubes, units mm\nelement vertex " +
                  std::to_string(colours.size()) +
                  "\nproperty float x\nproperty float y\nproperty float z\nproperty uchar red\nproperty uchar green\n"
                  "property uchar blue\nelement face " + std::to_string(faces.size()) +
                  "\nproperty list uchar int vertex_indices\nend_header\n";
  for (size_t v = 0; v < colours.size(); ++v) {
    put(s, verts[3 * v]);
    put(s, verts[3 * v + 1]);
    put(s, verts[3 * v + 2]);
    for (auto c : colours[v]) put(s, c);
  }
  for (const auto& f : faces) {
    put(s, std::uint8_t(3));
    for (auto i : f) put(s, i);
  }
  return s;
}

}  // namespace stitch
}  // namespace trueseams
