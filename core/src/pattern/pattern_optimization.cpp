#include "trueseams/pattern/pattern_optimization.h"

#include <algorithm>

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>

#include "trueseams/util/error.h"
#include "trueseams/util/segment_grid.h"

namespace trueseams {
namespace pattern {

namespace {

double cross(const Vec2d& a, const Vec2d& b) { return a[0] * b[1] - a[1] * b[0]; }
Vec2d perp(const Vec2d& d) { return Vec2d(-d[1], d[0]); }

double pointSegment(const Vec2d& p, const Vec2d& a, const Vec2d& b) {
  const Vec2d d = b - a;
  const double l2 = d.sqrnorm();
  const double t = l2 > 0 ? std::clamp(((p - a) | d) / l2, 0.0, 1.0) : 0.0;
  return (p - (a + d * t)).norm();
}

double segmentSegment(const Vec2d& a0, const Vec2d& a1, const Vec2d& b0, const Vec2d& b1) {
  const double d1 = cross(a1 - a0, b0 - a0), d2 = cross(a1 - a0, b1 - a0);
  const double d3 = cross(b1 - b0, a0 - b0), d4 = cross(b1 - b0, a1 - b0);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))) return 0;
  return std::min({pointSegment(a0, b0, b1), pointSegment(a1, b0, b1), pointSegment(b0, a0, a1), pointSegment(b1, a0, a1)});
}

/// A segment of an operation's side, with its end points on the pattern.
struct SideSegment {
  int op, side, segment, piece;
  Vec2d a, b;
};

std::vector<SideSegment> segmentsOf(const OperationSeamline& o, int op) {
  std::vector<SideSegment> out;
  for (int s = 0; s < o.seamline.sideCount; ++s) {
    const auto& side = o.seamline.sides[s];
    for (int k = 0; k < side.segments(); ++k) {
      const int v = side.segmentStart[k];
      out.push_back({op, s, k, side.vertexPiece[v], side.points[v], side.points[v + 1]});
    }
  }
  return out;
}

bool onMesh(const seamline::SeamlineSide& side, int segment) {
  const int v = side.segmentStart[segment];
  return side.vertexMesh[v] >= 0 && side.vertexMesh[v + 1] >= 0;
}

/// The capture distance that flagged each segment (0: not flagged), same shape as the flags.
std::vector<std::array<std::vector<double>, 2>> flagDistances(const std::vector<OperationSeamline>& ops) {
  std::vector<std::array<std::vector<double>, 2>> reach(ops.size());
  for (size_t i = 0; i < ops.size(); ++i)
    for (int s = 0; s < 2; ++s) reach[i][s].assign(s < ops[i].seamline.sideCount ? ops[i].seamline.sides[s].segments() : 0, 0.0);
  // The constrainable seams' segments, filed per piece.
  std::map<int, std::vector<SegmentGrid::Seg>> byPiece;
  std::vector<SideSegment> all;
  double longest = 0;
  for (size_t i = 0; i < ops.size(); ++i) {
    if (!ops[i].constrainable) continue;
    for (const SideSegment& s : segmentsOf(ops[i], static_cast<int>(i))) {
      byPiece[s.piece].push_back({s.a, s.b, static_cast<int>(all.size())});
      longest = std::max(longest, (s.b - s.a).norm());
      all.push_back(s);
    }
  }
  if (all.empty()) return reach;
  std::map<int, SegmentGrid> grids;
  for (auto& [piece, segs] : byPiece) {
    double cell = 0;
    for (const auto& s : segs) cell += (s.b - s.a).norm();
    cell = std::max(4 * cell / segs.size(), 1e-300);
    grids[piece].build(std::move(segs), cell);
  }
  for (size_t j = 0; j < ops.size(); ++j)
    for (const SideSegment& later : segmentsOf(ops[j], static_cast<int>(j))) {
      auto g = grids.find(later.piece);
      if (g == grids.end()) continue;
      const double capture = ops[j].capture[later.side];
      if (!(capture > 0)) continue;
      const Vec2d mid = 0.5 * (later.a + later.b);
      const double radius = capture + 0.5 * (later.b - later.a).norm() + 0.5 * longest;
      g->second.visit(mid, radius, [&](const SegmentGrid::Seg& seg, double, double) {
        const SideSegment& earlier = all[seg.owner];
        if (earlier.op >= static_cast<int>(j)) return;  // only later operations reach back
        if (segmentSegment(earlier.a, earlier.b, later.a, later.b) > capture) return;
        const auto& sl = ops[earlier.op].seamline;
        double& r = reach[earlier.op][earlier.side][earlier.segment];
        r = std::max(r, capture);
        // The coupled segment on the other side (seamline.h: K − 1 − k).
        const int K = sl.sides[1 - earlier.side].segments();
        double& q = reach[earlier.op][1 - earlier.side][K - 1 - earlier.segment];
        q = std::max(q, capture);
      });
    }
  return reach;
}

/// Eq. 7's problem over the free vertices: x is each free vertex's displacement from the
/// input pattern, in units of `scale` (the mean length of the energy's edges), so that
/// every term is a ratio and the same problem at another scale has the same x.
struct Problem {
  struct Edge {
    int a, b;  ///< global vertex ids
    double rest, weight;
  };
  struct Triangle {
    std::array<int, 3> v;
    double rest, weight;  ///< signed rest area, mm²
  };
  struct Length {
    std::array<int, 4> v;  ///< s = v0 → v1, s̃ = v2 → v3
    double scale;          ///< mean input length of the two, mm
  };
  struct Angle {
    std::array<int, 6> v;  ///< turning at v1 (v0, v1, v2) plus turning at v4 (v3, v4, v5)
  };
  std::vector<Vec2d> rest;    ///< per global vertex, input position
  std::vector<int> variable;  ///< per global vertex, index of its x pair, or -1 (held)
  std::vector<Edge> edges;
  std::vector<Triangle> triangles;
  std::vector<Length> lengths;
  std::vector<Angle> angles;
  double scale = 1;
  int unknowns = 0;  ///< free vertices

  Vec2d position(const double* x, int v) const {
    const int k = variable[v];
    return k < 0 ? rest[v] : rest[v] + scale * Vec2d(x[2 * k], x[2 * k + 1]);
  }
  static double turning(const Vec2d& p0, const Vec2d& p1, const Vec2d& p2) {
    const Vec2d d1 = p1 - p0, d2 = p2 - p1;
    return std::atan2(cross(d1, d2), d1 | d2);
  }
  /// Constraint values: lengths first (f_i), then angles (g_j).
  void constraints(const double* x, std::vector<double>& c) const {
    c.resize(lengths.size() + angles.size());
    for (size_t i = 0; i < lengths.size(); ++i) {
      const auto& L = lengths[i];
      c[i] = ((position(x, L.v[1]) - position(x, L.v[0])).norm() - (position(x, L.v[3]) - position(x, L.v[2])).norm()) / L.scale;
    }
    for (size_t j = 0; j < angles.size(); ++j) {
      const auto& A = angles[j];
      c[lengths.size() + j] = turning(position(x, A.v[0]), position(x, A.v[1]), position(x, A.v[2])) +
                              turning(position(x, A.v[3]), position(x, A.v[4]), position(x, A.v[5]));
    }
  }
  /// One row of a Jacobian: (unknown index, value) pairs, unknowns being x's entries.
  using Row = std::vector<std::pair<int, double>>;
  void put(Row& row, int v, const Vec2d& d) const {
    const int k = variable[v];
    if (k < 0) return;
    row.push_back({2 * k, scale * d[0]});
    row.push_back({2 * k + 1, scale * d[1]});
  }
  /// E_shape's residuals r (E = Σ r²) and their gradients.
  void residuals(const double* x, std::vector<double>& r, std::vector<Row>& J) const {
    r.clear();
    J.clear();
    for (const Edge& e : edges) {
      const Vec2d d = position(x, e.b) - position(x, e.a);
      const double l = d.norm(), w = std::sqrt(e.weight);
      r.push_back(w * (l - e.rest) / e.rest);
      Row row;
      if (l > 0) {
        const Vec2d dl = (w / e.rest / l) * d;
        put(row, e.b, dl);
        put(row, e.a, -dl);
      }
      J.push_back(std::move(row));
    }
    for (const Triangle& t : triangles) {
      const Vec2d p0 = position(x, t.v[0]), p1 = position(x, t.v[1]), p2 = position(x, t.v[2]);
      const double w = std::sqrt(t.weight), k = 0.5 * w / t.rest;
      r.push_back(w * (0.5 * cross(p1 - p0, p2 - p0) - t.rest) / t.rest);
      Row row;
      put(row, t.v[0], k * Vec2d(p1[1] - p2[1], p2[0] - p1[0]));
      put(row, t.v[1], k * Vec2d(p2[1] - p0[1], p0[0] - p2[0]));
      put(row, t.v[2], k * Vec2d(p0[1] - p1[1], p1[0] - p0[0]));
      J.push_back(std::move(row));
    }
  }
  /// The constraints' gradients, rows in the order of constraints().
  void constraintRows(const double* x, std::vector<Row>& C) const {
    C.clear();
    for (const auto& L : lengths) {
      const Vec2d s = position(x, L.v[1]) - position(x, L.v[0]), t = position(x, L.v[3]) - position(x, L.v[2]);
      const double ls = s.norm(), lt = t.norm();
      Row row;
      if (ls > 0) {
        put(row, L.v[1], s / (ls * L.scale));
        put(row, L.v[0], -s / (ls * L.scale));
      }
      if (lt > 0) {
        put(row, L.v[3], -t / (lt * L.scale));
        put(row, L.v[2], t / (lt * L.scale));
      }
      C.push_back(std::move(row));
    }
    for (const auto& A : angles) {
      Row row;
      for (int h = 0; h < 2; ++h) {
        const Vec2d p0 = position(x, A.v[3 * h]), p1 = position(x, A.v[3 * h + 1]), p2 = position(x, A.v[3 * h + 2]);
        const Vec2d d1 = p1 - p0, d2 = p2 - p1;
        const double l1 = d1.sqrnorm(), l2 = d2.sqrnorm();
        if (l1 == 0 || l2 == 0) continue;
        // θ = angle(d2) − angle(d1), ∂angle(d)/∂d = perp(d)/|d|².
        const Vec2d g1 = (-1 / l1) * perp(d1), g2 = (1 / l2) * perp(d2);
        put(row, A.v[3 * h], -g1);
        put(row, A.v[3 * h + 1], g1 - g2);
        put(row, A.v[3 * h + 2], g2);
      }
      C.push_back(std::move(row));
    }
  }
  /// Smallest ratio of a triangle's signed area at x to its rest area.
  double smallestAreaRatio(const double* x) const {
    double worst = std::numeric_limits<double>::max();
    for (const Triangle& t : triangles) {
      const Vec2d p0 = position(x, t.v[0]), p1 = position(x, t.v[1]), p2 = position(x, t.v[2]);
      worst = std::min(worst, 0.5 * cross(p1 - p0, p2 - p0) / t.rest);
    }
    return worst;
  }
  double energy(const double* x) const {
    std::vector<double> r;
    std::vector<Row> J;
    residuals(x, r, J);
    double e = 0;
    for (double v : r) e += v * v;
    return e;
  }
};

}  // namespace

std::vector<std::array<std::vector<bool>, 2>> flagSegments(const std::vector<OperationSeamline>& operations) {
  const auto reach = flagDistances(operations);
  std::vector<std::array<std::vector<bool>, 2>> flags(operations.size());
  for (size_t i = 0; i < operations.size(); ++i)
    for (int s = 0; s < 2; ++s)
      for (double r : reach[i][s]) flags[i][s].push_back(r > 0);
  return flags;
}

PatternResult optimizePattern(const Garment& garment, const std::vector<OperationSeamline>& operations,
                              const PatternOptions& options) {
  TRUESEAMS_ASSERT(options.freeRadius > 0 && options.lengthTolerance > 0 && options.angleTolerance > 0 &&
                       options.maxIterations >= 1,
                   "optimizePattern: options out of range");
  PatternResult out;
  out.pattern.resize(garment.pieces.size());
  std::vector<int> firstVertex(garment.pieces.size() + 1, 0);
  for (size_t pi = 0; pi < garment.pieces.size(); ++pi) {
    const Piece& p = garment.pieces[pi];
    for (auto v : p.mesh.vertices()) out.pattern[pi].push_back(p.pattern(v));
    firstVertex[pi + 1] = firstVertex[pi] + static_cast<int>(p.mesh.n_vertices());
  }
  auto id = [&](int piece, int vertex) {
    TRUESEAMS_ASSERT(piece >= 0 && piece < static_cast<int>(garment.pieces.size()) && vertex >= 0 &&
                         vertex < firstVertex[piece + 1] - firstVertex[piece],
                     "optimizePattern: a seamline vertex is not a vertex of its piece");
    return firstVertex[piece] + vertex;
  };

  Problem pb;
  pb.rest.reserve(firstVertex.back());
  for (const auto& piece : out.pattern) pb.rest.insert(pb.rest.end(), piece.begin(), piece.end());

  // I_norm and I_angle from the flagged segments; each flagged segment with the capture
  // distance that flagged it, on its piece, for the free band.
  const auto reach = flagDistances(operations);
  std::map<int, std::vector<SegmentGrid::Seg>> flaggedByPiece;
  std::vector<double> flaggedReach;
  double widest = 0;
  for (size_t i = 0; i < operations.size(); ++i) {
    const auto& o = operations[i];
    if (!o.constrainable || o.seamline.sideCount != 2) continue;
    const auto& A = o.seamline.sides[0];
    const auto& B = o.seamline.sides[1];
    const int K = A.segments();
    if (B.segments() != K) continue;
    auto vertexId = [&](const seamline::SeamlineSide& side, int v) { return id(side.vertexPiece[v], side.vertexMesh[v]); };
    for (int k = 0; k < K; ++k) {
      const double r = std::max(reach[i][0][k], reach[i][1][K - 1 - k]);
      if (r <= 0 || !onMesh(A, k) || !onMesh(B, K - 1 - k)) continue;
      const int a = A.segmentStart[k], b = B.segmentStart[K - 1 - k];
      const double la = (A.points[a + 1] - A.points[a]).norm(), lb = (B.points[b + 1] - B.points[b]).norm();
      if (la <= 0 || lb <= 0) continue;
      pb.lengths.push_back({{vertexId(A, a), vertexId(A, a + 1), vertexId(B, b), vertexId(B, b + 1)}, 0.5 * (la + lb)});
      for (const auto& [side, seg] : {std::make_pair(&A, k), std::make_pair(&B, K - 1 - k)}) {
        const int v = side->segmentStart[seg];
        flaggedByPiece[side->vertexPiece[v]].push_back({side->points[v], side->points[v + 1], static_cast<int>(flaggedReach.size())});
        flaggedReach.push_back(options.freeRadius * r);
        widest = std::max(widest, options.freeRadius * r);
      }
      // The turning at A's vertex between segments k and k + 1 and at its partner on B,
      // between B's K − 2 − k and K − 1 − k: equal and opposite, since B runs the other way.
      if (k + 1 >= K || std::max(reach[i][0][k + 1], reach[i][1][K - 2 - k]) <= 0) continue;
      if (A.segmentStart[k + 1] != a + 1 || B.segmentStart[K - 2 - k] + 1 != b) continue;  // a chunk ends there
      if (!onMesh(A, k + 1) || !onMesh(B, K - 2 - k)) continue;
      pb.angles.push_back({{vertexId(A, a), vertexId(A, a + 1), vertexId(A, a + 2), vertexId(B, b - 1), vertexId(B, b),
                            vertexId(B, b + 1)}});
    }
  }
  out.flaggedPairs = static_cast<int>(pb.lengths.size());
  out.angleConstraints = static_cast<int>(pb.angles.size());
  if (pb.lengths.empty()) return out;

  // The free band: vertices within freeRadius capture distances of a flagged segment.
  pb.variable.assign(pb.rest.size(), -1);
  int nfree = 0;
  for (auto& [piece, segs] : flaggedByPiece) {
    double cell = 0;
    for (const auto& s : segs) cell += (s.b - s.a).norm();
    cell = std::max({cell / segs.size(), widest / 8, 1e-300});
    SegmentGrid grid;
    grid.build(std::move(segs), cell);
    for (int v = firstVertex[piece]; v < firstVertex[piece + 1]; ++v) {
      bool near = false;
      grid.visit(pb.rest[v], widest, [&](const SegmentGrid::Seg& s, double d, double) { near = near || d <= flaggedReach[s.owner]; });
      if (near) pb.variable[v] = nfree++;
    }
  }
  out.freeVertices = pb.unknowns = nfree;

  // E_shape over the edges and triangles that touch a free vertex, each weighted by its
  // rest measure (so that a finely refined band is not stiffer than a coarse one).
  double edgeSum = 0, edgeSq = 0, areaSum = 0;
  for (size_t pi = 0; pi < garment.pieces.size(); ++pi) {
    const TriMesh& m = garment.pieces[pi].mesh;
    const int o = firstVertex[pi];
    for (auto e : m.edges()) {
      const auto h = m.halfedge_handle(e, 0);
      const int a = o + m.from_vertex_handle(h).idx(), b = o + m.to_vertex_handle(h).idx();
      if (pb.variable[a] < 0 && pb.variable[b] < 0) continue;
      const double l = (pb.rest[b] - pb.rest[a]).norm();
      if (l <= 0) continue;
      pb.edges.push_back({a, b, l, l * l});
      edgeSum += l;
      edgeSq += l * l;
    }
    for (auto f : m.faces()) {
      std::array<int, 3> t;
      int k = 0;
      for (auto v : m.fv_range(f)) t[k++] = o + v.idx();
      if (pb.variable[t[0]] < 0 && pb.variable[t[1]] < 0 && pb.variable[t[2]] < 0) continue;
      const double area = 0.5 * cross(pb.rest[t[1]] - pb.rest[t[0]], pb.rest[t[2]] - pb.rest[t[0]]);
      if (area == 0) continue;
      pb.triangles.push_back({t, area, std::abs(area)});
      areaSum += std::abs(area);
    }
  }
  if (pb.edges.empty()) return out;
  pb.scale = edgeSum / pb.edges.size();
  const double meanSq = edgeSq / pb.edges.size();
  for (auto& e : pb.edges) e.weight /= meanSq;
  if (!pb.triangles.empty())
    for (auto& t : pb.triangles) t.weight /= areaSum / pb.triangles.size();

  std::vector<double> x(2 * static_cast<size_t>(nfree), 0.0), c;
  auto worst = [&](const std::vector<double>& v, double& lengthWorst, double& angleWorst) {
    lengthWorst = angleWorst = 0;
    for (size_t i = 0; i < pb.lengths.size(); ++i) lengthWorst = std::max(lengthWorst, std::abs(v[i]));
    for (size_t i = pb.lengths.size(); i < v.size(); ++i) angleWorst = std::max(angleWorst, std::abs(v[i]));
  };
  pb.constraints(x.data(), c);
  worst(c, out.lengthMismatchBefore, out.angleMismatchBefore);
  out.lengthMismatchAfter = out.lengthMismatchBefore;
  out.angleMismatchAfter = out.angleMismatchBefore;
  auto met = [&] {
    return out.lengthMismatchAfter <= options.lengthTolerance && out.angleMismatchAfter <= options.angleTolerance;
  };
  if (met()) return out;  // already symmetric: nothing to move

  // Gauss-Newton SQP: each step minimises the linearised E_shape (Hessian 2JᵀJ) subject to
  // the linearised constraints (C dx = −c), by the Schur complement on a sparse LDLᵀ of
  // H: dx = −H⁻¹(g + Cᵀν), (C H⁻¹ Cᵀ) ν = c − C H⁻¹ g. A step that would fold a triangle
  // over (area below a twentieth of its rest area) is halved.
  const int n = static_cast<int>(x.size());
  std::vector<double> r;
  std::vector<Problem::Row> J, C;
  for (int it = 0; it < options.maxIterations && !met(); ++it) {
    ++out.iterations;
    pb.residuals(x.data(), r, J);
    std::vector<Eigen::Triplet<double>> trip;
    Eigen::VectorXd g = Eigen::VectorXd::Zero(n);
    for (size_t i = 0; i < J.size(); ++i)
      for (const auto& [a, va] : J[i]) {
        g[a] += 2 * r[i] * va;
        for (const auto& [b, vb] : J[i]) trip.emplace_back(a, b, 2 * va * vb);
      }
    Eigen::SparseMatrix<double> H(n, n);
    H.setFromTriplets(trip.begin(), trip.end());
    // A little Levenberg-Marquardt damping keeps H definite where the band holds a whole
    // piece (its rigid motions cost nothing).
    double meanDiag = 0;
    for (int k = 0; k < n; ++k) meanDiag += H.coeff(k, k);
    meanDiag = std::max(meanDiag / n, 1e-300);
    for (int k = 0; k < n; ++k) H.coeffRef(k, k) += 1e-6 * (H.coeff(k, k) + meanDiag);
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(H);
    if (ldlt.info() != Eigen::Success) break;
    pb.constraintRows(x.data(), C);
    const int m = static_cast<int>(C.size());
    auto times = [&](const Problem::Row& row, const Eigen::VectorXd& v) {
      double d = 0;
      for (const auto& [k, val] : row) d += val * v[k];
      return d;
    };
    const Eigen::VectorXd z = ldlt.solve(g);
    Eigen::MatrixXd S(m, m);
    Eigen::VectorXd rhs(m);
    for (int k = 0; k < m; ++k) {
      Eigen::VectorXd col = Eigen::VectorXd::Zero(n);
      for (const auto& [q, val] : C[k]) col[q] += val;
      const Eigen::VectorXd y = ldlt.solve(col);
      for (int i = 0; i < m; ++i) S(i, k) = times(C[i], y);
      rhs[k] = c[k] - times(C[k], z);
    }
    const double trace = std::max(S.trace() / std::max(m, 1), 1e-300);
    for (int k = 0; k < m; ++k) S(k, k) += 1e-12 * trace;  // redundant constraints
    const Eigen::VectorXd nu = S.ldlt().solve(rhs);
    Eigen::VectorXd w = g;
    for (int k = 0; k < m; ++k)
      for (const auto& [q, val] : C[k]) w[q] += val * nu[k];
    const Eigen::VectorXd dx = -ldlt.solve(w);
    std::vector<double> trial(x.size());
    double t = 1;
    for (int half = 0; half < 20; ++half, t *= 0.5) {
      for (int k = 0; k < n; ++k) trial[k] = x[k] + t * dx[k];
      if (pb.smallestAreaRatio(trial.data()) > 0.05) break;
    }
    x.swap(trial);
    pb.constraints(x.data(), c);
    worst(c, out.lengthMismatchAfter, out.angleMismatchAfter);
    if (dx.lpNorm<Eigen::Infinity>() * t < 1e-14) break;  // no progress left
  }

  // A fold-over is no pattern, and a pattern that misses the constraints is no match: the
  // input is kept then, and the message says how far the solve got.
  auto giveUp = [&](const std::string& why) {
    out.status = Status::failure(ExitCode::NotConverged, why);
    out.lengthMismatchAfter = out.lengthMismatchBefore;
    out.angleMismatchAfter = out.angleMismatchBefore;
    return out;
  };
  for (const auto& t : pb.triangles) {
    const Vec2d p0 = pb.position(x.data(), t.v[0]), p1 = pb.position(x.data(), t.v[1]), p2 = pb.position(x.data(), t.v[2]);
    if (0.5 * cross(p1 - p0, p2 - p0) / t.rest <= 0.05) {
      std::ostringstream m;
      m << "pattern optimisation (§6.2) would fold a triangle over near (" << p0[0] << ", " << p0[1]
        << ") mm: the seams crossing there are too asymmetric; the input pattern is used";
      return giveUp(m.str());
    }
  }
  if (!met()) {
    std::ostringstream m;
    m << "pattern optimisation (§6.2) did not make the flagged seam sections symmetric in " << out.iterations
      << " steps: lengths off by up to " << out.lengthMismatchAfter << " of a segment, turning angles by "
      << out.angleMismatchAfter << " rad; the input pattern is used";
    return giveUp(m.str());
  }
  double sum = 0;
  for (size_t pi = 0; pi < garment.pieces.size(); ++pi)
    for (int v = firstVertex[pi]; v < firstVertex[pi + 1]; ++v) {
      if (pb.variable[v] < 0) continue;
      const Vec2d p = pb.position(x.data(), v);
      const double d = (p - pb.rest[v]).norm();
      out.pattern[pi][v - firstVertex[pi]] = p;
      out.maxDeformation = std::max(out.maxDeformation, d);
      sum += d;
      out.changed = out.changed || d > 0;
    }
  out.meanDeformation = nfree ? sum / nfree : 0;
  out.energy = pb.energy(x.data());
  return out;
}

}  // namespace pattern
}  // namespace trueseams
