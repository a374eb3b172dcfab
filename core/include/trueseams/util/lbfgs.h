#pragma once
// Limited-memory BFGS for smooth unconstrained minimisation over a few hundred thousand
// unknowns (the normal field's augmented Lagrangian subproblems, §7.1).
//
// Why not nlopt's NLOPT_LD_LBFGS: its Lukšan implementation carries box-constraint
// bookkeeping through every vector operation (index-masked dot products and copies), which
// made the vector algebra about 2.5 times the cost of the objective itself on the
// sweatshirt's normal field (perf: luksan_mxudot, luksan_mxudir, luksan_mxvcop). Here the
// algebra is plain contiguous loops: the two-loop recursion (Nocedal & Wright, Alg. 7.4)
// with the initial scaling γ = sᵀy / yᵀy, and a weak Wolfe line search by bracketing and
// bisection (Lewis & Overton), which needs no second derivative and tolerates the C¹
// (not C²) max(0, ·)² terms of an augmented Lagrangian.
#include <functional>
#include <vector>

namespace trueseams {

struct LbfgsOptions {
  int history = 5;             ///< stored correction pairs (>= 1)
  int maxEvaluations = 100;    ///< objective + gradient evaluations, line search included (>= 1)
  double ftolRel = 1e-12;      ///< stop when an iteration lowers f by at most ftolRel·|f| (>= 0)
  double xtolRel = 1e-10;      ///< stop when a step is at most xtolRel·‖x‖ long (>= 0)
  double armijo = 1e-4;        ///< sufficient decrease constant c₁, in (0, c₂)
  double curvature = 0.9;      ///< weak Wolfe curvature constant c₂, in (c₁, 1)
};

struct LbfgsResult {
  enum class Stop {
    MaxEvaluations,     ///< the evaluation budget ran out (x: the best point accepted)
    FunctionTolerance,  ///< ftolRel met
    StepTolerance,      ///< xtolRel met
    ZeroGradient,       ///< the gradient vanished exactly
    LineSearchFailed    ///< no step met the Wolfe conditions (rounding): x is the last accepted point
  };
  double value = 0;     ///< f at the returned x
  int evaluations = 0;  ///< objective + gradient evaluations
  int iterations = 0;   ///< accepted steps
  Stop stop = Stop::MaxEvaluations;
};

/// Correction pairs kept from one minimisation for the next of a similar objective (an
/// augmented Lagrangian's next outer iteration, its multipliers moved): the next starts
/// with their curvature instead of a steepest-descent step. Plain data; empty = none.
struct LbfgsHistory {
  int n = 0;                           ///< unknowns the pairs were made for
  std::vector<std::vector<double>> s, y;  ///< history slots, n values each
  std::vector<double> rho;             ///< 1 / sᵀy per slot
  int stored = 0, newest = -1;         ///< pairs held; the newest's slot (circular)
  double gamma = 0;                    ///< H0 = γ I, from the newest pair
  void clear() { *this = LbfgsHistory(); }
};

/// Minimises f from x (n values, overwritten with the result; never worse than the start).
/// `f(x, grad)` returns f(x) and writes ∇f(x) into grad (n values; never null here).
/// Preconditions: n >= 1; f finite at the start; options as documented.
/// `history` (optional): pairs to start from, if made for n unknowns with as many slots as
/// options.history; on return, this run's pairs.
LbfgsResult minimizeLbfgs(int n, double* x, const std::function<double(const double* x, double* grad)>& f,
                          const LbfgsOptions& options = {}, LbfgsHistory* history = nullptr);

}  // namespace trueseams
