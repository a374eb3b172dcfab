#include "trueseams/seam/correspondence.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <set>
#include <sstream>
#include <string>

#include "trueseams/util/error.h"

namespace trueseams {
namespace {

using PieceAt = std::function<const Piece&(int)>;

// A side flattened into one polyline: points in the side's own order, junctions between
// chunks merged into one point (see SidePoint::joinVertex).
struct Polyline {
  std::vector<SidePoint> pts;
  std::vector<int> edgeEnd;     // edge k runs pts[k].vertex -> edgeEnd[k], in piece pts[k].piece
  std::vector<double> cum2, cum3;  // cumulative arc length at each point, mm
  std::vector<double> s;           // normalised parameter at each point
  double maxJunctionGap = 0;       // mm
  int junctionAt = -1;             // point index of the worst junction

  int segments() const { return static_cast<int>(pts.size()) - 1; }
};

Vec3d pos3(const PieceAt& at, int piece, int vertex) { return at(piece).mesh.point(VertexHandle(vertex)); }
Vec2d pos2(const PieceAt& at, int piece, int vertex) { return at(piece).pattern(vertex); }

std::string describe(const char* side, size_t chunk, const BoundaryRange& r) {
  std::ostringstream os;
  os << "side " << side << " chunk " << chunk << " (piece " << r.piece << ", loop " << r.loop << ", start "
     << r.start << ", segments " << r.segments << ")";
  return os.str();
}

Status checkRanges(const PieceAt& at, int nPieces, const std::vector<BoundaryRange>& ranges, const char* side) {
  if (ranges.empty()) return Status::failure(ExitCode::BadInput, std::string("side ") + side + " has no chunks");
  for (size_t c = 0; c < ranges.size(); ++c) {
    const BoundaryRange& r = ranges[c];
    if (r.piece < 0 || r.piece >= nPieces)
      return Status::failure(ExitCode::BadInput, describe(side, c, r) + ": no such piece");
    const Piece& p = at(r.piece);
    if (r.loop < 0 || r.loop >= static_cast<int>(p.boundary.size()))
      return Status::failure(ExitCode::BadInput, describe(side, c, r) + ": piece '" + p.name + "' has no such boundary loop");
    const int n = static_cast<int>(p.boundary[r.loop].vertices.size());
    if (r.start < 0 || r.start >= n || r.segments < 1 || r.segments > n)
      return Status::failure(ExitCode::BadInput, describe(side, c, r) + ": outside its loop of " + std::to_string(n) + " vertices");
  }
  return Status::success();
}

Polyline buildPolyline(const PieceAt& at, const std::vector<BoundaryRange>& ranges) {
  Polyline pl;
  for (size_t c = 0; c < ranges.size(); ++c) {
    const BoundaryRange& r = ranges[c];
    const std::vector<int> vs = rangeVertices(at(r.piece), r);
    size_t first = 0;
    if (c > 0) {
      SidePoint& j = pl.pts.back();  // previous chunk's end becomes the junction
      const double gap = (pos3(at, j.piece, j.vertex) - pos3(at, r.piece, vs[0])).norm();
      if (gap > pl.maxJunctionGap) { pl.maxJunctionGap = gap; pl.junctionAt = static_cast<int>(pl.pts.size()) - 1; }
      j.joinPiece = j.piece;
      j.joinVertex = j.vertex;
      j.piece = r.piece;
      j.vertex = vs[0];
      j.chunk = static_cast<int>(c);
      first = 1;
    }
    for (size_t k = first; k < vs.size(); ++k) {
      SidePoint p;
      p.piece = r.piece;
      p.vertex = vs[k];
      p.chunk = static_cast<int>(c);
      pl.pts.push_back(p);
    }
  }
  const int K = pl.segments();
  pl.edgeEnd.resize(K);
  pl.cum2.assign(K + 1, 0.0);
  pl.cum3.assign(K + 1, 0.0);
  for (int k = 0; k < K; ++k) {
    const SidePoint& p = pl.pts[k];
    const SidePoint& q = pl.pts[k + 1];
    const int end = q.joinVertex >= 0 ? q.joinVertex : q.vertex;
    pl.edgeEnd[k] = end;
    pl.cum3[k + 1] = pl.cum3[k] + (pos3(at, p.piece, end) - pos3(at, p.piece, p.vertex)).norm();
    pl.cum2[k + 1] = pl.cum2[k] + (pos2(at, p.piece, end) - pos2(at, p.piece, p.vertex)).norm();
  }
  return pl;
}

// Normalised parameters: 3D arc length unless either side is degenerate in 3D.
bool parametrise(Polyline& a, Polyline& b) {
  auto degenerate = [](const Polyline& p) { return !(p.cum3.back() > 1e-12 * p.cum2.back()) || p.cum3.back() <= 0; };
  const bool use2d = degenerate(a) || degenerate(b);
  for (Polyline* p : {&a, &b}) {
    const std::vector<double>& c = use2d ? p->cum2 : p->cum3;
    const double total = c.back();
    p->s.resize(c.size());
    for (size_t k = 0; k < c.size(); ++k) p->s[k] = total > 0 ? c[k] / total : static_cast<double>(k) / p->segments();
    p->s.back() = 1.0;
  }
  return use2d;
}

double edgeLen3(const PieceAt& at, const Polyline& p, int e) {
  return (pos3(at, p.pts[e].piece, p.edgeEnd[e]) - pos3(at, p.pts[e].piece, p.pts[e].vertex)).norm();
}

// Shortest non-zero 3D edge next to point k (for tolerances), or 0.
double localEdge3(const PieceAt& at, const Polyline& p, int k) {
  double m = 0;
  for (int e : {k - 1, k})
    if (e >= 0 && e < p.segments()) {
      const double l = edgeLen3(at, p, e);
      if (l > 0 && (m == 0 || l < m)) m = l;
    }
  return m;
}

SeamCorrespondence describeMatched(const Polyline& a, const Polyline& b, bool use2d) {
  SeamCorrespondence c;
  c.a = a.pts;
  c.b = b.pts;
  for (size_t k = 0; k < c.a.size(); ++k) c.a[k].t = a.s[k];
  for (size_t k = 0; k < c.b.size(); ++k) c.b[k].t = b.s[k];
  c.length2dA = a.cum2.back();
  c.length2dB = b.cum2.back();
  c.length3dA = a.cum3.back();
  c.length3dB = b.cum3.back();
  const double m = std::max(c.length2dA, c.length2dB);
  c.asymmetry = m > 0 ? std::abs(c.length2dA - c.length2dB) / m : 0.0;
  c.parametrised2d = use2d;
  return c;
}

// A vertex to add: on side `side` (0 = A, 1 = B), on own-order edge `edge` at fraction `f`
// from the edge's first vertex, sewn to own-order point `partner` of the other side.
struct Insert {
  int side, edge;
  double f;
  int partner;
};

// Pairs of existing points (own-order indices), and the inserts, from merging the two
// parameter sets in side A's direction.
struct Plan {
  std::vector<std::pair<int, int>> existing;
  std::vector<Insert> inserts;
};

Plan merge(const Polyline& A, const Polyline& B, double snap) {
  const int KA = A.segments(), KB = B.segments();
  auto sb = [&](int j) { return 1.0 - B.s[KB - j]; };  // B's parameter in A's direction
  Plan plan;
  plan.existing.push_back({0, KB});
  int i = 0, j = 0;
  // Fractions are kept off the edge ends so no zero-length edge is ever made.
  auto clampF = [](double f) { return std::clamp(f, 1e-3, 1.0 - 1e-3); };
  while (i < KA || j < KB) {
    const bool aFinal = i + 1 == KA, bFinal = j + 1 == KB;
    if (aFinal && bFinal) {
      plan.existing.push_back({KA, 0});
      break;
    }
    const double na = i < KA ? A.s[i + 1] : 1.0, nb = j < KB ? sb(j + 1) : 1.0;
    const double segA = i < KA ? A.s[i + 1] - A.s[i] : 0.0, segB = j < KB ? sb(j + 1) - sb(j) : 0.0;
    const double tol = snap * std::min(segA, segB);
    if (!aFinal && !bFinal && i < KA && j < KB && std::abs(na - nb) <= tol) {
      ++i;
      ++j;
      plan.existing.push_back({i, KB - j});
    } else if (i < KA && !aFinal && (bFinal || j >= KB || na < nb)) {
      // A's next point has no partner on B: split B's segment (j, j+1), own edge KB-j-1.
      const double fA = segB > 0 ? (na - sb(j)) / segB : 0.5;
      ++i;
      plan.inserts.push_back({1, KB - j - 1, clampF(1.0 - fA), i});
    } else {
      const double fB = segA > 0 ? (nb - A.s[i]) / segA : 0.5;
      ++j;
      plan.inserts.push_back({0, i, clampF(fB), KB - j});
    }
  }
  return plan;
}

bool isClosed(const PieceAt& at, const std::vector<BoundaryRange>& side) {
  return side.size() == 1 &&
         side[0].segments == static_cast<int>(at(side[0].piece).boundary[side[0].loop].vertices.size());
}

// Moves the start of a closed side to the loop vertex nearest (in 3D) the point it must
// meet: side A's start sits on side B's end. Both closed: B turns to meet A.
void alignClosedSides(const PieceAt& at, SeamSides& s) {
  auto turn = [&](BoundaryRange& r, const Vec3d& target) {
    const auto& vs = at(r.piece).boundary[r.loop].vertices;
    int best = r.start;
    double bestD = (pos3(at, r.piece, vs[r.start]) - target).norm();
    for (int k = 0; k < static_cast<int>(vs.size()); ++k) {
      const double d = (pos3(at, r.piece, vs[k]) - target).norm();
      if (d < bestD) { bestD = d; best = k; }
    }
    r.start = best;
  };
  auto endOf = [&](const BoundaryRange& r) {
    const auto vs = rangeVertices(at(r.piece), r);
    return pos3(at, r.piece, vs.back());
  };
  auto startOf = [&](const BoundaryRange& r) {
    return pos3(at, r.piece, at(r.piece).boundary[r.loop].vertices[r.start]);
  };
  if (isClosed(at, s.b)) turn(s.b[0], startOf(s.a.front()));
  else if (isClosed(at, s.a)) turn(s.a[0], endOf(s.b.back()));
}

Status gapError(const std::string& what, double gap) {
  std::ostringstream os;
  os << "the two sides do not meet in 3D " << what << " (gap " << gap << " mm)";
  return Status::failure(ExitCode::BadInput, os.str());
}

CorrespondenceResult resampleOne(Garment& garment, SeamSides& sides, const std::vector<SeamSides*>& others,
                                 const CorrespondenceOptions& opt) {
  CorrespondenceResult res;
  TRUESEAMS_ASSERT(opt.snapFraction >= 0 && opt.snapFraction < 0.5 && opt.maxGapFraction >= 0,
                   "correspondence options out of range");
  const PieceAt orig = [&](int i) -> const Piece& { return garment.pieces[i]; };
  const int nPieces = static_cast<int>(garment.pieces.size());
  for (auto [ranges, name] : {std::make_pair(&sides.a, "A"), std::make_pair(&sides.b, "B")}) {
    res.status = checkRanges(orig, nPieces, *ranges, name);
    if (!res.status.ok()) return res;
  }
  // A closed side (one chunk, its whole loop) has no natural start: turn it to start where
  // its partner side ends, so hand-written cyclic sides need not agree on a start vertex.
  SeamSides in = sides;
  alignClosedSides(orig, in);
  Polyline A = buildPolyline(orig, in.a), B = buildPolyline(orig, in.b);
  const bool use2d = parametrise(A, B);
  const int KA = A.segments(), KB = B.segments();
  const double slack = 1e-9 * std::max({A.cum3.back(), B.cum3.back(), A.cum2.back(), B.cum2.back()});
  const Plan plan = merge(A, B, opt.snapFraction);

  // Check that the sides meet in 3D before touching anything.
  auto fail = [&](Status st) {
    res.status = std::move(st);
    return res;
  };
  if (!use2d) {
    for (const Polyline* p : {&A, &B})
      if (p->junctionAt >= 0 &&
          p->maxJunctionGap > opt.maxGapFraction * localEdge3(orig, *p, p->junctionAt) + slack)
        return fail(gapError(std::string("at a junction between chunks of side ") + (p == &A ? "A" : "B"),
                             p->maxJunctionGap));
    for (auto [ia, ib] : plan.existing) {
      const double gap = (pos3(orig, A.pts[ia].piece, A.pts[ia].vertex) - pos3(orig, B.pts[ib].piece, B.pts[ib].vertex)).norm();
      double local = std::min(localEdge3(orig, A, ia), localEdge3(orig, B, ib));
      if (local == 0) local = std::max(localEdge3(orig, A, ia), localEdge3(orig, B, ib));
      if (gap > opt.maxGapFraction * local + slack)
        return fail(gapError("at side A point " + std::to_string(ia) + " (vertex " + std::to_string(A.pts[ia].vertex) +
                                 " of '" + garment.pieces[A.pts[ia].piece].name + "')",
                             gap));
    }
    for (const Insert& in : plan.inserts) {
      const Polyline& X = in.side == 0 ? A : B;
      const Polyline& Y = in.side == 0 ? B : A;
      const SidePoint& p = X.pts[in.edge];
      const Vec3d q = pos3(orig, p.piece, p.vertex) * (1 - in.f) + pos3(orig, p.piece, X.edgeEnd[in.edge]) * in.f;
      const double gap = (q - pos3(orig, Y.pts[in.partner].piece, Y.pts[in.partner].vertex)).norm();
      if (gap > opt.maxGapFraction * edgeLen3(orig, X, in.edge) + slack)
        return fail(gapError(std::string("on side ") + (in.side == 0 ? "A" : "B") + " edge " + std::to_string(in.edge) +
                                 " of '" + garment.pieces[p.piece].name + "'",
                             gap));
    }
  }

  // Work on copies of the touched pieces and of every range we must keep valid.
  std::map<int, Piece> work;
  auto W = [&](int pi) -> Piece& {
    auto it = work.find(pi);
    if (it == work.end()) it = work.emplace(pi, garment.pieces[pi]).first;
    return it->second;
  };
  const PieceAt cur = [&](int pi) -> const Piece& {
    auto it = work.find(pi);
    return it == work.end() ? garment.pieces[pi] : it->second;
  };
  SeamSides mySides = in;
  std::vector<SeamSides> otherSides;
  for (const SeamSides* o : others) otherSides.push_back(*o);
  std::vector<DetectedSeam> detected = garment.seams;

  // Existing pairs that do not coincide: side B's vertex (and everything sewn to it) moves
  // onto side A's, and takes its world id.
  std::map<int, std::vector<std::pair<int, int>>> byId;
  auto indexIds = [&]() {
    if (!byId.empty()) return;
    for (int pi = 0; pi < nPieces; ++pi)
      for (auto v : garment.pieces[pi].mesh.vertices()) byId[garment.pieces[pi].worldId(v)].push_back({pi, v.idx()});
  };
  for (auto [ia, ib] : plan.existing) {
    const SidePoint& pa = A.pts[ia];
    const SidePoint& pb = B.pts[ib];
    const Vec3d target = pos3(cur, pa.piece, pa.vertex);
    const int idA = cur(pa.piece).worldId(VertexHandle(pa.vertex));
    std::set<int> ids;
    for (auto [pp, vv] : {std::make_pair(pb.piece, pb.vertex), std::make_pair(pb.joinPiece, pb.joinVertex)})
      if (vv >= 0) {
        const double d = (pos3(cur, pp, vv) - target).norm();
        const int id = cur(pp).worldId(VertexHandle(vv));
        if (d > 0 || id != idA) ids.insert(id);
      }
    if (ids.empty()) continue;
    indexIds();
    bool moved = false;
    for (int id : ids) {
      if (id == idA) continue;
      for (auto [pp, vv] : byId[id]) {
        Piece& P = W(pp);
        const double d = (P.mesh.point(VertexHandle(vv)) - target).norm();
        if (d > 0) moved = true;
        res.maxMove3d = std::max(res.maxMove3d, d);
        P.mesh.set_point(VertexHandle(vv), target);
        P.setWorldId(VertexHandle(vv), idA);
      }
    }
    for (auto [pp, vv] : {std::make_pair(pb.piece, pb.vertex), std::make_pair(pb.joinPiece, pb.joinVertex)})
      if (vv >= 0 && (pos3(cur, pp, vv) - target).norm() > 0) {  // same id as A already, yet apart
        Piece& P = W(pp);
        res.maxMove3d = std::max(res.maxMove3d, (P.mesh.point(VertexHandle(vv)) - target).norm());
        P.mesh.set_point(VertexHandle(vv), target);
        moved = true;
      }
    if (moved) ++res.snapped;
  }

  // Inserts, grouped per edge and applied from the edge's first vertex on.
  std::map<std::pair<int, int>, std::vector<const Insert*>> perEdge;
  for (const Insert& in : plan.inserts) perEdge[{in.side, in.edge}].push_back(&in);
  auto shiftAll = [&](const LoopInsertion& li) {
    for (auto* side : {&mySides.a, &mySides.b})
      for (auto& r : *side) shiftRange(r, li);
    for (auto& s : otherSides) {
      for (auto& r : s.a) shiftRange(r, li);
      for (auto& r : s.b) shiftRange(r, li);
    }
    for (auto& d : detected) {
      shiftRange(d.a, li);
      shiftRange(d.b, li);
    }
  };
  for (auto& [key, list] : perEdge) {
    std::sort(list.begin(), list.end(), [](const Insert* x, const Insert* y) { return x->f < y->f; });
    const Polyline& X = key.first == 0 ? A : B;
    const Polyline& Y = key.first == 0 ? B : A;
    const std::vector<BoundaryRange>& ranges = key.first == 0 ? in.a : in.b;
    const SidePoint& p = X.pts[key.second];
    const int pi = p.piece, loop = ranges[p.chunk].loop;
    const int u0 = p.vertex, w = X.edgeEnd[key.second];
    int curV = u0;
    for (const Insert* in : list) {
      const SidePoint& partner = Y.pts[in->partner];
      const Vec3d world = pos3(cur, partner.piece, partner.vertex);
      const int id = cur(partner.piece).worldId(VertexHandle(partner.vertex));
      Piece& P = W(pi);
      const Vec2d pat = P.pattern(u0) * (1 - in->f) + P.pattern(w) * in->f;
      // The new vertex sits on its partner, not on the chord: the two differ by the
      // chord's sagitta when the sides are different polylines of one curve.
      const Vec3d onChord = P.mesh.point(VertexHandle(u0)) * (1 - in->f) + P.mesh.point(VertexHandle(w)) * in->f;
      res.maxMove3d = std::max(res.maxMove3d, (onChord - world).norm());
      const HalfedgeHandle h = P.mesh.find_halfedge(VertexHandle(curV), VertexHandle(w));
      TRUESEAMS_ASSERT(h.is_valid(), "seam edge to split is missing from piece '" + P.name + "'");
      const VertexHandle v = P.addVertex(world, pat);
      P.setWorldId(v, id);
      P.mesh.split(P.mesh.edge_handle(h), v);
      auto& vs = P.boundary[loop].vertices;
      const int n = static_cast<int>(vs.size());
      const int pos = static_cast<int>(std::find(vs.begin(), vs.end(), curV) - vs.begin());
      TRUESEAMS_ASSERT(pos < n && vs[(pos + 1) % n] == w, "split edge is not a boundary edge of its loop");
      vs.insert(vs.begin() + pos + 1, v.idx());
      const LoopInsertion li{pi, loop, pos, n};
      res.insertions.push_back(li);
      shiftAll(li);
      (key.first == 0 ? res.insertedA : res.insertedB)++;
      curV = v.idx();
    }
  }

  // Re-read the sides from the edited pieces and prove the result.
  Polyline A2 = buildPolyline(cur, mySides.a), B2 = buildPolyline(cur, mySides.b);
  const bool use2dAfter = parametrise(A2, B2);
  TRUESEAMS_ASSERT(A2.segments() == KA + res.insertedA && B2.segments() == KB + res.insertedB,
                   "resampled sides have unexpected vertex counts");
  if (A2.segments() != B2.segments())
    return fail(Status::failure(ExitCode::Internal, "resampled sides still differ in segment count"));
  const int K = A2.segments();
  const double tol3 = 1e-9 * std::max(A2.cum3.back(), B2.cum3.back());
  if (!use2d)
    for (int k = 0; k <= K; ++k) {
      const double d = (pos3(cur, A2.pts[k].piece, A2.pts[k].vertex) - pos3(cur, B2.pts[K - k].piece, B2.pts[K - k].vertex)).norm();
      if (d > tol3)
        return fail(Status::failure(ExitCode::Internal, "resampled partners do not coincide in 3D"));
    }
  res.correspondence = describeMatched(A2, B2, use2dAfter);

  // Commit.
  for (auto& [pi, piece] : work) garment.pieces[pi] = piece;
  garment.seams = detected;
  sides = mySides;
  for (size_t k = 0; k < others.size(); ++k) *others[k] = otherSides[k];
  res.status = Status::success();
  return res;
}

}  // namespace

SeamSides sidesOf(const DetectedSeam& seam) { return SeamSides{{seam.a}, {seam.b}}; }

std::vector<SeamSides> sidesOf(const Garment& garment) {
  std::vector<SeamSides> out;
  for (const auto& s : garment.seams) out.push_back(sidesOf(s));
  return out;
}

void shiftRange(BoundaryRange& r, const LoopInsertion& li) {
  if (r.piece != li.piece || r.loop != li.loop) return;
  const int n = li.loopSizeBefore;
  const bool covers = ((li.position - r.start) % n + n) % n < r.segments;
  if (covers) ++r.segments;
  if (r.start > li.position) ++r.start;
}

CorrespondenceResult resampleSeam(Garment& garment, SeamSides& sides, const CorrespondenceOptions& options) {
  return resampleOne(garment, sides, {}, options);
}

AllCorrespondenceResult resampleAllSeams(Garment& garment, std::vector<SeamSides>& seams,
                                         const CorrespondenceOptions& options) {
  AllCorrespondenceResult out;
  Garment work = garment;
  std::vector<SeamSides> ws = seams;
  for (size_t i = 0; i < ws.size(); ++i) {
    std::vector<SeamSides*> others;
    for (size_t j = 0; j < ws.size(); ++j)
      if (j != i) others.push_back(&ws[j]);
    CorrespondenceResult r = resampleOne(work, ws[i], others, options);
    if (!r.status.ok()) {
      out.status = Status::failure(r.status.code, "seam " + std::to_string(i) + ": " + r.status.message);
      out.seams.clear();
      return out;
    }
    out.seams.push_back(std::move(r));
  }
  // Later seams' insertions may have split edges of earlier seams' sides only if two seams
  // share a boundary edge, which a valid garment does not; re-describe them anyway so every
  // reported correspondence matches the final meshes.
  const PieceAt at = [&](int pi) -> const Piece& { return work.pieces[pi]; };
  for (size_t i = 0; i < ws.size(); ++i) {
    Polyline A = buildPolyline(at, ws[i].a), B = buildPolyline(at, ws[i].b);
    const bool use2d = parametrise(A, B);
    if (A.segments() != B.segments()) {
      out.status = Status::failure(ExitCode::BadInput,
                                   "seam " + std::to_string(i) + ": its sides share boundary edges with another seam");
      out.seams.clear();
      return out;
    }
    out.seams[i].correspondence = describeMatched(A, B, use2d);
  }
  garment = std::move(work);
  seams = std::move(ws);
  out.status = Status::success();
  return out;
}

CorrespondenceResult measureCorrespondence(const Garment& garment, const SeamSides& sides) {
  CorrespondenceResult res;
  const PieceAt at = [&](int i) -> const Piece& { return garment.pieces[i]; };
  for (auto [ranges, name] : {std::make_pair(&sides.a, "A"), std::make_pair(&sides.b, "B")}) {
    res.status = checkRanges(at, static_cast<int>(garment.pieces.size()), *ranges, name);
    if (!res.status.ok()) return res;
  }
  SeamSides in = sides;
  alignClosedSides(at, in);
  Polyline A = buildPolyline(at, in.a), B = buildPolyline(at, in.b);
  const bool use2d = parametrise(A, B);
  if (A.segments() != B.segments()) {
    res.status = Status::failure(ExitCode::BadInput, "sides have " + std::to_string(A.segments()) + " and " +
                                                         std::to_string(B.segments()) + " segments");
    return res;
  }
  res.correspondence = describeMatched(A, B, use2d);
  return res;
}

}  // namespace trueseams
