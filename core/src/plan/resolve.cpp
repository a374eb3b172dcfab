#include "trueseams/plan/resolve.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <set>

#include "trueseams/garment/cyclic_seams.h"

namespace trueseams {
namespace {

std::string pieceList(const Garment& g) {
  std::string s;
  for (const auto& p : g.pieces) s += (s.empty() ? "" : ", ") + p.name;
  return s;
}

double patternDiagonal(const Piece& p) {
  Vec2d lo(std::numeric_limits<double>::max()), hi(-std::numeric_limits<double>::max());
  for (auto v : p.mesh.vertices()) {
    lo.minimize(p.pattern(v));
    hi.maximize(p.pattern(v));
  }
  return p.mesh.n_vertices() ? (hi - lo).norm() : 0.0;
}

class Resolver {
 public:
  Resolver(const Plan& plan, const Garment& g, const PatternStitchRanges* st, const ResolveOptions& o,
           const PatternPanelEdges* edges)
      : plan_(plan), g_(g), stitches_(st), edges_(edges), opt_(o) {}

  [[noreturn]] void fail(const std::string& path, const std::string& what) const {
    throw InputError(plan_.path, path, what);
  }

  int piece(const std::string& name, const std::string& path) const {
    const int i = g_.findPiece(name);
    if (i < 0) fail(path, "no piece \"" + name + "\" in " + g_.source + " (pieces: " + pieceList(g_) + ")");
    return i;
  }

  /// Nearest boundary vertex of `loop` (or of any loop when loop < 0) to p: (loop, pos, dist).
  std::tuple<int, int, double> nearest(const Piece& pc, int loop, const Vec2d& p) const {
    int bl = -1, bp = -1;
    double bd = std::numeric_limits<double>::max();
    for (int li = 0; li < static_cast<int>(pc.boundary.size()); ++li) {
      if (loop >= 0 && li != loop) continue;
      const auto& vs = pc.boundary[li].vertices;
      for (int k = 0; k < static_cast<int>(vs.size()); ++k) {
        const double d = (pc.pattern(vs[k]) - p).norm();
        if (d < bd) { bd = d; bl = li; bp = k; }
      }
    }
    return {bl, bp, bd};
  }

  BoundaryRange chunk(const ChunkRef& c, int sideIndex) const {
    switch (c.kind) {
      case ChunkRef::Kind::Points: {
        const int pi = piece(c.piece, c.jsonPath + "/piece");
        const Piece& pc = g_.pieces[pi];
        if (c.loop >= static_cast<int>(pc.boundary.size()))
          fail(c.jsonPath + "/loop", "piece \"" + pc.name + "\" has " + std::to_string(pc.boundary.size()) + " boundary loop(s)");
        // Without an explicit loop, take the loop that holds both points best.
        int loop = c.loop;
        if (loop < 0) {
          double best = std::numeric_limits<double>::max();
          for (int li = 0; li < static_cast<int>(pc.boundary.size()); ++li) {
            const double d = std::get<2>(nearest(pc, li, c.from)) + std::get<2>(nearest(pc, li, c.to));
            if (d < best) { best = d; loop = li; }
          }
        }
        if (loop < 0) fail(c.jsonPath, "piece \"" + pc.name + "\" has no boundary");
        const double tol = opt_.snapTolerance > 0 ? opt_.snapTolerance : 0.02 * patternDiagonal(pc);
        auto [l0, p0, d0] = nearest(pc, loop, c.from);
        auto [l1, p1, d1] = nearest(pc, loop, c.to);
        if (d0 > tol)
          fail(c.jsonPath + "/from", "point is " + std::to_string(d0) + " mm from the boundary of \"" + pc.name +
                                         "\" (tolerance " + std::to_string(tol) + " mm)");
        if (d1 > tol)
          fail(c.jsonPath + "/to", "point is " + std::to_string(d1) + " mm from the boundary of \"" + pc.name +
                                       "\" (tolerance " + std::to_string(tol) + " mm)");
        const int n = static_cast<int>(pc.boundary[loop].vertices.size());
        int segs = ((p1 - p0) % n + n) % n;
        if (segs == 0) segs = n;  // from == to: the whole closed loop
        (void)l0; (void)l1;
        return BoundaryRange{pi, loop, p0, segs};
      }
      case ChunkRef::Kind::Loop: {
        const int pi = piece(c.piece, c.jsonPath + "/piece");
        const Piece& pc = g_.pieces[pi];
        int loop = c.loop;
        if (loop < 0)
          for (int li = 0; li < static_cast<int>(pc.boundary.size()); ++li)
            if (pc.boundary[li].outer) loop = li;
        if (loop < 0 || loop >= static_cast<int>(pc.boundary.size()))
          fail(c.jsonPath + "/loop", "piece \"" + pc.name + "\" has " + std::to_string(pc.boundary.size()) + " boundary loop(s)");
        return BoundaryRange{pi, loop, 0, static_cast<int>(pc.boundary[loop].vertices.size())};
      }
      case ChunkRef::Kind::Between: {
        const int pa = piece(c.piece, c.jsonPath + "/between/0");
        const int pb = piece(c.other, c.jsonPath + "/between/1");
        std::vector<const DetectedSeam*> found;
        for (const auto& s : g_.seams)
          if ((s.a.piece == pa && s.b.piece == pb) || (s.a.piece == pb && s.b.piece == pa)) found.push_back(&s);
        if (found.empty())
          fail(c.jsonPath + "/between", "pieces \"" + c.piece + "\" and \"" + c.other + "\" share no sewn boundary in " + g_.source);
        if (c.index >= static_cast<int>(found.size()))
          fail(c.jsonPath + "/index", "pieces \"" + c.piece + "\" and \"" + c.other + "\" share " +
                                          std::to_string(found.size()) + " boundary run(s); index " +
                                          std::to_string(c.index) + " is out of range");
        const DetectedSeam& s = *found[c.index];
        if (pa == pb) return sideIndex == 0 ? s.a : s.b;
        return s.a.piece == pa ? s.a : s.b;
      }
      case ChunkRef::Kind::Stitch: {
        if (!stitches_)
          fail(c.jsonPath, "refers to a GarmentCode stitch, but the plan names no /garment/pattern");
        if (c.stitch >= static_cast<int>(stitches_->size()))
          fail(c.jsonPath, "stitch " + std::to_string(c.stitch) + " out of range (the pattern has " +
                               std::to_string(stitches_->size()) + ")");
        const BoundaryRange& r = (*stitches_)[c.stitch][c.side];
        if (r.piece < 0) fail(c.jsonPath, "stitch " + std::to_string(c.stitch) + " side " + std::to_string(c.side) +
                                              " lies on a panel that matched no piece");
        return r;
      }
      case ChunkRef::Kind::PanelEdge: {
        if (!edges_) fail(c.jsonPath, "refers to a GarmentCode panel, but the plan names no /garment/pattern");
        auto it = edges_->find(c.piece);
        if (it == edges_->end()) {
          std::string names;
          for (const auto& [name, e] : *edges_) names += (names.empty() ? "" : ", ") + name;
          fail(c.jsonPath + "/panel", "no matched GarmentCode panel \"" + c.piece + "\" (matched: " + names + ")");
        }
        if (c.edge >= static_cast<int>(it->second.size()))
          fail(c.jsonPath + "/edge", "edge " + std::to_string(c.edge) + " out of range (panel \"" + c.piece + "\" has " +
                                         std::to_string(it->second.size()) + " edges)");
        const BoundaryRange& r = it->second[c.edge];
        if (r.piece < 0) fail(c.jsonPath, "edge " + std::to_string(c.edge) + " of panel \"" + c.piece + "\" was not found on its piece's boundary");
        return r;
      }
    }
    return {};
  }

  void checkSides(const ResolvedOperation& ro) const {
    std::map<BoundaryEdgeKey, std::string> owner;
    for (size_t s = 0; s < ro.sides.size(); ++s)
      for (size_t k = 0; k < ro.sides[s].size(); ++k) {
        const std::string& path = ro.op.sides[s][k].jsonPath;
        for (const auto& e : rangeEdges(g_, ro.sides[s][k])) {
          auto [it, fresh] = owner.emplace(e, path);
          if (!fresh)
            fail(path, "overlaps " + it->second + " on piece \"" + g_.pieces[e.piece].name +
                           "\" (a boundary edge can be sewn once per operation)");
        }
      }
    // World position of a chunk's first or last vertex.
    auto chunkEnd = [&](const BoundaryRange& r, bool first) {
      const auto vs = rangeVertices(g_.pieces[r.piece], r);
      return g_.pieces[r.piece].mesh.point(VertexHandle(first ? vs.front() : vs.back()));
    };
    // A side's chunks follow each other along the seam: each begins in 3D where the one
    // before it ends (across the earlier seam that joined their pieces), or the seamline
    // would jump. Listing a piece's edges in another order is the usual slip.
    for (size_t s = 0; s < ro.sides.size(); ++s)
      for (size_t k = 1; k < ro.sides[s].size(); ++k) {
        const BoundaryRange &a = ro.sides[s][k - 1], &b = ro.sides[s][k];
        const double gap = (chunkEnd(a, false) - chunkEnd(b, true)).norm();
        const double tol = opt_.endGapFraction * std::min(rangeLength3d(g_.pieces[a.piece], a), rangeLength3d(g_.pieces[b.piece], b));
        if (gap > tol)
          fail(ro.op.sides[s][k].jsonPath, "does not begin where " + ro.op.sides[s][k - 1].jsonPath + " ends: " + std::to_string(gap) +
                                               " mm apart in 3D (a side's chunks follow each other along the seam, each with its piece on "
                                               "the left: list them in that order)");
      }
    if (ro.op.kind != OperationKind::Seam) return;
    // Side A runs one way along the seam, side B the other (both keep their piece on the
    // left), so A's start meets B's end in 3D.
    auto endPoint = [&](const std::vector<BoundaryRange>& side, bool first) {
      return chunkEnd(first ? side.front() : side.back(), first);
    };
    double lenA = 0, lenB = 0;
    for (const auto& r : ro.sides[0]) lenA += rangeLength3d(g_.pieces[r.piece], r);
    for (const auto& r : ro.sides[1]) lenB += rangeLength3d(g_.pieces[r.piece], r);
    const double gap = std::max((endPoint(ro.sides[0], true) - endPoint(ro.sides[1], false)).norm(),
                                (endPoint(ro.sides[0], false) - endPoint(ro.sides[1], true)).norm());
    const double tol = opt_.endGapFraction * std::max(lenA, lenB);
    if (gap > tol)
      fail(ro.op.jsonPath, "sides do not meet in 3D: their ends are " + std::to_string(gap) +
                               " mm apart (side A runs with its piece on the left, side B the other way)");
  }

  ResolvedPlan run() {
    ResolvedPlan out;
    std::set<BoundaryEdgeKey> listed;
    std::vector<ResolvedOperation> listedOps;
    for (const auto& op : plan_.operations) {
      ResolvedOperation ro;
      ro.op = op;
      for (size_t s = 0; s < op.sides.size(); ++s) {
        std::vector<BoundaryRange> side;
        for (const auto& c : op.sides[s]) side.push_back(chunk(c, static_cast<int>(s)));
        ro.sides.push_back(std::move(side));
      }
      if (op.kind == OperationKind::PieceFold) ro.foldPiece = piece(op.foldPiece, op.jsonPath + "/piece");
      checkSides(ro);
      // Seams and hems alike take their edges out of the default seam's reach.
      for (const auto& side : ro.sides)
        for (const auto& r : side)
          for (const auto& e : rangeEdges(g_, r)) listed.insert(e);
      listedOps.push_back(std::move(ro));
    }
    std::vector<int> defaulted;
    for (int si = 0; si < static_cast<int>(g_.seams.size()); ++si) {
      const auto& s = g_.seams[si];
      bool covered = false;
      for (const auto& r : {s.a, s.b})
        for (const auto& e : rangeEdges(g_, r)) covered = covered || listed.count(e);
      if (covered) continue;
      if (!plan_.defaultSeam) {
        out.uncoveredSeams.push_back(si);
        continue;
      }
      defaulted.push_back(si);
    }
    // A seamster sews the pieces of an assembly together first, then sews a loop round it
    // in one pass (§6): closed chains of detected seams become cyclic multi-chunk seams,
    // after the single seams that join their pieces.
    std::vector<CyclicSeam> cycles;
    if (opt_.groupCyclicSeams && plan_.defaultSeam) cycles = findCyclicSeams(g_, defaulted);
    std::set<int> inCycle;
    for (const auto& c : cycles) inCycle.insert(c.seams.begin(), c.seams.end());
    for (int si : defaulted) {
      if (inCycle.count(si)) continue;
      const auto& s = g_.seams[si];
      ResolvedOperation ro;
      ro.op = *plan_.defaultSeam;
      ro.op.name = "default seam " + g_.pieces[s.a.piece].name + "/" + g_.pieces[s.b.piece].name;
      ro.sides = {{s.a}, {s.b}};
      ro.detectedSeam = si;
      ro.detectedSeams = {si};
      ro.fromDefault = true;
      out.operations.push_back(std::move(ro));
    }
    for (const auto& c : cycles) {
      ResolvedOperation ro;
      ro.op = *plan_.defaultSeam;
      auto names = [&](const std::vector<BoundaryRange>& side) {
        std::string n;
        for (const auto& r : side) n += (n.empty() ? "" : "+") + g_.pieces[r.piece].name;
        return n;
      };
      ro.op.name = "default cyclic seam " + names(c.sides[0]) + "/" + names(c.sides[1]);
      ro.sides = {c.sides[0], c.sides[1]};
      ro.detectedSeam = c.seams.front();
      ro.detectedSeams = c.seams;
      ro.fromDefault = true;
      out.operations.push_back(std::move(ro));
    }
    for (auto& ro : listedOps) out.operations.push_back(std::move(ro));
    checkSewnOnce(out.operations);
    checkThickness(out.operations);
    return out;
  }

  static std::string describe(const ResolvedOperation& ro) {
    return ro.op.jsonPath + (ro.op.name.empty() ? "" : " (\"" + ro.op.name + "\")");
  }

  /// A boundary edge takes one operation: a second one (a repeated operation, overlapping
  /// seams, a hem on a sewn edge) would fold the same fabric twice.
  void checkSewnOnce(const std::vector<ResolvedOperation>& ops) const {
    std::map<BoundaryEdgeKey, size_t> sewnBy;
    for (size_t i = 0; i < ops.size(); ++i)
      for (const auto& side : ops[i].sides)
        for (const auto& r : side)
          for (const auto& e : rangeEdges(g_, r)) {
            const auto [it, fresh] = sewnBy.emplace(e, i);
            if (fresh || it->second == i) continue;
            fail(ops[i].op.jsonPath, "\"" + ops[i].op.name + "\" sews boundary edge " + std::to_string(e.pos) + " of loop " +
                                         std::to_string(e.loop) + " of piece \"" + g_.pieces[e.piece].name + "\", which " +
                                         describe(ops[it->second]) + " already sews (an edge is sewn by one operation only)");
          }
  }

  /// ISO 4916 class of an operation's seam type (its code's first number), 0 for folds.
  static int isoClass(const Operation& op) {
    return op.seamType.empty() || !std::isdigit(static_cast<unsigned char>(op.seamType[0])) ? 0 : op.seamType[0] - '0';
  }

  /// A fabric must be thin enough for the seams that sew it to turn it: a 180° turn of one
  /// layer of thickness T takes at least half a circle of centreline radius T/2, π T / 2 of
  /// allowance (fabric does not stretch when folded). Superimposed, lapped and bound seams
  /// and edge finishes (classes 1, 2, 3, 6) turn their allowance; flat seams do not.
  void checkThickness(const std::vector<ResolvedOperation>& ops) const {
    std::vector<double> widest(plan_.fabrics.size(), -1);
    std::vector<const ResolvedOperation*> by(plan_.fabrics.size(), nullptr);
    for (const auto& ro : ops) {
      const int c = isoClass(ro.op);
      if (c != 1 && c != 2 && c != 3 && c != 6) continue;
      for (size_t s = 0; s < ro.sides.size(); ++s)
        for (const auto& r : ro.sides[s]) {
          const auto it = plan_.pieceFabric.find(g_.pieces[r.piece].name);
          const size_t f = it == plan_.pieceFabric.end() ? 0 : static_cast<size_t>(it->second);
          const double w = ro.op.allowance[std::min<size_t>(s, 1)];
          if (f < widest.size() && w > 0 && w > widest[f]) {
            widest[f] = w;
            by[f] = &ro;
          }
        }
    }
    for (size_t f = 0; f < widest.size(); ++f) {
      const double need = M_PI * plan_.fabrics[f].thickness / 2;
      if (!by[f] || widest[f] >= need) continue;
      char buf[160];
      std::snprintf(buf, sizeof buf, "%g mm thick: a 180° turn of it takes at least π T / 2 = %.3g mm of allowance, "
                    "and the widest allowance it is sewn with is %g mm", plan_.fabrics[f].thickness, need, widest[f]);
      fail("/fabrics/" + std::to_string(f) + "/thickness",
           "fabric \"" + plan_.fabrics[f].name + "\" is " + buf + " (" + describe(*by[f]) + "): no seam can fold it");
    }
  }

 private:
  const Plan& plan_;
  const Garment& g_;
  const PatternStitchRanges* stitches_;
  const PatternPanelEdges* edges_;
  ResolveOptions opt_;
};

}  // namespace

std::vector<BoundaryEdgeKey> rangeEdges(const Garment& garment, const BoundaryRange& r) {
  const int n = static_cast<int>(garment.pieces[r.piece].boundary[r.loop].vertices.size());
  std::vector<BoundaryEdgeKey> out;
  for (int k = 0; k < r.segments; ++k) out.push_back({r.piece, r.loop, (r.start + k) % n});
  return out;
}

ResolvedPlan resolvePlan(const Plan& plan, const Garment& garment, const PatternStitchRanges* patternStitches,
                         const ResolveOptions& options, const PatternPanelEdges* panelEdges) {
  try {
    Resolver r(plan, garment, patternStitches, options, panelEdges);
    return r.run();
  } catch (const InputError& e) {
    ResolvedPlan failed;
    failed.status = Status::fromInputError(e);
    return failed;
  }
}

}  // namespace trueseams
