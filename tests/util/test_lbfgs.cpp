#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "trueseams/util/lbfgs.h"

using namespace trueseams;

namespace {

/// The extended Rosenbrock function (pairs (x_{2i}, x_{2i+1})), minimum 0 at all ones,
/// scaled by `s` (the minimiser does not move with s).
double rosenbrock(int n, const double* x, double* g, double s) {
  double f = 0;
  for (int i = 0; i + 1 < n; i += 2) {
    const double a = 1 - x[i], b = x[i + 1] - x[i] * x[i];
    f += s * (a * a + 100 * b * b);
    g[i] = s * (-2 * a - 400 * x[i] * b);
    g[i + 1] = s * 200 * b;
  }
  return f;
}

}  // namespace

TEST_CASE("L-BFGS finds the minimum of the extended Rosenbrock function, whatever the objective's scale", "[util]") {
  const int n = 100;
  for (double s : {1e-3, 1.0, 1e3}) {
    INFO("objective scaled by " << s);
    std::vector<double> x(n);
    for (int i = 0; i < n; ++i) x[i] = i % 2 ? 1.0 : -1.2;  // the classic start
    LbfgsOptions o;
    o.maxEvaluations = 2000;
    o.ftolRel = 0;
    o.xtolRel = 0;
    const LbfgsResult r = minimizeLbfgs(n, x.data(), [&](const double* p, double* g) { return rosenbrock(n, p, g, s); }, o);
    CHECK(r.evaluations <= o.maxEvaluations);
    CHECK(r.value <= 1e-16 * s * n);
    for (double v : x) CHECK(std::abs(v - 1) < 1e-6);
  }
}

TEST_CASE("L-BFGS within its budget: never more evaluations than allowed, never a worse point than the start", "[util]") {
  // An ill-conditioned quadratic (condition number 1e6) that a few evaluations cannot solve.
  const int n = 50;
  auto f = [&](const double* x, double* g) {
    double v = 0;
    for (int i = 0; i < n; ++i) {
      const double w = std::pow(1e6, double(i) / (n - 1));
      v += 0.5 * w * (x[i] - 1) * (x[i] - 1);
      g[i] = w * (x[i] - 1);
    }
    return v;
  };
  std::vector<double> g(n);
  for (int budget : {1, 2, 5, 17, 60}) {
    INFO("budget " << budget);
    std::vector<double> x(n, 0.0);
    const double start = f(x.data(), g.data());
    LbfgsOptions o;
    o.maxEvaluations = budget;
    int calls = 0;
    const LbfgsResult r = minimizeLbfgs(n, x.data(), [&](const double* p, double* gr) { ++calls; return f(p, gr); }, o);
    CHECK(calls == r.evaluations);
    CHECK(r.evaluations <= budget);
    CHECK(r.value <= start);
    CHECK(f(x.data(), g.data()) == Approx(r.value));  // x is the point whose value is returned
    if (budget > 1) CHECK(r.value < start);
  }
}

TEST_CASE("L-BFGS descends a steep objective as it descends a shallow one", "[util]") {
  // f = s·(x − 1)² with s = 1e30: the first trial step is 1/|f'| (2e-37 from x = 1e6, where
  // that step is too short; 2e-30 from x = 1.3, where it overshoots and is bisected), and
  // every correction pair has sᵀy / yᵀy = 1 / (2s), far below any absolute tolerance.
  auto f = [](const double* x, double* g) {
    g[0] = 2e30 * (x[0] - 1);
    return 1e30 * (x[0] - 1) * (x[0] - 1);
  };
  for (double start : {1e6, 1.3}) {
    INFO("from " << start);
    std::vector<double> x{start};
    LbfgsOptions o;
    o.maxEvaluations = 200;
    const LbfgsResult r = minimizeLbfgs(1, x.data(), f, o);
    CHECK(r.stop != LbfgsResult::Stop::LineSearchFailed);
    CHECK(r.evaluations < 60);
    CHECK(std::abs(x[0] - 1) < 1e-9);
  }
}

TEST_CASE("L-BFGS stops at once on a zero gradient and leaves x alone", "[util]") {
  std::vector<double> x{2.0, -3.0};
  const LbfgsResult r = minimizeLbfgs(2, x.data(), [](const double*, double* g) { g[0] = g[1] = 0; return 5.0; });
  CHECK(r.stop == LbfgsResult::Stop::ZeroGradient);
  CHECK(r.evaluations == 1);
  CHECK(x[0] == 2.0);
  CHECK(x[1] == -3.0);
}

TEST_CASE("L-BFGS goes on from a kept history further than from a fresh start, and ignores one made for other unknowns", "[util]") {
  // The ill-conditioned quadratic again (condition number 1e6), its centre moved a little
  // between two runs of 25 evaluations each (an augmented Lagrangian's next outer
  // iteration: the multipliers move, the curvature stays), at three scales.
  const int n = 50;
  for (double s : {1e-3, 1.0, 1e3}) {
    INFO("objective scaled by " << s);
    auto objective = [&](double centre, int size) {
      return [=](const double* x, double* g) {
        double v = 0;
        for (int i = 0; i < size; ++i) {
          const double w = s * std::pow(1e6, double(i) / (size - 1));
          v += 0.5 * w * (x[i] - centre) * (x[i] - centre);
          g[i] = w * (x[i] - centre);
        }
        return v;
      };
    };
    LbfgsOptions o;
    o.maxEvaluations = 25;
    o.ftolRel = 0;
    o.xtolRel = 0;
    std::vector<double> first(n, 0.0);
    LbfgsHistory kept;
    minimizeLbfgs(n, first.data(), objective(1.0, n), o, &kept);
    REQUIRE(kept.stored == o.history);
    std::vector<double> fresh = first, carried = first;
    const LbfgsResult a = minimizeLbfgs(n, fresh.data(), objective(1.01, n), o);
    const LbfgsResult b = minimizeLbfgs(n, carried.data(), objective(1.01, n), o, &kept);
    CAPTURE(a.value, b.value);
    CHECK(b.value < a.value);
    // Pairs for 49 unknowns: dropped, the run is a fresh start's to the bit.
    LbfgsHistory other;
    std::vector<double> x49(n - 1, 0.0);
    minimizeLbfgs(n - 1, x49.data(), objective(1.0, n - 1), o, &other);
    std::vector<double> again = first;
    const LbfgsResult c = minimizeLbfgs(n, again.data(), objective(1.01, n), o, &other);
    CHECK(c.value == a.value);
    CHECK(again == fresh);
  }
}
