#include "trueseams/util/lbfgs.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "trueseams/util/error.h"

namespace trueseams {

namespace {

/// Σ f(i) over [0, n) with four accumulators (independent addition chains, summed in a fixed
/// order: the same bits on every run). f may also write: the vector passes below fuse an
/// update with the next dot product, since on a few hundred thousand unknowns every pass
/// over a vector costs about as much as the arithmetic in it.
template <class F>
double sum4(int n, F&& f) {
  double a0 = 0, a1 = 0, a2 = 0, a3 = 0;
  int i = 0;
  for (; i + 3 < n; i += 4) {
    a0 += f(i);
    a1 += f(i + 1);
    a2 += f(i + 2);
    a3 += f(i + 3);
  }
  for (; i < n; ++i) a0 += f(i);
  return (a0 + a1) + (a2 + a3);
}

}  // namespace

LbfgsResult minimizeLbfgs(int n, double* xData, const std::function<double(const double*, double*)>& f,
                          const LbfgsOptions& o, LbfgsHistory* history) {
  TRUESEAMS_ASSERT(n >= 1 && o.history >= 1 && o.maxEvaluations >= 1 && o.ftolRel >= 0 && o.xtolRel >= 0 &&
                       o.armijo > 0 && o.armijo < o.curvature && o.curvature < 1,
                   "invalid LbfgsOptions");
  LbfgsResult r;
  const size_t un = static_cast<size_t>(n);
  std::vector<double> x(xData, xData + un), g(un), d(un), xt(un), gt(un), q(un);
  const int m = o.history;
  LbfgsHistory local;
  LbfgsHistory& h = history ? *history : local;
  if (h.n != n || static_cast<int>(h.s.size()) != m) {
    h.n = n;
    h.s.assign(m, std::vector<double>(un));
    h.y.assign(m, std::vector<double>(un));
    h.rho.assign(m, 0.0);
    h.stored = 0;
    h.newest = -1;
    h.gamma = 0;
  }
  std::vector<std::vector<double>>& s = h.s;
  std::vector<std::vector<double>>& y = h.y;
  std::vector<double>& rho = h.rho;
  std::vector<double> alpha(m);
  int& stored = h.stored;
  int& newest = h.newest;  // circular: pairs newest, newest-1, ... (mod m)
  auto pair = [&](int k) { return (newest - k + m) % m; };  // k-th newest pair

  double fx = f(x.data(), g.data());
  ++r.evaluations;
  r.value = fx;
  TRUESEAMS_ASSERT(std::isfinite(fx), "L-BFGS: objective not finite at the start");
  double& gamma = h.gamma;  // H0 = γ I, γ = sᵀy / yᵀy of the newest pair
  while (true) {
    // Two-loop recursion (Nocedal & Wright, Alg. 7.4): d = −H g, each update fused with the
    // next dot product.
    double gg = 0, dot = 0;
    {
      const double* sk = stored > 0 ? s[pair(0)].data() : g.data();
      for (size_t i = 0; i < un; ++i) {
        q[i] = g[i];
        gg += g[i] * g[i];
        dot += sk[i] * g[i];
      }
    }
    if (gg == 0) { r.stop = LbfgsResult::Stop::ZeroGradient; break; }
    if (r.evaluations >= o.maxEvaluations) { r.stop = LbfgsResult::Stop::MaxEvaluations; break; }
    double gd = 0;
    if (stored == 0) {
      gd = -sum4(n, [&](int i) { d[i] = -g[i]; return g[i] * g[i]; });
    } else {
      for (int k = 0; k < stored; ++k) {  // newest to oldest: α = ρ sᵀq, q −= α y
        const int i0 = pair(k);
        alpha[i0] = rho[i0] * dot;
        const double a = alpha[i0];
        const double* yk = y[i0].data();
        if (k + 1 < stored) {
          const double* sn = s[pair(k + 1)].data();
          dot = sum4(n, [&](int i) { q[i] -= a * yk[i]; return sn[i] * q[i]; });
        } else {  // then q *= γ, and the oldest pair's yᵀq
          const double* yo = yk;
          dot = sum4(n, [&](int i) { q[i] = gamma * (q[i] - a * yk[i]); return yo[i] * q[i]; });
        }
      }
      for (int k = stored - 1; k >= 0; --k) {  // oldest to newest: β = ρ yᵀq, q += (α − β) s
        const int i0 = pair(k);
        const double c = alpha[i0] - rho[i0] * dot;
        const double* sk = s[i0].data();
        if (k > 0) {
          const double* yn = y[pair(k - 1)].data();
          dot = sum4(n, [&](int i) { q[i] += c * sk[i]; return yn[i] * q[i]; });
        } else {  // the direction itself, and gᵀd
          gd = sum4(n, [&](int i) { d[i] = -(q[i] + c * sk[i]); return g[i] * d[i]; });
        }
      }
      if (!(gd < 0)) {  // not a descent direction (rounding in the pairs): start over from −g
        stored = 0;
        gd = -sum4(n, [&](int i) { d[i] = -g[i]; return g[i] * g[i]; });
      }
    }
    double t = stored > 0 ? 1.0 : 1.0 / std::sqrt(gg);
    const double t0 = t;

    // Weak Wolfe line search: bracket [lo, hi], double while the curvature condition fails
    // without an upper end, bisect once there is one.
    double lo = 0, hi = std::numeric_limits<double>::infinity();
    bool accepted = false, budget = false;
    double ft = fx;
    while (true) {
      for (size_t i = 0; i < un; ++i) xt[i] = x[i] + t * d[i];
      ft = f(xt.data(), gt.data());
      ++r.evaluations;
      const bool armijoHolds = std::isfinite(ft) && ft <= fx + o.armijo * t * gd;
      if (!armijoHolds) {
        hi = t;
      } else if (sum4(n, [&](int i) { return gt[i] * d[i]; }) < o.curvature * gd) {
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
      // Relative to the first trial: a start whose first step is 1/‖g‖ long (a steep one)
      // bisects as far below it as any other.
      if (!std::isinf(hi) && hi - lo <= 1e-16 * std::max(t0, hi)) break;
    }
    if (!accepted) {
      r.stop = budget ? LbfgsResult::Stop::MaxEvaluations : LbfgsResult::Stop::LineSearchFailed;
      break;
    }
    ++r.iterations;
    // New correction pair (skipped when the curvature is not positive, as after a budget cut),
    // with the step's length and the new point's norm, in one pass.
    const int next = (newest + 1) % m;
    double sy = 0, yy = 0, ss = 0, xx = 0;
    {
      double* sn = s[next].data();
      double* yn = y[next].data();
      for (size_t i = 0; i < un; ++i) {
        sn[i] = xt[i] - x[i];
        yn[i] = gt[i] - g[i];
        sy += sn[i] * yn[i];
        yy += yn[i] * yn[i];
        ss += sn[i] * sn[i];
        xx += xt[i] * xt[i];
      }
    }
    // Positive curvature, as a cosine (sᵀy against ‖s‖‖y‖): a test against yᵀy alone would
    // reject every pair of a steep objective, whose sᵀy / yᵀy = 1 / curvature is tiny.
    if (sy > 1e-16 * std::sqrt(ss * yy) && yy > 0) {
      rho[next] = 1.0 / sy;
      gamma = sy / yy;
      newest = next;
      stored = std::min(stored + 1, m);
    } else if (stored == m) {
      --stored;  // the slot written was the oldest pair's
    }
    const double fPrev = fx;
    x.swap(xt);
    g.swap(gt);
    fx = ft;
    r.value = fx;
    if (budget) { r.stop = LbfgsResult::Stop::MaxEvaluations; break; }
    if (fPrev - fx <= o.ftolRel * 0.5 * (std::abs(fPrev) + std::abs(fx))) {
      r.stop = LbfgsResult::Stop::FunctionTolerance;
      break;
    }
    if (std::sqrt(ss) <= o.xtolRel * std::sqrt(xx)) { r.stop = LbfgsResult::Stop::StepTolerance; break; }
  }
  std::copy(x.begin(), x.end(), xData);
  return r;
}

}  // namespace trueseams
