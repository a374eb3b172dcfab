#include "trueseams/lift/layer_separation.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <thread>

#include "trueseams/geometry/triangle_crossing.h"
#include "trueseams/util/error.h"
#include "trueseams/util/parallel.h"
#include "trueseams/util/radix_sort.h"

namespace trueseams {
namespace lift {
namespace {

struct Box {
  Vec3d lo{std::numeric_limits<double>::max()}, hi{-std::numeric_limits<double>::max()};
  void add(const Vec3d& p) { lo.minimize(p), hi.maximize(p); }
  void grow(double by) { lo -= Vec3d(by, by, by), hi += Vec3d(by, by, by); }
  bool meets(const Box& b) const {
    for (int d = 0; d < 3; ++d)
      if (hi[d] < b.lo[d] || b.hi[d] < lo[d]) return false;
    return true;
  }
};

using Tri = std::array<int, 3>;
using Pair = std::pair<int, int>;

/// Node positions, those in `over` (sorted by node) in place of `base`'s: a trial re-lift
/// seen without writing it.
struct PositionView {
  PositionView(const std::vector<Vec3d>& b, const std::vector<std::pair<int, Vec3d>>* o = nullptr) : base(b), over(o) {}
  const std::vector<Vec3d>& base;
  const std::vector<std::pair<int, Vec3d>>* over;
  const Vec3d& operator[](int node) const {
    if (over) {
      const auto it = std::lower_bound(over->begin(), over->end(), node,
                                       [](const std::pair<int, Vec3d>& m, int n) { return m.first < n; });
      if (it != over->end() && it->first == node) return it->second;
    }
    return base[node];
  }
};

Box boxOf(const Tri& t, const PositionView& positions) {
  Box b;
  for (int k = 0; k < 3; ++k) b.add(positions[t[k]]);
  return b;
}

/// A uniform grid's cell keys: 21 bits a coordinate (wrapping, so a key names a cell or
/// its far aliases; callers test the boxes themselves).
struct Cells {
  double size = 1;
  long long at(double x) const { return static_cast<long long>(std::floor(x / size)); }
  /// How many cells `b` covers (as a double: a garment-sized box in fine cells overflows).
  double count(const Box& b) const {
    double n = 1;
    for (int d = 0; d < 3; ++d) n *= double(at(b.hi[d]) - at(b.lo[d]) + 1);
    return n;
  }
  /// Boxes over more cells than this are kept apart and tested against every box: one
  /// huge triangle (a coarse mesh beside fine seams) must not fill the grid.
  static constexpr double kMaxCells = 512;
  static std::uint64_t key(long long x, long long y, long long z) {
    return static_cast<std::uint64_t>(x & 0x1fffff) | static_cast<std::uint64_t>(y & 0x1fffff) << 21 |
           static_cast<std::uint64_t>(z & 0x1fffff) << 42;
  }
  template <class F>
  void forEach(const Box& b, F&& f) const {
    for (long long x = at(b.lo[0]); x <= at(b.hi[0]); ++x)
      for (long long y = at(b.lo[1]); y <= at(b.hi[1]); ++y)
        for (long long z = at(b.lo[2]); z <= at(b.hi[2]); ++z) f(key(x, y, z));
  }
};

/// Twice the median of the boxes' largest extents (`ext`, reordered): a grid cell a box of
/// the set meets a few of.
double cellForExtents(std::vector<double>& ext) {
  if (ext.empty()) return 1;
  std::nth_element(ext.begin(), ext.begin() + static_cast<std::ptrdiff_t>(ext.size() / 2), ext.end());
  return std::max(2 * ext[ext.size() / 2], 1e-300);
}

double cellFor(const std::vector<Box>& boxes) {
  std::vector<double> ext;
  ext.reserve(boxes.size());
  for (const Box& b : boxes) ext.push_back((b.hi - b.lo).max());
  return cellForExtents(ext);
}

/// The tested nodes' neighbours in the fabric, compressed (one array for all, not a vector
/// per node: on the sweatshirt 4·10^5 of those were 25 MB at the lift's peak). Node v's
/// neighbours, increasing, are next[first[v]] .. next[first[v + 1] - 1].
struct Adjacency {
  std::vector<int> first, next;
};

/// Adjacency over `n` local nodes of the triangles `tris` (global nodes, numbered by `local`).
Adjacency adjacencyOf(const std::vector<Tri>& tris, const std::vector<int>& local, size_t n) {
  Adjacency a;
  a.first.assign(n + 1, 0);
  for (const auto& t : tris)
    for (int k = 0; k < 3; ++k) a.first[local[t[k]] + 1] += 2;  // each corner: its two edges
  for (size_t v = 0; v < n; ++v) a.first[v + 1] += a.first[v];
  a.next.resize(static_cast<size_t>(a.first[n]));
  std::vector<int> fill(a.first.begin(), a.first.end() - 1);
  for (const auto& t : tris)
    for (int k = 0; k < 3; ++k) {
      const int u = local[t[k]], v = local[t[(k + 1) % 3]];
      a.next[fill[u]++] = v;
      a.next[fill[v]++] = u;
    }
  std::vector<int>().swap(fill);
  int out = 0;  // each list sorted, without repeats, packed down in place
  for (size_t v = 0; v < n; ++v) {
    const auto b = a.next.begin() + a.first[v], e = a.next.begin() + a.first[v + 1];
    std::sort(b, e);
    const int kept = static_cast<int>(std::unique(b, e) - b);
    if (out != a.first[v]) std::copy(b, b + kept, a.next.begin() + out);  // down, never onto itself
    a.first[v] = out;
    out += kept;
  }
  a.first[n] = out;
  a.next.resize(static_cast<size_t>(out));
  a.next.shrink_to_fit();
  return a;
}

/// Breadth-first rings over `adj` around `from` out to `depth`: ring[v] is set for every
/// node reached (`ring` holds -1 for every node on entry), which are returned nearest
/// first; the caller puts -1 back.
std::vector<int> ringsAround(const Adjacency& adj, const std::vector<int>& from, int depth, std::vector<int>& ring) {
  std::vector<int> reached;
  for (int v : from)
    if (ring[v] < 0) ring[v] = 0, reached.push_back(v);
  for (size_t i = 0; i < reached.size(); ++i) {
    const int v = reached[i];
    if (ring[v] == depth) continue;
    for (int e = adj.first[v]; e < adj.first[v + 1]; ++e) {
      const int w = adj.next[e];
      if (ring[w] < 0) ring[w] = ring[v] + 1, reached.push_back(w);
    }
  }
  return reached;
}

/// The crossing pairs (indices into `tris`, first < second, in increasing order) among the
/// triangles `subset` at `positions`. Each pair of boxes that meet is tested once, in the
/// cell of the low corner of their overlap.
std::vector<Pair> crossings(const std::vector<Tri>& tris, const std::vector<int>& subset,
                            const PositionView& positions) {
  std::vector<Pair> out;
  if (subset.size() < 2) return out;
  // Corners read once (a view with trial moves looks each up), boxes from them.
  std::vector<std::array<Vec3d, 3>> corners(subset.size());
  std::vector<Box> boxes(subset.size());
  for (size_t i = 0; i < subset.size(); ++i)
    for (int k = 0; k < 3; ++k) corners[i][k] = positions[tris[subset[i]][k]], boxes[i].add(corners[i][k]);
  const Cells cells{cellFor(boxes)};
  std::vector<std::pair<std::uint64_t, int>> entries;
  std::vector<int> big;
  // Each box's low corner cell, for the test below of the cell a pair is looked at in (the
  // cell of the overlap's low corner is the larger of the two boxes' low cells, axis by
  // axis: no floor a pair).
  std::vector<std::array<long long, 3>> lowCell(subset.size());
  for (size_t i = 0; i < subset.size(); ++i) {
    for (int d = 0; d < 3; ++d) lowCell[i][d] = cells.at(boxes[i].lo[d]);
    if (cells.count(boxes[i]) > Cells::kMaxCells) {
      big.push_back(static_cast<int>(i));
      continue;
    }
    cells.forEach(boxes[i], [&](std::uint64_t k) { entries.push_back({k, static_cast<int>(i)}); });
  }
  // Made in increasing i: sorted stably by key, the order std::sort gives the pairs.
  radixSortStable(entries);
  for (int a : big)
    for (size_t b = 0; b < subset.size(); ++b)
      if (static_cast<int>(b) != a && boxes[a].meets(boxes[b]) &&
          geometry::trianglesCross(tris[subset[a]], corners[a], tris[subset[b]], corners[b]))
        out.push_back({std::min(subset[a], subset[b]), std::max(subset[a], subset[b])});
  for (size_t e0 = 0; e0 < entries.size();) {
    size_t e1 = e0;
    while (e1 < entries.size() && entries[e1].first == entries[e0].first) ++e1;
    for (size_t i = e0; i < e1; ++i)
      for (size_t j = i + 1; j < e1; ++j) {
        const int a = entries[i].second, b = entries[j].second;
        const auto& ca = lowCell[a];
        const auto& cb = lowCell[b];
        if (Cells::key(std::max(ca[0], cb[0]), std::max(ca[1], cb[1]), std::max(ca[2], cb[2])) != entries[e0].first)
          continue;
        if (!boxes[a].meets(boxes[b])) continue;
        if (geometry::trianglesCross(tris[subset[a]], corners[a], tris[subset[b]], corners[b]))
          out.push_back({std::min(subset[a], subset[b]), std::max(subset[a], subset[b])});
      }
    e0 = e1;
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

}  // namespace

LayerSeparationResult separateLayers(const SeamedSurface& surface, const std::vector<Vec3d>& normals,
                                     const std::vector<FabricNodeSupport>& nodes,
                                     const std::vector<FabricMesh>& fabric, const std::vector<int>& nodeOffset,
                                     std::vector<Vec3d>& positions, const LayerSeparationOptions& options) {
  LayerSeparationResult r;
  TRUESEAMS_ASSERT(normals.size() == surface.points.size(), "one normal per surface vertex");
  TRUESEAMS_ASSERT(nodes.size() == positions.size(), "one support per lifted node");
  TRUESEAMS_ASSERT(!options.blendRings.empty(), "at least one blend width");
  // Surface triangles where a corner's field leans far from the face, and the ones around
  // them (a crossing pair may have one triangle supported just beside).
  const double cosLeaning = std::cos(options.leaning);
  std::vector<char> leaningVertex(surface.points.size(), 0);
  for (const auto& t : surface.triangles) {
    Vec3d f = OpenMesh::cross(surface.points[t[1]] - surface.points[t[0]], surface.points[t[2]] - surface.points[t[0]]);
    const double l = f.norm();
    if (!(l > 0)) continue;
    f /= l;
    if ((normals[t[0]] | f) < cosLeaning || (normals[t[1]] | f) < cosLeaning || (normals[t[2]] | f) < cosLeaning)
      for (int k = 0; k < 3; ++k) leaningVertex[t[k]] = 1;
  }
  std::vector<char> look(surface.triangles.size(), 0);
  bool any = false;
  for (size_t i = 0; i < surface.triangles.size(); ++i) {
    const auto& t = surface.triangles[i];
    look[i] = leaningVertex[t[0]] || leaningVertex[t[1]] || leaningVertex[t[2]];
    any = any || look[i];
  }
  if (!any) return r;
  auto looked = [&](int node) {
    const FabricNodeSupport& s = nodes[node];
    return s.piece >= 0 && s.piece < int(surface.pieceTriangle.size()) && look[surface.triangleOf(s.piece, s.face)];
  };
  std::vector<Tri> tris;
  for (size_t m = 0; m < fabric.size(); ++m)
    for (const auto& t : fabric[m].triangles) {
      const Tri g{{nodeOffset[m] + t[0], nodeOffset[m] + t[1], nodeOffset[m] + t[2]}};
      if (looked(g[0]) || looked(g[1]) || looked(g[2])) tris.push_back(g);
    }
  std::vector<int> all(tris.size());
  for (size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(i);
  std::vector<Pair> found = crossings(tris, all, positions);
  r.tested = static_cast<int>(tris.size());
  r.found = r.left = static_cast<int>(found.size());
  if (found.empty()) return r;

  // A re-lifted node stays within |h| of its surface point, so within 2|h| of where the
  // field put it, and moves only within the widest blend of a crossing. The fabric
  // triangles it may run into there join the tested ones.
  double hMax = 0;
  std::vector<double> edges;
  edges.reserve(3 * tris.size());
  for (const auto& t : tris)
    for (int k = 0; k < 3; ++k) {
      hMax = std::max(hMax, std::abs(nodes[t[k]].h));
      edges.push_back((positions[t[k]] - positions[t[(k + 1) % 3]]).norm());
    }
  // Rings are counted in edges: their median, doubled for the longer ones.
  std::nth_element(edges.begin(), edges.begin() + static_cast<std::ptrdiff_t>(edges.size() / 2), edges.end());
  const double edge = 2 * edges[edges.size() / 2];
  std::vector<double>().swap(edges);
  const int widest = *std::max_element(options.blendRings.begin(), options.blendRings.end());
  const double reach = (widest + 2) * edge + 4 * hMax;
  {
    Cells cells{std::max(reach, 1e-300)};
    std::vector<std::uint64_t> near;
    std::vector<Box> bigNear;  // grown boxes over too many cells, tested directly
    for (const auto& [a, b] : found)
      for (int i : {a, b}) {
        Box box = boxOf(tris[i], positions);
        box.grow(reach);
        if (cells.count(box) > Cells::kMaxCells) bigNear.push_back(box);
        else cells.forEach(box, [&](std::uint64_t k) { near.push_back(k); });
      }
    radixSortStable(near);
    near.erase(std::unique(near.begin(), near.end()), near.end());
    for (size_t m = 0; m < fabric.size(); ++m)
      for (const auto& t : fabric[m].triangles) {
        const Tri g{{nodeOffset[m] + t[0], nodeOffset[m] + t[1], nodeOffset[m] + t[2]}};
        if (looked(g[0]) || looked(g[1]) || looked(g[2])) continue;  // tested already
        const Box gb = boxOf(g, positions);
        bool meets = false;
        for (const Box& b : bigNear) meets = meets || b.meets(gb);
        if (!meets && cells.count(gb) > Cells::kMaxCells) {
          // Too big to look up cell by cell: near if it meets any grown box.
          for (const auto& [a, b] : found)
            for (int i : {a, b}) {
              Box box = boxOf(tris[i], positions);
              box.grow(reach);
              meets = meets || box.meets(gb);
            }
        } else if (!meets) {
          cells.forEach(gb, [&](std::uint64_t k) { meets = meets || std::binary_search(near.begin(), near.end(), k); });
        }
        if (meets) tris.push_back(g);
      }
    r.tested = static_cast<int>(tris.size());
  }

  // The tested triangles in a grid under their boxes grown by 2|h| of their nodes, so that
  // a box query finds every triangle that can meet it wherever re-lifts put its nodes.
  Cells grid{0};
  std::vector<std::pair<std::uint64_t, int>> gridEntries;
  std::vector<int> bigTris;  // over too many grid cells: every query looks at them
  {
    // Boxes made again in each pass rather than kept (48 bytes a triangle), and the
    // entries counted before they are made, so that they are held once, at their size.
    std::vector<double> ext(tris.size());
    for (size_t i = 0; i < tris.size(); ++i) {
      const Box b = boxOf(tris[i], positions);
      ext[i] = (b.hi - b.lo).max();
    }
    grid.size = std::max(cellForExtents(ext), 4 * hMax);
    std::vector<double>().swap(ext);
    auto grownBox = [&](size_t i) {
      Box b = boxOf(tris[i], positions);
      double hi = 0;
      for (int k = 0; k < 3; ++k) hi = std::max(hi, std::abs(nodes[tris[i][k]].h));
      b.grow(2 * hi);
      return b;
    };
    size_t count = 0;
    for (size_t i = 0; i < tris.size(); ++i) {
      const double n = grid.count(grownBox(i));
      if (!(n > Cells::kMaxCells)) count += static_cast<size_t>(n);
    }
    gridEntries.reserve(count);
    for (size_t i = 0; i < tris.size(); ++i) {
      const Box b = grownBox(i);
      if (grid.count(b) > Cells::kMaxCells) bigTris.push_back(static_cast<int>(i));
      else grid.forEach(b, [&](std::uint64_t k) { gridEntries.push_back({k, static_cast<int>(i)}); });
    }
    // Made in increasing triangle: sorted stably by key, the order std::sort gives (a
    // tenth of the 5 mm sweatshirt's layer separation, ~4·10^6 entries).
    radixSortStable(gridEntries);
  }
  // The tested triangles that meet `box` (at `at`), in increasing order; any thread.
  auto trianglesMeeting = [&](const Box& box, const PositionView& at) {
    // Each thread marks what it has seen with a number of its own, never used twice.
    thread_local std::vector<std::uint64_t> seen;
    thread_local std::uint64_t mark = 0;
    if (seen.size() < tris.size()) seen.resize(tris.size(), 0);
    ++mark;
    std::vector<int> out;
    if (grid.count(box) > double(tris.size())) {  // a query over more cells than triangles: scan them
      for (size_t i = 0; i < tris.size(); ++i)
        if (boxOf(tris[i], at).meets(box)) out.push_back(static_cast<int>(i));
      return out;
    }
    for (int i : bigTris)
      if (boxOf(tris[i], at).meets(box)) seen[i] = mark, out.push_back(i);
    grid.forEach(box, [&](std::uint64_t key) {
      for (auto it = std::lower_bound(gridEntries.begin(), gridEntries.end(), std::make_pair(key, -1));
           it != gridEntries.end() && it->first == key; ++it)
        if (seen[it->second] != mark) {
          seen[it->second] = mark;
          if (boxOf(tris[it->second], at).meets(box)) out.push_back(it->second);
        }
    });
    std::sort(out.begin(), out.end());
    return out;
  };

  // The field's direction at a node (Eq. 8's N, normalised), and its support face's normal.
  auto fieldAt = [&](int node) { return fieldDirection(surface, normals, nodes[node]); };
  auto faceAt = [&](int node) {
    const FabricNodeSupport& s = nodes[node];
    const auto& t = surface.triangles[surface.triangleOf(s.piece, s.face)];
    const Vec3d f = OpenMesh::cross(surface.points[t[1]] - surface.points[t[0]], surface.points[t[2]] - surface.points[t[0]]);
    const double l = f.norm();
    return l > 0 ? Vec3d(f / l) : Vec3d(0, 0, 0);
  };
  // Eq. 8 with direction d for N, h scaled by `squeeze`.
  auto liftAlong = [&](int node, const Vec3d& d, double squeeze) {
    return Vec3d(supportPoint(surface, nodes[node]) + squeeze * nodes[node].h * d);
  };

  // The tested nodes, numbered locally, and their neighbours in the fabric.
  std::vector<int> local(positions.size(), -1);
  std::vector<int> ids;
  for (const auto& t : tris)
    for (int k = 0; k < 3; ++k)
      if (local[t[k]] < 0) local[t[k]] = static_cast<int>(ids.size()), ids.push_back(t[k]);
  const Adjacency adj = adjacencyOf(tris, local, ids.size());
  std::vector<int> ringOf(ids.size(), -1);

  std::vector<Vec3d> lifted;  // where the field put the nodes moved so far, by movedIndex
  std::vector<int> movedIndex(positions.size(), -1), movedNodes;
  std::vector<LayerBlend> blends;  // in the order kept: a node's last one stands
  for (int round = 0; round < options.rounds && !found.empty(); ++round) {
    std::vector<std::pair<int, Vec3d>> undo;  // the round's moves, to take back
    std::vector<LayerBlend> roundBlends;
    std::vector<Box> changed;
    // Places: the crossing triangles' nodes, joined when within two rings of each other.
    std::vector<int> core;
    for (const auto& [a, b] : found)
      for (int k = 0; k < 3; ++k) core.push_back(local[tris[a][k]]), core.push_back(local[tris[b][k]]);
    std::sort(core.begin(), core.end());
    core.erase(std::unique(core.begin(), core.end()), core.end());
    std::vector<char> isCore(ids.size(), 0), placed(ids.size(), 0);
    for (int v : core) isCore[v] = 1;
    for (int seed : core) {
      if (placed[seed]) continue;
      std::vector<int> place{seed};
      placed[seed] = 1;
      for (size_t i = 0; i < place.size(); ++i) {
        const std::vector<int> around = ringsAround(adj, {place[i]}, 2, ringOf);
        for (int w : around) {
          if (isCore[w] && !placed[w]) placed[w] = 1, place.push_back(w);
          ringOf[w] = -1;
        }
      }
      std::sort(place.begin(), place.end());
      // One direction over the place, blended back into the field over the rings around
      // it: along one direction the layers shear, they cannot fold onto each other where
      // the surface under them is flat. The directions tried, for each blend width from
      // the narrowest: the field's mean and the faces' mean normal over the place, then the
      // same over the whole blend (a wider turn's middle), then those two again with the
      // stack squeezed to options.squeeze of its height over the place (the inside of a
      // turn sharper than the stack is thick, the 5 mm shirts' shoulder points, has room
      // for no direction). The first trial that leaves the place fewest crossings is kept,
      // if fewer than it had.
      // A trial: the moves of one blend and direction, and the place's crossings after
      // them. Trials run a batch at a time on the threads allowed, and are taken in order,
      // as one thread would: the same choice on any number of threads. The crossings
      // before a trial's moves are counted only where they decide, as long as no trial of
      // the place has been kept (on the 5 mm sweatshirt 70 of 211 trials; they were a third
      // of its layer separation).
      struct Trial {
        int rings = 0;
        bool face = false;     // the faces' mean normal, not the field's mean
        bool wide = false;     // the mean over the whole blend, not the place
        double squeeze = 1.0;  // height kept over the place
        std::vector<std::pair<int, Vec3d>> moves;  // sorted by node
        std::vector<LayerBlend> blend;             // every node reached, h 0 ones too
        size_t after = 0;
        Box box;
      };
      auto evaluate = [&](Trial& t) {
        // Rings in a buffer of this thread's, cleared where it was written.
        thread_local std::vector<int> ring;
        if (ring.size() < ids.size()) ring.assign(ids.size(), -1);
        struct Clear {
          std::vector<int>& ring;
          std::vector<int> reached;
          ~Clear() {
            for (int v : reached) ring[v] = -1;
          }
        } clear{ring, ringsAround(adj, place, t.rings + 1, ring)};
        const std::vector<int>& reached = clear.reached;
        Vec3d dir(0, 0, 0);
        for (int v : reached)
          if (ring[v] <= 1 || t.wide) dir += t.face ? faceAt(ids[v]) : fieldAt(ids[v]);
        if (!(dir.norm() > 1e-12)) return;
        dir /= dir.norm();
        for (int v : reached) {
          const int node = ids[v];
          const double w = ring[v] <= 1 ? 1.0 : 1.0 - double(ring[v] - 1) / double(t.rings + 1);
          const double squeeze = 1 - w * (1 - t.squeeze);
          t.blend.push_back({node, w, dir, squeeze});
          if (nodes[node].h == 0) continue;
          const Vec3d d = (1 - w) * fieldAt(node) + w * dir;
          if (d.norm() > 1e-12) t.moves.push_back({node, liftAlong(node, d / d.norm(), squeeze)});
        }
        if (t.moves.empty()) return;
        std::sort(t.moves.begin(), t.moves.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
        for (const auto& [node, p] : t.moves) t.box.add(p), t.box.add(positions[node]);
        const PositionView then(positions, &t.moves);
        t.after = crossings(tris, trianglesMeeting(t.box, then), then).size();
      };
      std::vector<Trial> trials;
      for (int rings : options.blendRings)
        for (const auto& [wide, squeeze] : {std::pair<bool, double>{false, 1.0}, {true, 1.0}, {true, options.squeeze}})
          for (bool face : {false, true}) {
            Trial t;
            t.rings = rings;
            t.face = face;
            t.wide = wide;
            t.squeeze = squeeze;
            trials.push_back(std::move(t));
          }
      const size_t batch = static_cast<size_t>(std::max(
          1, options.threads > 0 ? options.threads : static_cast<int>(std::thread::hardware_concurrency())));
      size_t best = 0;
      std::vector<std::pair<int, Vec3d>> bestMoves;
      std::vector<LayerBlend> bestBlend;
      Box bestBox;
      for (size_t k = 0; k < trials.size() && !(best == 0 && !bestMoves.empty()); k += batch) {
        const size_t n = std::min(batch, trials.size() - k);
        parallelFor(n, options.threads, [&](size_t i) { evaluate(trials[k + i]); });
        for (size_t i = 0; i < n && !(best == 0 && !bestMoves.empty()); ++i) {
          Trial& t = trials[k + i];
          if (t.moves.empty()) continue;
          const PositionView now(positions);
          const size_t bar = bestMoves.empty() ? crossings(tris, trianglesMeeting(t.box, now), now).size() : best;
          if (t.after < bar)
            best = t.after, bestMoves = std::move(t.moves), bestBlend = std::move(t.blend), bestBox = t.box;
        }
      }
      if (bestMoves.empty()) continue;
      for (auto& [node, p] : bestMoves) {
        undo.push_back({node, positions[node]});
        std::swap(positions[node], p);
      }
      changed.push_back(bestBox);
      roundBlends.insert(roundBlends.end(), bestBlend.begin(), bestBlend.end());
    }
    if (changed.empty()) break;
    // The crossings now: the ones away from every changed place as they were, and those
    // at the changed places counted again.
    std::vector<Pair> now;
    for (const auto& pr : found) {
      bool away = true;
      for (const Box& c : changed)
        away = away && !boxOf(tris[pr.first], positions).meets(c) && !boxOf(tris[pr.second], positions).meets(c);
      if (away) now.push_back(pr);
    }
    for (const Box& c : changed) {
      const std::vector<Pair> here = crossings(tris, trianglesMeeting(c, positions), positions);
      now.insert(now.end(), here.begin(), here.end());
    }
    std::sort(now.begin(), now.end());
    now.erase(std::unique(now.begin(), now.end()), now.end());
    if (now.size() >= found.size()) {  // no better as a whole (places that overlap): undone
      for (auto it = undo.rbegin(); it != undo.rend(); ++it) positions[it->first] = it->second;
      break;
    }
    for (const auto& [node, before] : undo)  // the first of a node's moves has where the field put it
      if (movedIndex[node] < 0) {
        movedIndex[node] = static_cast<int>(movedNodes.size());
        movedNodes.push_back(node);
        lifted.push_back(before);
      }
    blends.insert(blends.end(), roundBlends.begin(), roundBlends.end());
    found = std::move(now);
    ++r.rounds;
    r.left = static_cast<int>(found.size());
  }
  for (size_t i = 0; i < movedNodes.size(); ++i) {
    const Vec3d d = positions[movedNodes[i]] - lifted[i];
    if (d.sqrnorm() == 0) continue;
    r.moved.push_back({movedNodes[i], d});
    r.largestMove = std::max(r.largestMove, d.norm());
  }
  std::sort(r.moved.begin(), r.moved.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::stable_sort(blends.begin(), blends.end(), [](const LayerBlend& a, const LayerBlend& b) { return a.node < b.node; });
  for (size_t i = 0; i < blends.size(); ++i)
    if (i + 1 == blends.size() || blends[i + 1].node != blends[i].node) r.blends.push_back(blends[i]);
  return r;
}

}  // namespace lift
}  // namespace trueseams
