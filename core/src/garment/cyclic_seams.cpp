#include "trueseams/garment/cyclic_seams.h"

#include <algorithm>
#include <limits>
#include <map>
#include <optional>
#include <set>

namespace trueseams {

namespace {

struct Oriented {
  int seam = -1;
  bool swapped = false;
};

class ChainFinder {
 public:
  ChainFinder(const Garment& g, const std::vector<int>& candidates, double tol)
      : g_(g), candidates_(candidates), tol_(tol) {}

  std::vector<CyclicSeam> run() {
    std::vector<CyclicSeam> out;
    std::set<int> used;
    for (int s0 : candidates_) {
      if (used.count(s0)) continue;
      // The shortest closed chain through s0: breadth first over (seam, orientation), so a
      // corner where the chain could also turn off along a joining seam (a box's corner
      // seam running up from its base) does not hide the loop.
      std::map<std::pair<int, bool>, std::pair<int, bool>> parent;
      std::vector<Oriented> frontier{{s0, false}};
      parent[{s0, false}] = {-1, false};
      std::optional<Oriented> last;
      while (!frontier.empty() && !last) {
        std::vector<Oriented> next;
        for (const Oriented& o : frontier) {
          for (const Oriented& t : successors(o)) {
            if (used.count(t.seam)) continue;
            if (t.seam == s0) {
              if (!t.swapped && o.seam != s0) last = o;
              if (last) break;
              continue;
            }
            if (parent.count({t.seam, false}) || parent.count({t.seam, true})) continue;
            parent[{t.seam, t.swapped}] = {o.seam, o.swapped};
            next.push_back(t);
          }
          if (last) break;
        }
        frontier = std::move(next);
      }
      if (!last) continue;
      std::vector<Oriented> chain;
      for (std::pair<int, bool> at{last->seam, last->swapped}; at.first >= 0; at = parent[at])
        chain.push_back({at.first, at.second});
      std::reverse(chain.begin(), chain.end());
      CyclicSeam c;
      for (const Oriented& o : chain) {
        used.insert(o.seam);
        c.seams.push_back(o.seam);
        c.swapped.push_back(o.swapped);
        c.sides[0].push_back(sideA(o));
      }
      for (auto it = chain.rbegin(); it != chain.rend(); ++it) c.sides[1].push_back(sideB(*it));
      out.push_back(std::move(c));
    }
    return out;
  }

 private:
  const Garment& g_;
  const std::vector<int>& candidates_;
  double tol_;

  const BoundaryRange& sideA(const Oriented& o) const { return o.swapped ? g_.seams[o.seam].b : g_.seams[o.seam].a; }
  const BoundaryRange& sideB(const Oriented& o) const { return o.swapped ? g_.seams[o.seam].a : g_.seams[o.seam].b; }

  int endVertex(const BoundaryRange& r, bool last) const {
    const auto vs = rangeVertices(g_.pieces[r.piece], r);
    return last ? vs.back() : vs.front();
  }
  Vec3d endPoint(const BoundaryRange& r, bool last) const {
    return g_.pieces[r.piece].mesh.point(VertexHandle(endVertex(r, last)));
  }

  /// `before` ends where `after` starts: are their pieces one piece of cloth there?
  bool joined(const BoundaryRange& before, const BoundaryRange& after, int s, int t) const {
    if (before.piece == after.piece && before.loop == after.loop && endVertex(before, true) == endVertex(after, false))
      return true;
    if (before.piece == after.piece) return false;
    const Vec3d j = endPoint(before, true);
    for (int u = 0; u < static_cast<int>(g_.seams.size()); ++u) {
      if (u == s || u == t) continue;
      const DetectedSeam& d = g_.seams[u];
      const bool pair = (d.a.piece == before.piece && d.b.piece == after.piece) ||
                        (d.b.piece == before.piece && d.a.piece == after.piece);
      if (!pair) continue;
      for (const BoundaryRange* r : {&d.a, &d.b})
        for (bool last : {false, true})
          if ((endPoint(*r, last) - j).norm() <= tol_) return true;
    }
    return false;
  }

  std::vector<Oriented> successors(const Oriented& s) const {
    std::vector<Oriented> out;
    const BoundaryRange& a = sideA(s);
    const BoundaryRange& b = sideB(s);
    const Vec3d j = endPoint(a, true);
    for (int t : candidates_) {
      if (t == s.seam) continue;
      for (bool swapped : {false, true}) {
        const Oriented o{t, swapped};
        const BoundaryRange& ta = sideA(o);
        const BoundaryRange& tb = sideB(o);
        if ((endPoint(ta, false) - j).norm() > tol_ || (endPoint(tb, true) - j).norm() > tol_) continue;
        if (joined(a, ta, s.seam, t) && joined(tb, b, s.seam, t)) out.push_back(o);
      }
    }
    return out;
  }
};

}  // namespace

std::vector<CyclicSeam> findCyclicSeams(const Garment& garment, const std::vector<int>& candidates,
                                        const CyclicSeamOptions& options) {
  double tol = options.tolerance;
  if (tol <= 0) {
    Vec3d lo(std::numeric_limits<double>::infinity()), hi(-std::numeric_limits<double>::infinity());
    for (const auto& p : garment.pieces)
      for (auto v : p.mesh.vertices()) {
        lo.minimize(p.mesh.point(v));
        hi.maximize(p.mesh.point(v));
      }
    tol = hi[0] >= lo[0] ? 1e-4 * (hi - lo).norm() : 1e-6;
  }
  return ChainFinder(garment, candidates, tol).run();
}

}  // namespace trueseams
