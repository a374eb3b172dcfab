#include "trueseams/lift/normal_field.h"

#include <algorithm>
#include <chrono>
#include <ctime>
#include <cmath>
#include <cstdint>
#include <limits>
#include <unordered_map>

#include "trueseams/util/error.h"
#include "trueseams/util/lbfgs.h"
#include "trueseams/util/parallel.h"
#include "trueseams/util/radix_sort.h"

namespace trueseams {
namespace lift {

namespace {

double angleBetween(const Vec3d& a, const Vec3d& b) {
  // atan2 form: accurate near 0 and π, unlike acos of the dot product.
  return std::atan2(OpenMesh::cross(a, b).norm(), OpenMesh::dot(a, b));
}

/// What every part of the region shares: the problem's data per unknown, edge and
/// facing-sheet bound, the current normals and the multipliers. A part writes only the
/// entries of its own unknowns, edges and bounds, so parts run side by side.
struct Field {
  const NormalFieldProblem* problem = nullptr;
  std::vector<Vec3d> reference;  // N̄ per unknown
  std::vector<double> chord;     // 2 sin(θ/2) per edge
  std::vector<double> scale;     // 1 / (2 max(chord, floor)) per edge
  std::vector<char> inRegion;    // per unknown
  std::vector<int> gapVar;       // facing-sheet constraints: unknown, direction, bound
  std::vector<Vec3d> gapDir;
  std::vector<double> gapBound;
  std::vector<Vec3d> unit;       // current unit normal per unknown
  std::vector<double> lambda;    // multiplier per edge
  std::vector<double> gapLambda; // multiplier per facing-sheet constraint

  /// g_e in chord form, scaled so that near activity it reads like an angle (radians).
  double constraint(int e) const {
    const auto& ed = problem->edges[e];
    return ((unit[ed[0]] - unit[ed[1]]).sqrnorm() - chord[e] * chord[e]) * scale[e];
  }

  /// N·ŵ − bound: already an angle near activity (bound < 1).
  double gapConstraint(int g) const { return (unit[gapVar[g]] | gapDir[g]) - gapBound[g]; }
};

/// One connected part of the region (unknowns joined by constrained edges with both ends
/// in the region) and the augmented Lagrangian of its current outer iteration, the data
/// of the L-BFGS objective. Its edges include those to fixed normals outside the region.
/// The objective reads a compact copy of the part's data (local indices, the fixed normals
/// beside it, the multipliers of the iteration): on the Field's arrays, indexed by unknown,
/// a part's entries lie scattered among the whole problem's.
struct Part {
  Field* field = nullptr;
  std::vector<int> vars;         // unknowns optimised, ascending
  std::vector<int> edges;        // edges with an end among vars, ascending
  std::vector<int> gaps;         // facing-sheet constraints on vars, ascending
  std::vector<double> norm;      // scratch: ‖x_k‖ per entry of vars
  double rho = 1;
  int evaluations = 0;
  int iterations = 0;
  bool stalled = false;          // gave up: no progress at the penalty cap, after its restart

  /// Edge j of `edges`, locally: a is an entry of vars; b one too, or ~b indexes `fixed`.
  struct LocalEdge {
    int a, b;
    double chord2, scale;
  };
  std::vector<LocalEdge> local;
  std::vector<Vec3d> fixed;      // normals outside the region at the far end of an edge
  std::vector<Vec3d> reference, unit, gradN;  // per entry of vars
  std::vector<double> lambda;    // per entry of edges, this iteration
  std::vector<int> gapVar;       // per entry of gaps: entry of vars, direction, bound, multiplier
  std::vector<Vec3d> gapDir;
  std::vector<double> gapBound, gapLambda;

  /// Builds the compact copy from the Field (after vars, edges and gaps are set, and
  /// whenever the normals outside the part may have changed).
  void localise() {
    const Field& f = *field;
    std::unordered_map<int, int> entry;  // unknown -> entry of vars
    entry.reserve(2 * vars.size());
    for (size_t k = 0; k < vars.size(); ++k) entry.emplace(vars[k], static_cast<int>(k));
    local.clear();
    fixed.clear();
    for (int e : edges) {
      int u = f.problem->edges[e][0], v = f.problem->edges[e][1];
      if (!entry.count(u)) std::swap(u, v);  // the squared chord is symmetric
      int b;
      if (auto it = entry.find(v); it != entry.end()) {
        b = it->second;
      } else {
        b = ~static_cast<int>(fixed.size());
        fixed.push_back(f.unit[v]);
      }
      local.push_back({entry.at(u), b, f.chord[e] * f.chord[e], f.scale[e]});
    }
    reference.resize(vars.size());
    unit.resize(vars.size());
    gradN.resize(vars.size());
    for (size_t k = 0; k < vars.size(); ++k) {
      reference[k] = f.reference[vars[k]];
      unit[k] = f.unit[vars[k]];
    }
    gapVar.clear();
    gapDir.clear();
    gapBound.clear();
    for (int g : gaps) {
      gapVar.push_back(entry.at(f.gapVar[g]));
      gapDir.push_back(f.gapDir[g]);
      gapBound.push_back(f.gapBound[g]);
    }
    copyMultipliers();
  }

  /// The Field's multipliers of this part's constraints into the compact copy.
  void copyMultipliers() {
    const Field& f = *field;
    lambda.resize(edges.size());
    for (size_t j = 0; j < edges.size(); ++j) lambda[j] = f.lambda[edges[j]];
    gapLambda.resize(gaps.size());
    for (size_t j = 0; j < gaps.size(); ++j) gapLambda[j] = f.gapLambda[gaps[j]];
  }

  /// Unit normals of x into the compact copy (and ‖x‖ into norm).
  void normaliseLocal(const double* x) {
    for (size_t k = 0; k < vars.size(); ++k) {
      Vec3d v(x[3 * k], x[3 * k + 1], x[3 * k + 2]);
      double l = v.norm();
      if (!(l > 1e-300)) { v = reference[k]; l = 1; }
      norm[k] = l;
      unit[k] = v / l;
    }
  }

  /// Unit normals of x into the Field.
  void normalise(const double* x) {
    normaliseLocal(x);
    for (size_t k = 0; k < vars.size(); ++k) field->unit[vars[k]] = unit[k];
  }

  /// The subproblem's augmented Lagrangian at x, and its gradient into grad (never null).
  double value(const double* x, double* grad) {
    ++evaluations;
    normaliseLocal(x);
    double f = 0;
    for (size_t k = 0; k < vars.size(); ++k) {
      const Vec3d d = unit[k] - reference[k];
      f += d.sqrnorm();
      gradN[k] = 2.0 * d;
    }
    for (size_t j = 0; j < local.size(); ++j) {
      const LocalEdge& le = local[j];
      const Vec3d diff = unit[le.a] - (le.b >= 0 ? unit[le.b] : fixed[~le.b]);
      const double s = lambda[j] + rho * ((diff.sqrnorm() - le.chord2) * le.scale);
      if (s <= 0) continue;
      // (ρ/2)·max(0, g + λ/ρ)²: value s²/(2ρ), gradient s·∇g.
      f += 0.5 * s * s / rho;
      const Vec3d dg = (2.0 * le.scale * s) * diff;
      gradN[le.a] += dg;
      if (le.b >= 0) gradN[le.b] -= dg;
    }
    for (size_t j = 0; j < gapVar.size(); ++j) {
      const double s = gapLambda[j] + rho * ((unit[gapVar[j]] | gapDir[j]) - gapBound[j]);
      if (s <= 0) continue;
      f += 0.5 * s * s / rho;
      gradN[gapVar[j]] += s * gapDir[j];
    }
    // Chain rule through N = x/‖x‖: project out the radial part, divide by ‖x‖.
    for (size_t k = 0; k < vars.size(); ++k) {
      const Vec3d g = (gradN[k] - OpenMesh::dot(gradN[k], unit[k]) * unit[k]) / norm[k];
      grad[3 * k] = g[0];
      grad[3 * k + 1] = g[1];
      grad[3 * k + 2] = g[2];
    }
    return f;
  }
};

}  // namespace

NormalFieldProblem prepareNormalField(const SeamedSurface& surface,
                                      const std::vector<double>& triangleHMax) {
  TRUESEAMS_ASSERT(triangleHMax.size() == surface.triangles.size(),
                   "one h_max per surface triangle expected");
  NormalFieldProblem p;
  p.vertexCount = static_cast<int>(surface.points.size());
  p.triangleHMax = triangleHMax;
  p.vertexVariable.assign(surface.points.size(), -1);
  // Edge key over surface vertices (merged across seams, so a seam edge is one edge and
  // gets the bound of the triangles of both pieces). Edges are numbered in the order they
  // are first met, each listing its triangles in increasing order: every (edge, triangle)
  // occurrence sorted by edge, stably, instead of a hash map and a vector per edge (a
  // garment's 6·10^5 edges: most of this function's time).
  struct Occurrence {
    std::uint64_t key;  // (min, max) surface vertex pair
    int seq;            // the order met
    int triangle;
  };
  std::vector<Occurrence> occ;
  occ.reserve(3 * surface.triangles.size());
  for (size_t t = 0; t < surface.triangles.size(); ++t) {
    const double h = triangleHMax[t];
    TRUESEAMS_ASSERT(std::isfinite(h) && h >= 0, "h_max must be finite and >= 0");
    if (h <= 0) continue;
    const auto& tri = surface.triangles[t];
    for (int k = 0; k < 3; ++k) {
      int a = tri[k], b = tri[(k + 1) % 3];
      if (a == b) continue;
      if (a > b) std::swap(a, b);
      occ.push_back({(static_cast<std::uint64_t>(a) << 32) | static_cast<unsigned>(b), static_cast<int>(occ.size()),
                     static_cast<int>(t)});
    }
  }
  radixSortStable(occ, [](const Occurrence& o) { return o.key; });
  std::vector<std::pair<int, int>> firstMet;  // (first occurrence, start in occ) per edge
  for (size_t i = 0; i < occ.size(); ++i)
    if (i == 0 || occ[i].key != occ[i - 1].key) firstMet.push_back({occ[i].seq, static_cast<int>(i)});
  std::sort(firstMet.begin(), firstMet.end());
  std::vector<std::array<int, 2>> surfaceEdges;
  surfaceEdges.reserve(firstMet.size());
  for (const auto& [seq, start] : firstMet)
    surfaceEdges.push_back({static_cast<int>(occ[start].key >> 32), static_cast<int>(occ[start].key & 0xffffffffu)});
  for (const auto& e : surfaceEdges)
    for (int v : e)
      if (p.vertexVariable[v] < 0) {
        p.vertexVariable[v] = static_cast<int>(p.variableVertex.size());
        p.variableVertex.push_back(v);
      }
  p.edges.reserve(surfaceEdges.size());
  p.edgeTriangles.reserve(occ.size());
  p.edgeTriangleStart.reserve(surfaceEdges.size() + 1);
  p.edgeTriangleStart.push_back(0);
  for (size_t e = 0; e < surfaceEdges.size(); ++e) {
    p.edges.push_back({p.vertexVariable[surfaceEdges[e][0]], p.vertexVariable[surfaceEdges[e][1]]});
    for (size_t i = static_cast<size_t>(firstMet[e].second); i < occ.size() && occ[i].key == occ[firstMet[e].second].key; ++i)
      p.edgeTriangles.push_back(occ[i].triangle);
    p.edgeTriangleStart.push_back(static_cast<int>(p.edgeTriangles.size()));
  }
  return p;
}

NormalFieldProblem prepareNormalField(const SeamedSurface& surface, const TriangleHeights& heights) {
  TRUESEAMS_ASSERT(heights.below.size() == surface.triangles.size() && heights.above.size() == surface.triangles.size(),
                   "one height range per surface triangle expected");
  std::vector<double> hmax(surface.triangles.size());
  for (size_t t = 0; t < hmax.size(); ++t) hmax[t] = std::max(heights.below[t], heights.above[t]);
  NormalFieldProblem p = prepareNormalField(surface, hmax);
  p.triangleBelow = heights.below;
  p.triangleAbove = heights.above;
  return p;
}

std::vector<SheetGap> problemSheetGaps(const NormalFieldProblem& problem, const SeamedSurface& surface,
                                       const std::vector<Vec3d>& reference, const SheetGapOptions& options) {
  if (problem.triangleBelow.empty()) return {};
  return facingSheetGaps(surface, reference, problem.triangleBelow, problem.triangleAbove, options);
}

std::vector<double> edgeAngleBounds(const NormalFieldProblem& problem, const SeamedSurface& surface,
                                    double angleFactor) {
  // Appendix A.2: θ_max = c·d/h_max per triangle (once, not once per edge), the most
  // restrictive over an edge's triangles.
  std::vector<double> triangleTheta(surface.triangles.size(), M_PI);
  for (size_t t = 0; t < surface.triangles.size(); ++t) {
    if (!(problem.triangleHMax[t] > 0)) continue;
    const auto& tri = surface.triangles[t];
    const double d = minimumAltitude(surface.points[tri[0]], surface.points[tri[1]], surface.points[tri[2]]);
    triangleTheta[t] = angleFactor * d / problem.triangleHMax[t];
  }
  std::vector<double> theta(problem.edges.size(), M_PI);
  for (size_t e = 0; e < problem.edges.size(); ++e) {
    for (int k = problem.edgeTriangleStart[e]; k < problem.edgeTriangleStart[e + 1]; ++k)
      theta[e] = std::min(theta[e], triangleTheta[problem.edgeTriangles[k]]);
    theta[e] = std::max(0.0, std::min(theta[e], M_PI));
  }
  return theta;
}

double worstAngleViolation(const NormalFieldProblem& problem, const SeamedSurface& surface,
                           const std::vector<Vec3d>& normals, double angleFactor) {
  const auto theta = edgeAngleBounds(problem, surface, angleFactor);
  double worst = -M_PI;
  for (size_t e = 0; e < problem.edges.size(); ++e) {
    const int a = problem.variableVertex[problem.edges[e][0]];
    const int b = problem.variableVertex[problem.edges[e][1]];
    worst = std::max(worst, angleBetween(normals[a], normals[b]) - theta[e]);
  }
  return worst;
}

NormalFieldResult solveNormalField(const NormalFieldProblem& problem, const SeamedSurface& surface,
                                   const NormalFieldOptions& options,
                                   const std::vector<Vec3d>& referenceIn,
                                   const std::vector<Vec3d>& initial) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::clock_t c0 = std::clock();
  NormalFieldResult r;
  TRUESEAMS_ASSERT(problem.vertexCount == int(surface.points.size()),
                   "normal field problem prepared for another surface");
  TRUESEAMS_ASSERT(options.angleFactor > 0 && options.tolerance > 0 && options.sheetGapTolerance > 0 && options.maxIterations >= 1 &&
                       options.stalledIterations >= 1,
                   "invalid NormalFieldOptions");
  const std::vector<Vec3d> reference =
      referenceIn.empty() ? averagedVertexNormals(surface) : referenceIn;
  TRUESEAMS_ASSERT(reference.size() == surface.points.size(), "one reference normal per vertex");
  TRUESEAMS_ASSERT(initial.empty() || initial.size() == surface.points.size(),
                   "one initial normal per vertex");
  r.normals = reference;
  r.constraints = static_cast<int>(problem.edges.size());
  r.unknowns = static_cast<int>(problem.variableVertex.size());

  const size_t n = problem.variableVertex.size();
  const size_t m = problem.edges.size();
  const auto theta = edgeAngleBounds(problem, surface, options.angleFactor);

  Field al;
  al.problem = &problem;
  al.reference.resize(n);
  for (size_t i = 0; i < n; ++i) al.reference[i] = reference[problem.variableVertex[i]];
  al.chord.resize(m);
  al.scale.resize(m);
  for (size_t e = 0; e < m; ++e) {
    al.chord[e] = 2 * std::sin(0.5 * theta[e]);
    al.scale[e] = 1.0 / (2 * std::max(al.chord[e], 1e-3));
  }
  al.unit.resize(n);
  al.inRegion.assign(n, 0);
  al.lambda.assign(m, 0.0);

  // Facing-sheet constraints (lift/sheet_gaps.h), on unknowns only: a vertex of no
  // constrained triangle supports no offset node.
  if (options.sheetGaps)
    for (const SheetGap& g : problemSheetGaps(problem, surface, reference, options.sheetGap)) {
      const int var = problem.vertexVariable[g.vertex];
      if (var < 0) continue;
      al.gapVar.push_back(var);
      al.gapDir.push_back(g.direction);
      al.gapBound.push_back(g.bound);
    }
  const size_t mg = al.gapVar.size();
  al.gapLambda.assign(mg, 0.0);
  r.sheetGaps = static_cast<int>(mg);
  auto gapViolation = [&](const std::vector<Vec3d>& unit, size_t g) {
    return std::asin(std::clamp(unit[al.gapVar[g]] | al.gapDir[g], -1.0, 1.0)) - std::asin(al.gapBound[g]);
  };

  // A facing-sheet bound counts as met within sheetGapTolerance; `worst` weighs its
  // violation so that both kinds meet at `tolerance`.
  const double gapWeight = options.tolerance / options.sheetGapTolerance;
  // Worst violations (radians; `worst` weighted), active count, and the unknowns of
  // violated constraints.
  struct Violations {
    double worst = 0, worstEdge = 0, worstGap = 0;
    int worstVar = -1;  // an unknown at the worst violation, -1 with none
    int active = 0, edges = 0, gaps = 0;
    std::vector<int> vars;
  };
  auto violations = [&](const std::vector<Vec3d>& unit) {
    Violations v;
    for (size_t e = 0; e < m; ++e) {
      const double x = angleBetween(unit[problem.edges[e][0]], unit[problem.edges[e][1]]) - theta[e];
      if (x > v.worst) v.worstVar = problem.edges[e][0];
      v.worst = std::max(v.worst, x);
      v.worstEdge = std::max(v.worstEdge, x);
      if (x >= -options.tolerance) ++v.active;
      if (x > options.tolerance) {
        ++v.edges;
        v.vars.push_back(problem.edges[e][0]);
        v.vars.push_back(problem.edges[e][1]);
      }
    }
    for (size_t g = 0; g < mg; ++g) {
      const double x = gapWeight * gapViolation(unit, g);
      if (x > v.worst) v.worstVar = al.gapVar[g];
      v.worst = std::max(v.worst, x);
      v.worstGap = std::max(v.worstGap, x / gapWeight);
      if (x >= -options.tolerance) ++v.active;
      if (x > options.tolerance) {
        ++v.gaps;
        v.vars.push_back(al.gapVar[g]);
      }
    }
    return v;
  };
  Violations ref = violations(al.reference);
  r.worstReferenceViolation = ref.worstEdge;
  r.violatedByReference = ref.edges;
  r.sheetGapsViolatedByReference = ref.gaps;

  for (size_t i = 0; i < n; ++i)
    al.unit[i] = initial.empty() ? al.reference[i] : initial[problem.variableVertex[i]];
  for (auto& u : al.unit) {
    const double l = u.norm();
    u = l > 0 ? u / l : Vec3d(0, 0, 1);
  }
  // A facing-sheet bound along N̄ itself (lift/sheet_gaps.h) has no tangential gradient at
  // N = N̄, where the field starts, and neither has the objective: a violated one there
  // would never move. Such a normal starts turned a little away (0.05 rad) along the
  // descent of its other bounds (away from the facing sheet), or along any tangent.
  for (size_t g0 = 0, g1 = 0; g0 < mg; g0 = g1) {  // a vertex's bounds are consecutive
    const int i = al.gapVar[g0];
    for (g1 = g0; g1 < mg && al.gapVar[g1] == i; ++g1) {}
    Vec3d& nv = al.unit[i];
    bool stuck = false;
    Vec3d t(0, 0, 0);
    for (size_t g = g0; g < g1; ++g) {
      const Vec3d tangential = al.gapDir[g] - (al.gapDir[g] | nv) * nv;
      stuck = stuck || (gapViolation(al.unit, g) > options.sheetGapTolerance && tangential.norm() <= 1e-6);
      t -= tangential;
    }
    if (!stuck) continue;
    if (t.norm() < 1e-9) {
      t = OpenMesh::cross(nv, std::abs(nv[0]) < 0.9 ? Vec3d(1, 0, 0) : Vec3d(0, 1, 0));
      t -= (t | nv) * nv;
    }
    nv = std::cos(0.05) * nv + std::sin(0.05) * (t / t.norm());
    nv /= nv.norm();
  }
  // Starting from N̄ itself (most frames of a smooth drape), the violations are N̄'s.
  Violations now = al.unit == al.reference ? std::move(ref) : violations(al.unit);

  // Unknown adjacency (through constrained edges), for growing regions ring by ring; not
  // needed where nothing is violated.
  std::vector<int> adjStart, adj;
  if (!now.vars.empty()) {
    adjStart.assign(n + 1, 0);
    adj.resize(2 * m);
    for (const auto& e : problem.edges) { ++adjStart[e[0] + 1]; ++adjStart[e[1] + 1]; }
    for (size_t i = 0; i < n; ++i) adjStart[i + 1] += adjStart[i];
    std::vector<int> fill(adjStart.begin(), adjStart.end() - 1);
    for (const auto& e : problem.edges) { adj[fill[e[0]]++] = e[1]; adj[fill[e[1]]++] = e[0]; }
  }

  // Penalty: starts moderate and grows only when the violation stalls. With facing-sheet
  // bounds it stops at 1e6: pressed between those and Eq. 9's edge bounds, a larger
  // penalty leaves L-BFGS no step to take (the flat-packed shirt at 5 mm triangles:
  // stalled at 0.002 rad for 400 iterations, 101 s; capped, 15 iterations, 15 s).
  const double rhoMax = mg > 0 ? 1e6 : 1e12;
  // 100 rather than 10: from 10 the first outer iterations, their L-BFGS budget spent, did
  // little a tenfold penalty would not redo (outer iterations 32 -> 25 on the 5 mm
  // sweatshirt, 28 -> 23, 29 -> 26, 29 -> 25 on the shirts, each objective Σ‖N − N̄‖² the
  // same or lower within 0.05 %, no crossing pairs left; from 1000: 23, its objective
  // 0.7 % higher).
  constexpr double kInitialPenalty = 100.0;
  // The augmented Lagrangian of one part, from its current normals; multipliers start at 0.
  auto solvePart = [&](Part& part) {
    for (int e : part.edges) al.lambda[e] = 0;
    for (int g : part.gaps) al.gapLambda[g] = 0;
    part.norm.assign(part.vars.size(), 1.0);
    part.localise();
    std::vector<double> x(3 * part.vars.size());
    for (size_t k = 0; k < part.vars.size(); ++k)
      for (int c = 0; c < 3; ++c) x[3 * k + c] = al.unit[part.vars[k]][c];
    auto partWorst = [&] {
      double w = 0;
      for (int e : part.edges)
        w = std::max(w, angleBetween(al.unit[problem.edges[e][0]], al.unit[problem.edges[e][1]]) - theta[e]);
      for (int g : part.gaps) w = std::max(w, gapWeight * gapViolation(al.unit, g));
      return w;
    };
    LbfgsHistory history;
    double historyRho = 0;
    LbfgsOptions lbfgs;
    lbfgs.history = options.lbfgsHistory;
    lbfgs.maxEvaluations = options.maxInnerEvaluations;
    part.rho = kInitialPenalty;
    double previous = partWorst(), best = previous;
    int stalledFor = 0, restarts = 0;
    for (int it = 0; it < options.maxIterations; ++it) {
      ++part.iterations;
      part.copyMultipliers();
      // The iteration before's correction pairs while the penalty stays: the multipliers'
      // step changes the objective little, and starting from their curvature instead of
      // a steepest-descent step took the 5 mm sweatshirt's field 43 -> 32 outer iterations
      // (objective Σ‖N − N̄‖² 2681.6 -> 2676.9); under a penalty ten times larger they are
      // a poor guess (kept then too, one run left 4 crossing pairs after layer separation).
      if (part.rho != historyRho) history.clear();
      historyRho = part.rho;
      // x holds the best point found; the outer loop decides whether it is good enough.
      minimizeLbfgs(static_cast<int>(x.size()), x.data(),
                    [&](const double* xs, double* grad) { return part.value(xs, grad); }, lbfgs, &history);
      part.normalise(x.data());
      for (size_t k = 0; k < part.vars.size(); ++k)
        for (int c = 0; c < 3; ++c) x[3 * k + c] = al.unit[part.vars[k]][c];  // keep ‖x‖ = 1
      for (int e : part.edges) al.lambda[e] = std::max(0.0, al.lambda[e] + part.rho * al.constraint(e));
      for (int g : part.gaps) al.gapLambda[g] = std::max(0.0, al.gapLambda[g] + part.rho * al.gapConstraint(g));
      const double worst = partWorst();
      if (worst <= options.tolerance) break;
      // At the penalty cap, facing-sheet and edge bounds can press a part into a corner
      // where the multipliers only swing (a side of the 5 mm sweatshirt: 0.014-0.045 rad
      // for 50 iterations). Three iterations there without a tenth of progress: the
      // multipliers and the penalty start again from where the normals are (once). There
      // the field then converged without growing the region: 115 -> 73 outer iterations
      // in all, 30 -> 22 s.
      stalledFor = part.rho >= rhoMax && worst > 0.9 * best ? stalledFor + 1 : 0;
      best = std::min(best, worst);
      // Stalled again after the restart: the bounds leave this part no field within
      // tolerance (1.5 mm fleece on the flat-packed sweatshirt, its sheets closer than its
      // seams' layers: every part swung between 0.04 and 0.12 rad for all 60 iterations, at
      // 4 s an iteration). Its normals stay as they are.
      if (restarts >= 1 && stalledFor >= options.stalledIterations) {
        part.stalled = true;
        break;
      }
      if (stalledFor >= 3 && restarts < 1) {
        ++restarts;
        stalledFor = 0;
        for (int e : part.edges) al.lambda[e] = 0;
        for (int g : part.gaps) al.gapLambda[g] = 0;
        part.rho = kInitialPenalty;
        history.clear();
        previous = best = worst;
        continue;
      }
      if (worst > 0.25 * previous) part.rho = std::min(part.rho * 10, rhoMax);
      previous = worst;
    }
  };

  // The objective is separable, so at the optimum every normal that no active constraint
  // touches is exactly N̄: solving only around the violated constraints, and growing the
  // region while violations remain at or beyond its border, gives the same field as solving
  // all unknowns at once, at the cost of the region only. The region's connected parts
  // share no constraint, so each is solved on its own (side by side, each to its own
  // convergence), and a part that did not grow is not solved again: its normals and the
  // fixed ones around it are as it left them.
  std::vector<int> regionVars;
  std::vector<char> added(n, 0);  // joined the region in the current growth
  size_t partsSolved = 0;
  int rings = options.regionRings;

  std::vector<int> grow = now.vars;  // unknowns to grow the region around
  double bestWorst = std::numeric_limits<double>::infinity();  // over the growths so far
  for (int growth = 0; growth < 30 && !grow.empty(); ++growth) {
    std::vector<int> newVars;
    if (rings <= 0) {
      for (size_t i = 0; i < n; ++i)
        if (!al.inRegion[i]) newVars.push_back(int(i));
    } else {
      std::vector<int> frontier = grow;
      std::vector<char> seen(n, 0);
      for (int v : frontier) seen[v] = 1;
      for (int ring = 0; ring <= rings; ++ring) {
        std::vector<int> next;
        for (int v : frontier) {
          if (!al.inRegion[v] && !added[v]) { added[v] = 1; newVars.push_back(v); }
          if (ring == rings) continue;
          for (int k = adjStart[v]; k < adjStart[v + 1]; ++k)
            if (!seen[adj[k]]) { seen[adj[k]] = 1; next.push_back(adj[k]); }
        }
        frontier.swap(next);
      }
      rings *= 2;
    }
    if (newVars.empty()) break;  // nothing left to grow into: not converged
    for (int v : newVars) { al.inRegion[v] = 1; added[v] = 1; regionVars.push_back(v); }

    // Connected parts of the region (union-find over edges with both ends in it); the
    // parts to solve are those that took in new unknowns.
    std::vector<int> parent(n);
    for (int v : regionVars) parent[v] = v;
    auto find = [&](int v) {
      while (parent[v] != v) v = parent[v] = parent[parent[v]];
      return v;
    };
    for (size_t e = 0; e < m; ++e) {
      const int a = problem.edges[e][0], b = problem.edges[e][1];
      if (!al.inRegion[a] || !al.inRegion[b]) continue;
      const int ra = find(a), rb = find(b);
      if (ra != rb) parent[std::max(ra, rb)] = std::min(ra, rb);
    }
    std::vector<int> partOf(n, -1);  // by root, then by unknown
    std::vector<Part> parts;
    std::vector<int> sorted = regionVars;
    std::sort(sorted.begin(), sorted.end());
    for (int v : sorted) {
      const int root = find(v);
      if (added[v] && partOf[root] < 0) {
        partOf[root] = static_cast<int>(parts.size());
        parts.emplace_back();
        parts.back().field = &al;
      }
    }
    for (int v : sorted) {
      const int p = partOf[find(v)];
      if (p >= 0) parts[p].vars.push_back(v);
    }
    for (size_t e = 0; e < m; ++e) {
      const int a = problem.edges[e][0], b = problem.edges[e][1];
      const int pa = al.inRegion[a] ? partOf[find(a)] : -1;
      const int pb = al.inRegion[b] ? partOf[find(b)] : -1;
      if (pa >= 0 || pb >= 0) parts[pa >= 0 ? pa : pb].edges.push_back(int(e));
    }
    for (size_t g = 0; g < mg; ++g)
      if (al.inRegion[al.gapVar[g]]) {
        const int p = partOf[find(al.gapVar[g])];
        if (p >= 0) parts[p].gaps.push_back(int(g));
      }
    for (int v : newVars) added[v] = 0;

    // Largest parts first, so that a big one does not start last.
    std::vector<size_t> order(parts.size());
    for (size_t k = 0; k < order.size(); ++k) order[k] = k;
    std::stable_sort(order.begin(), order.end(),
                     [&](size_t x, size_t y) { return parts[x].vars.size() > parts[y].vars.size(); });
    parallelFor(
        parts.size(), options.threads, [&](size_t k) { solvePart(parts[order[k]]); },
        [&](size_t done) { reportProgress(options.onProgress, "normal field", partsSolved + done, 0); });
    partsSolved += parts.size();
    r.parts += static_cast<int>(parts.size());
    for (const Part& part : parts) {
      r.iterations += part.iterations;
      r.evaluations += part.evaluations;
    }

    now = violations(al.unit);
    // Growing helps a part that fixed normals at its border hold back; one that stalled
    // within has no field to find, and a wider region costs more each time (the fleece
    // sweatshirt grew five more times, 232 s in all, to end worse than after its first
    // solve). Every part stalled and no tenth better than before: stop.
    const double worst = std::max(now.worstEdge, now.worstGap);
    const bool allStalled = std::all_of(parts.begin(), parts.end(), [](const Part& p) { return p.stalled; });
    if (allStalled && !(worst < 0.9 * bestWorst)) {
      r.stalled = true;
      break;
    }
    bestWorst = std::min(bestWorst, worst);
    // Grow around violations, and around active constraints that reach a fixed normal:
    // that normal would move at the global optimum.
    grow = now.vars;
    for (size_t e = 0; e < m; ++e) {
      const auto& ed = problem.edges[e];
      if (al.lambda[e] > 0 && al.inRegion[ed[0]] != al.inRegion[ed[1]]) {
        grow.push_back(ed[0]);
        grow.push_back(ed[1]);
      }
    }
  }
  r.regionUnknowns = static_cast<int>(regionVars.size());
  // `now` holds the violations of the field as it ends (measured after the last solve).
  r.worstViolation = now.worstEdge;
  r.worstSheetGapViolation = now.worstGap;
  r.activeConstraints = now.active;
  if (now.worstVar >= 0) r.worstAt = surface.points[problem.variableVertex[now.worstVar]];
  for (size_t i = 0; i < n; ++i) r.normals[problem.variableVertex[i]] = al.unit[i];
  if (r.worstViolation > options.tolerance)
    r.status = Status::failure(ExitCode::NotConverged,
                               "normal field: worst constraint violation " +
                                   std::to_string(r.worstViolation) + " rad > tolerance " +
                                   std::to_string(options.tolerance) + " rad after " +
                                   std::to_string(r.iterations) + " iterations");
  else if (r.worstSheetGapViolation > options.sheetGapTolerance)
    r.status = Status::failure(ExitCode::NotConverged,
                               "normal field: worst facing-sheet violation " + std::to_string(r.worstSheetGapViolation) +
                                   " rad > tolerance " + std::to_string(options.sheetGapTolerance) + " rad after " +
                                   std::to_string(r.iterations) + " iterations");
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.cpuSeconds = double(std::clock() - c0) / CLOCKS_PER_SEC;
  return r;
}

}  // namespace lift
}  // namespace trueseams
