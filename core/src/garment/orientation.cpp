#include "trueseams/garment/orientation.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <unordered_map>

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>

#include "trueseams/util/error.h"

namespace trueseams {
namespace {

using K = CGAL::Simple_cartesian<double>;
using Triangle = K::Triangle_3;
using TriangleList = std::vector<Triangle>;
using Primitive = CGAL::AABB_triangle_primitive<K, TriangleList::const_iterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>>;

K::Point_3 toCgal(const Vec3d& p) { return K::Point_3(p[0], p[1], p[2]); }

// Union-find that also keeps each element's parity relative to its root: the colour
// difference (flipped or not) between two pieces sewn together.
struct ParityUnionFind {
  std::vector<int> parent, parity;
  explicit ParityUnionFind(int n) : parent(n), parity(n, 0) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int x) {
    int p = 0, r = x;
    while (parent[r] != r) { p ^= parity[r]; r = parent[r]; }
    // Path compression with parities folded in.
    int acc = p;
    while (parent[x] != x) {
      const int next = parent[x], px = parity[x];
      parent[x] = r;
      parity[x] = acc;
      acc ^= px;
      x = next;
    }
    return r;
  }
  int parityOf(int x) { find(x); return parent[x] == x ? 0 : parity[x]; }
  // Records colour(a) ^ colour(b) == rel; false when a and b were already joined.
  bool unite(int a, int b, int rel) {
    const int ra = find(a), rb = find(b);
    if (ra == rb) return false;
    const int pa = parityOf(a), pb = parityOf(b);
    parent[rb] = ra;
    parity[rb] = pa ^ pb ^ rel;
    return true;
  }
};

struct SewnSide {
  int piece;
  bool forward;  // the face side runs from the smaller world id to the larger
};

Vec3d faceNormal(const TriMesh& m, FaceHandle f, Vec3d* centre) {
  auto it = m.cfv_iter(f);
  const Vec3d a = m.point(*it++), b = m.point(*it++), c = m.point(*it);
  if (centre) *centre = (a + b + c) / 3.0;
  return OpenMesh::cross(b - a, c - a);
}

}  // namespace

void mirrorPattern(Piece& piece) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (auto v : piece.mesh.vertices()) {
    lo = std::min(lo, piece.pattern(v)[0]);
    hi = std::max(hi, piece.pattern(v)[0]);
  }
  for (auto v : piece.mesh.vertices()) piece.pattern(v)[0] = lo + hi - piece.pattern(v)[0];
  piece.patternMirrored = !piece.patternMirrored;
}

void reverseFaces(Piece& piece) {
  Piece out;
  out.name = piece.name;
  out.fabric = piece.fabric;
  out.patternMirrored = piece.patternMirrored;
  out.mesh.reserve(piece.mesh.n_vertices(), piece.mesh.n_edges(), piece.mesh.n_faces());
  for (auto v : piece.mesh.vertices()) {
    const VertexHandle nv = out.addVertex(piece.mesh.point(v), piece.pattern(v));
    out.setWorldId(nv, piece.worldId(v));
    out.setSourceIndex(nv, piece.sourceIndex(v));
  }
  for (auto f : piece.mesh.faces()) {
    std::vector<VertexHandle> vs;
    for (auto v : piece.mesh.fv_range(f)) vs.push_back(VertexHandle(v.idx()));
    std::reverse(vs.begin(), vs.end());
    TRUESEAMS_ASSERT(out.mesh.add_face(vs).is_valid(), "reversing a manifold piece gave a non-manifold face");
  }
  piece = std::move(out);
}

OrientationResult orientPieces(Garment& g, const OrientationOptions& opt, const std::string& source) {
  TRUESEAMS_ASSERT(opt.raySamples >= 1 && opt.decisiveVote > 0 && opt.decisiveVote <= 1, "orientation options out of range");
  const int np = static_cast<int>(g.pieces.size());
  OrientationResult res;
  res.flipped.assign(np, 0);
  res.outwardDecided.assign(np, 0);

  // Sewn boundary edges, by world edge, with the direction each face side runs.
  std::unordered_map<uint64_t, std::vector<SewnSide>> sewn;
  for (int p = 0; p < np; ++p) {
    const Piece& pc = g.pieces[p];
    for (auto h : pc.mesh.halfedges()) {
      if (!pc.mesh.is_boundary(h)) continue;
      const auto fh = pc.mesh.opposite_halfedge_handle(h);  // the face's side of the edge
      const int a = pc.worldId(pc.mesh.from_vertex_handle(fh)), b = pc.worldId(pc.mesh.to_vertex_handle(fh));
      TRUESEAMS_ASSERT(a >= 0 && b >= 0, "orientPieces needs world ids on every vertex");
      if (a == b) continue;
      const uint64_t key = (static_cast<uint64_t>(std::min(a, b)) << 32) | static_cast<uint32_t>(std::max(a, b));
      sewn[key].push_back({p, a < b});
    }
  }
  // Piece pairs weighted by how many of their sewn edges agree (run opposite) minus disagree.
  std::unordered_map<uint64_t, int> pairWeight;
  for (const auto& [key, sides] : sewn) {
    if (sides.size() != 2 || sides[0].piece == sides[1].piece) continue;
    const int p = std::min(sides[0].piece, sides[1].piece), q = std::max(sides[0].piece, sides[1].piece);
    pairWeight[(static_cast<uint64_t>(p) << 32) | static_cast<uint32_t>(q)] += sides[0].forward != sides[1].forward ? 1 : -1;
  }
  struct PairEdge { int p, q, w; };
  std::vector<PairEdge> pairs;
  for (const auto& [key, w] : pairWeight) pairs.push_back({static_cast<int>(key >> 32), static_cast<int>(key & 0xffffffffu), w});
  // Strongest evidence first (a maximum spanning forest), ties in a fixed order.
  std::sort(pairs.begin(), pairs.end(), [](const PairEdge& x, const PairEdge& y) {
    if (std::abs(x.w) != std::abs(y.w)) return std::abs(x.w) > std::abs(y.w);
    return x.p < y.p || (x.p == y.p && x.q < y.q);
  });
  ParityUnionFind uf(np);
  for (const PairEdge& e : pairs) uf.unite(e.p, e.q, e.w < 0 ? 1 : 0);
  std::vector<int> colour(np);
  for (int p = 0; p < np; ++p) colour[p] = uf.parityOf(p);

  std::vector<std::vector<int>> groups;
  {
    std::unordered_map<int, int> groupOf;
    for (int p = 0; p < np; ++p) {
      auto it = groupOf.emplace(uf.find(p), static_cast<int>(groups.size())).first;
      if (it->second == static_cast<int>(groups.size())) groups.emplace_back();
      groups[it->second].push_back(p);
    }
  }
  res.groups = static_cast<int>(groups.size());

  for (const auto& members : groups) {
    // Outward vote: a face whose normal ray escapes after an even number of crossings while
    // the opposite ray crosses an odd number points outward (and vice versa).
    TriangleList tris;
    std::vector<std::pair<int, FaceHandle>> faces;
    Vec3d lo(1e300, 1e300, 1e300), hi(-1e300, -1e300, -1e300);
    for (int p : members) {
      const TriMesh& m = g.pieces[p].mesh;
      for (auto f : m.faces()) {
        auto it = m.cfv_iter(f);
        const Vec3d a = m.point(*it++), b = m.point(*it++), c = m.point(*it);
        const Triangle t(toCgal(a), toCgal(b), toCgal(c));
        if (t.is_degenerate()) continue;  // CGAL's ray queries require proper triangles
        tris.push_back(t);
        faces.emplace_back(p, f);
      }
      for (auto v : m.vertices()) { lo.minimize(m.point(v)); hi.maximize(m.point(v)); }
    }
    double vote = 0, sampled = 0;
    const double diag = (hi - lo).norm();
    if (!faces.empty() && diag > 0 && std::isfinite(diag)) {
      const Tree tree(tris.begin(), tris.end());
      const size_t k = std::min<size_t>(faces.size(), static_cast<size_t>(opt.raySamples));
      const double eps = 1e-6 * diag;
      for (size_t i = 0; i < k; ++i) {
        const auto& [p, f] = faces[static_cast<size_t>((i + 0.5) * faces.size() / k)];
        Vec3d c;
        Vec3d n = faceNormal(g.pieces[p].mesh, f, &c);
        const double area2 = n.norm();
        if (!(area2 > 0)) continue;
        n /= area2;
        if (colour[p]) n = -n;
        auto hits = [&](const Vec3d& dir) {
          const Vec3d o = c + dir * eps;
          return tree.number_of_intersected_primitives(K::Ray_3(toCgal(o), K::Vector_3(dir[0], dir[1], dir[2])));
        };
        const bool outOdd = hits(n) % 2 == 1, inOdd = hits(-n) % 2 == 1;
        if (!outOdd && inOdd) vote += area2;
        else if (outOdd && !inOdd) vote -= area2;
        sampled += area2;
      }
    }
    bool invert;
    const bool decided = sampled > 0 && std::abs(vote) >= opt.decisiveVote * sampled;
    if (decided) {
      invert = vote < 0;
    } else {
      ++res.undecided;
      // Undecided: mirror the smaller pattern area (a whole file wound clockwise comes back
      // as it was drawn, faces reversed); on a tie keep the first piece as it is.
      double keepArea = 0, invertArea = 0;
      for (int p : members) {
        const double a = std::abs(g.pieces[p].patternArea());
        (g.pieces[p].patternMirrored != (colour[p] == 1) ? keepArea : invertArea) += a;
      }
      invert = invertArea < keepArea || (invertArea == keepArea && colour[members.front()] == 1);
    }
    for (int p : members) {
      if (invert) colour[p] ^= 1;
      res.flipped[p] = static_cast<char>(colour[p]);
      res.outwardDecided[p] = decided;
    }
  }

  for (int p = 0; p < np; ++p)
    if (res.flipped[p]) {
      reverseFaces(g.pieces[p]);
      mirrorPattern(g.pieces[p]);
    }
  for (const auto& [key, sides] : sewn) {
    if (sides.size() != 2) continue;
    // Flipping a piece turns its side round; on a self seam both sides turn.
    const bool a = sides[0].forward != (colour[sides[0].piece] == 1);
    const bool b = sides[1].forward != (colour[sides[1].piece] == 1);
    if (a == b) ++res.conflicts;
  }
  if (res.conflicts > 0) {
    const std::string w = (source.empty() ? "" : source + ": ") + std::to_string(res.conflicts) +
                          " sewn boundary edge(s) run the same way on both sides whichever way the pieces face "
                          "(a non-orientable sewing?); their seams may come out in fragments";
    res.warnings.push_back(w);
    g.warnings.push_back(w);
  }
  return res;
}

}  // namespace trueseams
