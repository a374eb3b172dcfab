#pragma once
// Arithmetic expressions of the declarative seam tables (DESIGN.md §5): the lengths,
// radii and angles of a seam profile are written as text such as "-(R + upA + c/2)" and
// evaluated for the plate thicknesses of every profile (§5.1, §5.2). Parsed once when a
// table is loaded; evaluation is a walk over a flat node array with the variables given
// as an array of values, so it costs a few nanoseconds per operator.
//
// Grammar:  expr := term (('+' | '-') term)* ;  term := power (('*' | '/') power)* ;
//           power := unary ('^' power)? ;  unary := '-' unary | '+' unary | primary ;
//           primary := number | name | name '(' expr (',' expr)* ')' | '(' expr ')'.
// Names are the variables the caller declares, or the constant `pi`. Functions: min, max
// (one or more arguments), abs, sqrt, sin, cos, tan, asin, acos, atan, atan2, deg (radians
// to degrees), rad (degrees to radians), clamp(x, lo, hi), sign (-1, 0 or 1). Trigonometric functions take
// and return radians.
#include <string>
#include <vector>

namespace trueseams {

class Expression {
 public:
  /// A constant 0.
  Expression();

  /// Parses `text`. Identifiers must be `pi` or one of `variables` (variable k is read from
  /// values[k] by evaluate). Returns false and sets `error` (one line: what was expected,
  /// and at which character) on a syntax error or an unknown name; `out` is then untouched.
  static bool parse(const std::string& text, const std::vector<std::string>& variables, Expression& out,
                    std::string& error);

  /// A constant expression.
  static Expression constant(double value);

  /// The value for variables `values` (at least as many as were declared at parse time).
  /// May be NaN or infinite (sqrt of a negative number, division by zero): callers check.
  double evaluate(const double* values) const;

  /// The text it was parsed from (for messages), or the constant's decimal form.
  const std::string& text() const { return text_; }

  /// True when the expression reads variable `index`.
  bool uses(int index) const;

 private:
  enum class Op : unsigned char {
    Number, Variable, Negate, Add, Subtract, Multiply, Divide, Power,
    Min, Max, Abs, Sqrt, Sin, Cos, Tan, Asin, Acos, Atan, Atan2, Deg, Rad, Clamp, Sign
  };
  struct Node {
    Op op = Op::Number;
    double value = 0;   ///< Number: the constant
    int variable = -1;  ///< Variable: index into values
    int first = -1;     ///< first argument's node index (arguments are consecutive in `args_`)
    int count = 0;      ///< number of arguments
  };
  double eval(int node, const double* values) const;

  std::vector<Node> nodes_;
  std::vector<int> args_;  ///< argument node indices, by Node::first / count
  int root_ = 0;
  std::string text_;
  friend class ExpressionParser;
};

}  // namespace trueseams
