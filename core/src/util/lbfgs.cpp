#include "trueseams/util/lbfgs.h"

#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <vector>

#include "trueseams/util/error.h"

namespace trueseams {

namespace {
using Vec = Eigen::VectorXd;
using Map = Eigen::Map<Vec>;
}  // namespace

LbfgsResult minimizeLbfgs(int n, double* xData, const std::function<double(const double*, double*)>& f,
                          const LbfgsOptions& o) {
  TRUESEAMS_ASSERT(n >= 1 && o.history >= 1 && o.maxEvaluations >= 1 && o.ftolRel >= 0 && o.xtolRel >= 0 &&
                       o.armijo > 0 && o.armijo < o.curvature && o.curvature < 1,
                   "invalid LbfgsOptions");
  LbfgsResult r;
  Map x(xData, n);
  Vec g(n), d(n), xt(n), gt(n), q(n);
  const int m = o.history;
  std::vector<Vec> s(m, Vec(n)), y(m, Vec(n));
  std::vector<double> rho(m), alpha(m);
  int stored = 0, newest = -1;  // circular: pairs newest, newest-1, ... (mod m)

  double fx = f(x.data(), g.data());
  ++r.evaluations;
  r.value = fx;
  TRUESEAMS_ASSERT(std::isfinite(fx), "L-BFGS: objective not finite at the start");
  double gamma = 0;  // H0 = γ I; 0 until the first pair: then the first step is 1/‖g‖ long
  while (true) {
    if (g.squaredNorm() == 0) { r.stop = LbfgsResult::Stop::ZeroGradient; break; }
    if (r.evaluations >= o.maxEvaluations) { r.stop = LbfgsResult::Stop::MaxEvaluations; break; }
    // Two-loop recursion: d = −H g.
    q = g;
    for (int k = 0; k < stored; ++k) {
      const int i = (newest - k + m) % m;
      alpha[i] = rho[i] * s[i].dot(q);
      q -= alpha[i] * y[i];
    }
    if (stored > 0) q *= gamma;
    for (int k = stored - 1; k >= 0; --k) {
      const int i = (newest - k + m) % m;
      const double beta = rho[i] * y[i].dot(q);
      q += (alpha[i] - beta) * s[i];
    }
    d = -q;
    double gd = g.dot(d);
    if (!(gd < 0)) {  // not a descent direction (rounding in the pairs): start over from −g
      stored = 0;
      d = -g;
      gd = -g.squaredNorm();
    }
    double t = stored > 0 ? 1.0 : 1.0 / std::sqrt(g.squaredNorm());

    // Weak Wolfe line search: bracket [lo, hi], double while the curvature condition fails
    // without an upper end, bisect once there is one.
    double lo = 0, hi = std::numeric_limits<double>::infinity();
    bool accepted = false, budget = false;
    double ft = fx;
    while (true) {
      xt = x + t * d;
      ft = f(xt.data(), gt.data());
      ++r.evaluations;
      const bool armijoHolds = std::isfinite(ft) && ft <= fx + o.armijo * t * gd;
      if (!armijoHolds) {
        hi = t;
      } else if (gt.dot(d) < o.curvature * gd) {
        lo = t;
      } else {
        accepted = true;
        break;
      }
      if (r.evaluations >= o.maxEvaluations) {
        // Out of budget: a trial that lowers f is still a better point to return.
        accepted = std::isfinite(ft) && ft < fx;
        budget = true;
        break;
      }
      t = std::isinf(hi) ? 2 * t : 0.5 * (lo + hi);
      if (!std::isinf(hi) && hi - lo <= 1e-16 * std::max(1.0, hi)) break;
    }
    if (!accepted) {
      r.stop = budget ? LbfgsResult::Stop::MaxEvaluations : LbfgsResult::Stop::LineSearchFailed;
      break;
    }
    ++r.iterations;
    // New correction pair (skipped when the curvature is not positive, as after a budget cut).
    const int next = (newest + 1) % m;
    s[next] = xt - x;
    y[next] = gt - g;
    const double sy = s[next].dot(y[next]), yy = y[next].squaredNorm();
    if (sy > 1e-16 * yy && yy > 0) {
      rho[next] = 1.0 / sy;
      gamma = sy / yy;
      newest = next;
      stored = std::min(stored + 1, m);
    }
    const double step = (xt - x).norm();
    const double fPrev = fx;
    x = xt;
    g.swap(gt);
    fx = ft;
    r.value = fx;
    if (budget) { r.stop = LbfgsResult::Stop::MaxEvaluations; break; }
    if (fPrev - fx <= o.ftolRel * 0.5 * (std::abs(fPrev) + std::abs(fx))) {
      r.stop = LbfgsResult::Stop::FunctionTolerance;
      break;
    }
    if (step <= o.xtolRel * x.norm()) { r.stop = LbfgsResult::Stop::StepTolerance; break; }
  }
  return r;
}

}  // namespace trueseams
