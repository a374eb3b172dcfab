#include "trueseams/garment/seam_detection.h"

#include <algorithm>
#include <map>
#include <utility>

#include "trueseams/util/error.h"

namespace trueseams {
namespace {

struct EdgeRef {
  int piece, loop, pos;  // boundary edge from loop[pos] to loop[pos+1]
};

using WorldEdge = std::pair<int, int>;  // (smaller id, larger id)

WorldEdge worldEdge(int a, int b) { return a < b ? WorldEdge{a, b} : WorldEdge{b, a}; }

}  // namespace

void detectSeams(Garment& garment) {
  garment.seams.clear();
  for (auto& p : garment.pieces) computeBoundaryLoops(p);

  // Every boundary edge, keyed by its world edge.
  std::map<WorldEdge, std::vector<EdgeRef>> byWorld;
  for (int pi = 0; pi < static_cast<int>(garment.pieces.size()); ++pi) {
    const Piece& p = garment.pieces[pi];
    for (int li = 0; li < static_cast<int>(p.boundary.size()); ++li) {
      const auto& vs = p.boundary[li].vertices;
      const int n = static_cast<int>(vs.size());
      for (int k = 0; k < n; ++k) {
        const int a = p.worldId(VertexHandle(vs[k])), b = p.worldId(VertexHandle(vs[(k + 1) % n]));
        TRUESEAMS_ASSERT(a >= 0 && b >= 0, "detectSeams needs world ids on every vertex");
        if (a == b) continue;  // a collapsed edge sews nothing
        byWorld[worldEdge(a, b)].push_back({pi, li, k});
      }
    }
  }

  // partner[piece][loop][pos] = the boundary edge sewn to it, if exactly one.
  std::vector<std::vector<std::vector<EdgeRef>>> partner(garment.pieces.size());
  for (size_t pi = 0; pi < garment.pieces.size(); ++pi) {
    partner[pi].resize(garment.pieces[pi].boundary.size());
    for (size_t li = 0; li < partner[pi].size(); ++li)
      partner[pi][li].assign(garment.pieces[pi].boundary[li].vertices.size(), EdgeRef{-1, -1, -1});
  }
  int overShared = 0;
  for (auto& [we, refs] : byWorld) {
    if (refs.size() == 2) {
      partner[refs[0].piece][refs[0].loop][refs[0].pos] = refs[1];
      partner[refs[1].piece][refs[1].loop][refs[1].pos] = refs[0];
    } else if (refs.size() > 2) {
      ++overShared;
    }
  }
  if (overShared > 0)
    garment.warnings.push_back(std::to_string(overShared) +
                               " world edge(s) shared by more than two boundary edges; left unsewn");

  // Walk each loop; a run continues while the partner of the next edge is the edge just
  // before the current partner on the partner's loop (the two sides run opposite ways).
  auto loopSize = [&](int pi, int li) { return static_cast<int>(garment.pieces[pi].boundary[li].vertices.size()); };
  std::vector<std::vector<std::vector<char>>> used(partner.size());
  for (size_t pi = 0; pi < partner.size(); ++pi) {
    used[pi].resize(partner[pi].size());
    for (size_t li = 0; li < partner[pi].size(); ++li) used[pi][li].assign(partner[pi][li].size(), 0);
  }
  auto continues = [&](const EdgeRef& e, const EdgeRef& next) {
    const EdgeRef& pe = partner[e.piece][e.loop][e.pos];
    const EdgeRef& pn = partner[next.piece][next.loop][next.pos];
    if (pe.piece < 0 || pn.piece < 0) return false;
    // At a dart's tip the next edge is the current one's partner: the run turns back on
    // itself, and must end there so that its two legs become the seam's two sides.
    if (pe.piece == next.piece && pe.loop == next.loop && pe.pos == next.pos) return false;
    if (pe.piece != pn.piece || pe.loop != pn.loop) return false;
    const int n = loopSize(pe.piece, pe.loop);
    return pn.pos == (pe.pos - 1 + n) % n;
  };

  for (int pi = 0; pi < static_cast<int>(partner.size()); ++pi) {
    for (int li = 0; li < static_cast<int>(partner[pi].size()); ++li) {
      const int n = loopSize(pi, li);
      // Start each run at an edge whose predecessor does not continue into it, so runs are
      // maximal; a loop sewn all round (a cyclic seam) has no such edge.
      for (int k = 0; k < n; ++k) {
        if (used[pi][li][k] || partner[pi][li][k].piece < 0) continue;
        EdgeRef e{pi, li, k};
        const EdgeRef prev{pi, li, (k - 1 + n) % n};
        const bool cyclicCandidate = continues(prev, e);
        if (cyclicCandidate) {
          // Only start inside a loop run if the whole loop is one run.
          bool whole = true;
          for (int s = 0; s < n && whole; ++s) whole = continues(EdgeRef{pi, li, s}, EdgeRef{pi, li, (s + 1) % n});
          if (!whole) continue;
        }
        int count = 1;
        while (count < n && continues(EdgeRef{pi, li, (k + count - 1) % n}, EdgeRef{pi, li, (k + count) % n})) ++count;
        const EdgeRef last = partner[pi][li][(k + count - 1) % n];
        // The partner run ends at the partner of our first edge and starts at that of our last.
        const EdgeRef& pFirst = partner[pi][li][k];
        bool alreadyFound = used[pFirst.piece][pFirst.loop][pFirst.pos];
        for (int s = 0; s < count; ++s) used[pi][li][(k + s) % n] = 1;
        if (alreadyFound) continue;  // this run is the b side of a seam already recorded
        DetectedSeam seam;
        seam.a = BoundaryRange{pi, li, k, count};
        seam.b = BoundaryRange{last.piece, last.loop, last.pos, count};
        const int m = loopSize(last.piece, last.loop);
        for (int s = 0; s < count; ++s) used[last.piece][last.loop][(last.pos + s) % m] = 1;
        garment.seams.push_back(seam);
      }
    }
  }
}

}  // namespace trueseams
