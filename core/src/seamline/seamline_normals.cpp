#include "trueseams/seamline/seamline_normals.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <nlopt.hpp>

#include "trueseams/util/error.h"

namespace trueseams {
namespace seamline {

namespace {

double wrapAngle(double a) {
  a = std::fmod(a + M_PI, 2 * M_PI);
  if (a < 0) a += 2 * M_PI;
  return a - M_PI;
}

/// The augmented Lagrangian of one chunk (a chain of angles, closed or open).
struct ChainProblem {
  std::vector<double> ref;    // unwrapped φ̄ (the pinned angle where pinned)
  std::vector<char> fixed;    // pinned: kept at ref (zero gradient, so L-BFGS never moves it)
  std::vector<double> theta;  // bound per pair (i, i+1); closed: the last pair is (n-1, 0)
  bool closed = false;
  double winding = 0;         // added to φ_0 in the closing pair (±2π)
  std::vector<double> lambda; // 2 per pair: (+) and (−)
  double rho = 10;
  int evaluations = 0;

  int pairs() const { return static_cast<int>(theta.size()); }
  double diff(const double* x, int j) const {
    const int n = static_cast<int>(ref.size());
    const int a = j, b = (j + 1) % n;
    return x[b] + (closed && j == n - 1 ? winding : 0.0) - x[a];
  }
  double value(const double* x, double* g) {
    ++evaluations;
    const int n = static_cast<int>(ref.size());
    double f = 0;
    for (int i = 0; i < n; ++i) {
      const double d = x[i] - ref[i];
      f += 2 - 2 * std::cos(d);
      if (g) g[i] = fixed[i] ? 0.0 : 2 * std::sin(d);
    }
    auto addGrad = [&](int i, double v) {
      if (!fixed[i]) g[i] += v;
    };
    for (int j = 0; j < pairs(); ++j) {
      const double dj = diff(x, j);
      const int a = j, b = (j + 1) % n;
      for (int sgn = 0; sgn < 2; ++sgn) {
        const double gj = (sgn == 0 ? dj : -dj) - theta[j];
        const double s = lambda[2 * j + sgn] + rho * gj;
        if (s <= 0) continue;
        f += 0.5 * s * s / rho;
        if (g) {
          const double ds = sgn == 0 ? s : -s;
          addGrad(b, ds);
          addGrad(a, -ds);
        }
      }
    }
    return f;
  }
  double worst(const double* x, int* where) const {
    double w = -std::numeric_limits<double>::infinity();
    for (int j = 0; j < pairs(); ++j) {
      const double v = std::abs(diff(x, j)) - theta[j];
      if (v > w) {
        w = v;
        if (where) *where = j;
      }
    }
    return w;
  }
};

double callback(unsigned, const double* x, double* g, void* data) {
  return static_cast<ChainProblem*>(data)->value(x, g);
}

Vec2d segmentNormal(const Vec2d& a, const Vec2d& b) {
  const Vec2d d = b - a;
  const double l = d.norm();
  return l > 0 ? Vec2d(d[1], -d[0]) / l : Vec2d(0, 0);
}

}  // namespace

std::vector<Vec2d> averagedNormals(const SeamlineSide& side) {
  std::vector<Vec2d> n(side.points.size(), Vec2d(0, 0));
  for (int k = 0; k < side.segments(); ++k) {
    const int v = side.segmentStart[k];
    const Vec2d sn = segmentNormal(side.points[v], side.points[v + 1]);
    n[v] += sn;
    n[v + 1] += sn;
  }
  if (side.closed && side.points.size() > 2) {
    // The closing vertex is the first one repeated: both get the sum of their segments.
    const Vec2d s = n.front() + n.back();
    n.front() = n.back() = s;
  }
  for (size_t i = 0; i < n.size(); ++i) {
    const double l = n[i].norm();
    if (l > 1e-12) {
      n[i] /= l;
    } else {
      // A cusp (segments doubling back) or a zero-length run: borrow a neighbour's.
      n[i] = i > 0 ? n[i - 1] : Vec2d(0, -1);
    }
  }
  return n;
}

NormalResult optimizeSeamlineNormals(SeamlineSide& side, double captureDistance, const NormalOptions& options) {
  TRUESEAMS_ASSERT(options.angleFactor > 0 && options.tolerance > 0 && options.maxIterations >= 1,
                   "invalid seamline NormalOptions");
  TRUESEAMS_ASSERT(captureDistance > 0, "seamline capture distance must be > 0");
  NormalResult r;
  r.angleFactor = options.angleFactor;
  const std::vector<Vec2d> reference = averagedNormals(side);
  std::vector<Vec2d> result = reference;
  for (size_t c = 0; c + 1 < side.chunkStart.size(); ++c) {
    const int firstVertex = side.segmentStart[side.chunkStart[c]];
    const int lastVertex = side.segmentStart[side.chunkStart[c + 1] - 1] + 1;
    const bool closed = side.closed && side.chunkStart.size() == 2;
    const int n = lastVertex - firstVertex + 1 - (closed ? 1 : 0);
    ChainProblem p;
    p.closed = closed;
    p.ref.resize(n);
    p.fixed.assign(n, 0);
    double prev = 0;
    for (int i = 0; i < n; ++i) {
      const Vec2d& pin = side.pinned[firstVertex + i];
      const bool pinnedHere = pin.sqrnorm() > 0;
      const Vec2d& nr = pinnedHere ? pin : reference[firstVertex + i];
      const double a = std::atan2(nr[1], nr[0]);
      p.ref[i] = i == 0 ? a : prev + wrapAngle(a - prev);
      p.fixed[i] = pinnedHere ? 1 : 0;
      prev = p.ref[i];
    }
    for (int i = 0; i + 1 < n + (closed ? 1 : 0); ++i) {
      const int v = firstVertex + i;
      const double d = (side.points[v + 1] - side.points[v]).norm();
      // Eq. 10: θ_max = 0.5 d / μ_max.
      p.theta.push_back(std::isfinite(captureDistance) ? options.angleFactor * d / captureDistance : 0.0);
    }
    if (closed) {
      const double a0 = std::atan2(reference[firstVertex][1], reference[firstVertex][0]);
      const double end = prev + wrapAngle(a0 - prev);  // φ̄_0 reached again after the loop
      p.winding = std::round((end - p.ref[0]) / (2 * M_PI)) * 2 * M_PI;
      double length = 0;
      for (int i = 0; i < n; ++i) length += (side.points[firstVertex + i + 1] - side.points[firstVertex + i]).norm();
      // The factor whose budget Σ θ_max is exactly the winding. A loop cannot turn its
      // normals less than it turns itself: where Eq. 10's 0.5 leaves too little, the side
      // turns them faster, up to closedAngleFactor; A.1 keeps its capture lines from
      // crossing within μ_max for any factor below 1 (a circle of radius μ_max is 1).
      const double need = std::isfinite(captureDistance) && length > 0 ? std::abs(p.winding) * captureDistance / length
                                                                        : (p.winding != 0 ? HUGE_VAL : 0.0);
      if (need > options.angleFactor * (1 - 1e-9)) {
        if (!(need < options.closedAngleFactor)) {
          char msg[320];
          std::snprintf(msg, sizeof msg,
                        "closed seamline of %.4g mm is too short for its capture distance of %.4g mm: capture lines "
                        "would cross (Eq. 10 needs a loop of at least %.4g mm; %.4g mm with the factor %.3g a closed "
                        "side may turn at)",
                        side.length(), captureDistance, 4 * M_PI * captureDistance / (2 * options.angleFactor),
                        2 * M_PI * captureDistance / options.closedAngleFactor, options.closedAngleFactor);
          r.status = Status::failure(ExitCode::BadInput, msg);
          r.worstVertex = firstVertex;
          side.normals = std::move(result);  // the chunks before, optimised; this one's N̄
          return r;
        }
        // A fifth more than the winding takes, so that the normals need not turn evenly.
        const double factor = std::min(options.closedAngleFactor, 1.2 * need);
        for (double& t : p.theta) t *= factor / options.angleFactor;
        r.angleFactor = std::max(r.angleFactor, factor);
      }
    }
    p.lambda.assign(2 * p.theta.size(), 0.0);
    r.constraints += p.pairs();
    std::vector<double> x = p.ref;
    int where = -1;
    double refWorst = p.pairs() > 0 ? p.worst(x.data(), &where) : 0;
    for (int j = 0; j < p.pairs(); ++j)
      if (std::abs(p.diff(x.data(), j)) - p.theta[j] > options.tolerance) ++r.violatedByReference;
    r.worstReferenceViolation = std::max(r.worstReferenceViolation, std::max(0.0, refWorst));
    if (refWorst > options.tolerance) {
      nlopt::opt opt(nlopt::LD_LBFGS, static_cast<unsigned>(n));
      opt.set_min_objective(callback, &p);
      opt.set_maxeval(options.maxInnerEvaluations);
      opt.set_vector_storage(10);
      opt.set_ftol_rel(1e-14);
      opt.set_xtol_rel(1e-12);
      double previous = refWorst;
      for (int it = 0; it < options.maxIterations; ++it) {
        ++r.iterations;
        double f = 0;
        try {
          opt.optimize(x, f);
        } catch (const nlopt::roundoff_limited&) {
          // x holds the best point found; the outer loop judges it.
        } catch (const std::runtime_error&) {
        }
        for (int j = 0; j < p.pairs(); ++j) {
          const double dj = p.diff(x.data(), j);
          p.lambda[2 * j] = std::max(0.0, p.lambda[2 * j] + p.rho * (dj - p.theta[j]));
          p.lambda[2 * j + 1] = std::max(0.0, p.lambda[2 * j + 1] + p.rho * (-dj - p.theta[j]));
        }
        const double w = p.worst(x.data(), &where);
        if (w <= options.tolerance) break;
        if (w > 0.25 * previous) p.rho = std::min(p.rho * 10, 1e12);
        previous = w;
      }
    }
    r.evaluations += p.evaluations;
    const double w = p.pairs() > 0 ? p.worst(x.data(), &where) : 0;
    if (w > r.worstViolation) {
      r.worstViolation = w;
      r.worstVertex = firstVertex + where;
    }
    for (int i = 0; i < n; ++i) {
      result[firstVertex + i] = Vec2d(std::cos(x[i]), std::sin(x[i]));
      const Vec2d& nr = reference[firstVertex + i];
      r.maxDeviation = std::max(r.maxDeviation, std::abs(wrapAngle(x[i] - std::atan2(nr[1], nr[0]))));
    }
    if (closed) result[lastVertex] = result[firstVertex];
  }
  r.worstViolation = std::max(0.0, r.worstViolation);
  if (r.worstViolation > options.tolerance) {
    char msg[200];
    std::snprintf(msg, sizeof msg, "seamline normals: worst constraint violated by %.3g rad after %d iterations",
                  r.worstViolation, r.iterations);
    r.status = Status::failure(ExitCode::NotConverged, msg);
  }
  side.normals = std::move(result);
  return r;
}

}  // namespace seamline
}  // namespace trueseams
