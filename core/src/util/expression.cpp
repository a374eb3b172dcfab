#include "trueseams/util/expression.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

namespace trueseams {

/// Recursive descent over the grammar in the header; throws std::invalid_argument with
/// the message, caught in Expression::parse.
class ExpressionParser {
 public:
  ExpressionParser(const std::string& text, const std::vector<std::string>& vars, Expression& e)
      : s_(text), vars_(vars), e_(e) {}

  int parseAll() {
    const int root = expr();
    skip();
    if (pos_ < s_.size()) fail("unexpected '" + std::string(1, s_[pos_]) + "'");
    return root;
  }

 private:
  using Op = Expression::Op;
  const std::string& s_;
  const std::vector<std::string>& vars_;
  Expression& e_;
  size_t pos_ = 0;
  int depth_ = 0;

  [[noreturn]] void fail(const std::string& what) const {
    throw std::invalid_argument(what + " at character " + std::to_string(pos_ + 1));
  }
  void skip() {
    while (pos_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[pos_]))) ++pos_;
  }
  bool accept(char c) {
    skip();
    if (pos_ < s_.size() && s_[pos_] == c) {
      ++pos_;
      return true;
    }
    return false;
  }
  int node(Op op, std::vector<int> args = {}, double value = 0, int variable = -1) {
    Expression::Node n;
    n.op = op;
    n.value = value;
    n.variable = variable;
    n.first = static_cast<int>(e_.args_.size());
    n.count = static_cast<int>(args.size());
    e_.args_.insert(e_.args_.end(), args.begin(), args.end());
    e_.nodes_.push_back(n);
    return static_cast<int>(e_.nodes_.size()) - 1;
  }
  int expr() {
    if (++depth_ > 200) fail("expression nested too deeply");
    int left = term();
    for (;;) {
      if (accept('+')) left = node(Op::Add, {left, term()});
      else if (accept('-')) left = node(Op::Subtract, {left, term()});
      else break;
    }
    --depth_;
    return left;
  }
  int term() {
    int left = power();
    for (;;) {
      if (accept('*')) left = node(Op::Multiply, {left, power()});
      else if (accept('/')) left = node(Op::Divide, {left, power()});
      else break;
    }
    return left;
  }
  int power() {
    const int base = unary();
    if (accept('^')) return node(Op::Power, {base, power()});
    return base;
  }
  int unary() {
    if (++depth_ > 200) fail("expression nested too deeply");
    int r;
    if (accept('-')) r = node(Op::Negate, {unary()});
    else if (accept('+')) r = unary();
    else r = primary();
    --depth_;
    return r;
  }
  int primary() {
    skip();
    if (pos_ >= s_.size()) fail("expected a number, a name or '('");
    const char c = s_[pos_];
    if (accept('(')) {
      const int inner = expr();
      if (!accept(')')) fail("expected ')'");
      return inner;
    }
    if (std::isdigit(static_cast<unsigned char>(c)) || c == '.') {
      const char* begin = s_.c_str() + pos_;
      char* end = nullptr;
      const double v = std::strtod(begin, &end);
      if (end == begin || !std::isfinite(v)) fail("bad number");
      pos_ += static_cast<size_t>(end - begin);
      return node(Op::Number, {}, v);
    }
    if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') {
      const size_t start = pos_;
      while (pos_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[pos_])) || s_[pos_] == '_')) ++pos_;
      const std::string name = s_.substr(start, pos_ - start);
      skip();
      if (pos_ < s_.size() && s_[pos_] == '(') return call(name);
      for (size_t k = 0; k < vars_.size(); ++k)
        if (vars_[k] == name) return node(Op::Variable, {}, 0, static_cast<int>(k));
      if (name == "pi") return node(Op::Number, {}, M_PI);
      pos_ = start;
      std::string known;
      for (const auto& v : vars_) known += (known.empty() ? "" : ", ") + v;
      fail("unknown name \"" + name + "\" (known: " + known + ", pi)");
    }
    fail("unexpected '" + std::string(1, c) + "'");
  }
  int call(const std::string& name) {
    struct Fn {
      const char* name;
      Op op;
      int minArgs, maxArgs;
    };
    static const Fn fns[] = {{"min", Op::Min, 1, 64},   {"max", Op::Max, 1, 64},   {"abs", Op::Abs, 1, 1},
                             {"sqrt", Op::Sqrt, 1, 1},  {"sin", Op::Sin, 1, 1},    {"cos", Op::Cos, 1, 1},
                             {"tan", Op::Tan, 1, 1},    {"asin", Op::Asin, 1, 1},  {"acos", Op::Acos, 1, 1},
                             {"atan", Op::Atan, 1, 1},  {"atan2", Op::Atan2, 2, 2}, {"deg", Op::Deg, 1, 1},
                             {"rad", Op::Rad, 1, 1},    {"clamp", Op::Clamp, 3, 3}, {"sign", Op::Sign, 1, 1}};
    const Fn* fn = nullptr;
    for (const auto& f : fns)
      if (name == f.name) fn = &f;
    if (!fn) fail("unknown function \"" + name + "\"");
    accept('(');
    std::vector<int> args;
    if (!accept(')')) {
      do args.push_back(expr());
      while (accept(','));
      if (!accept(')')) fail("expected ',' or ')'");
    }
    if (static_cast<int>(args.size()) < fn->minArgs || static_cast<int>(args.size()) > fn->maxArgs)
      fail(name + "() takes " + std::to_string(fn->minArgs) +
           (fn->maxArgs != fn->minArgs ? " or more" : "") + " argument(s)");
    return node(fn->op, args);
  }
};

Expression::Expression() {
  nodes_.push_back(Node{});
  text_ = "0";
}

Expression Expression::constant(double value) {
  Expression e;
  e.nodes_[0].value = value;
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", value);
  e.text_ = buf;
  return e;
}

bool Expression::parse(const std::string& text, const std::vector<std::string>& variables, Expression& out,
                       std::string& error) {
  Expression e;
  e.nodes_.clear();
  try {
    ExpressionParser p(text, variables, e);
    e.root_ = p.parseAll();
  } catch (const std::invalid_argument& ex) {
    error = ex.what();
    return false;
  }
  e.text_ = text;
  out = std::move(e);
  return true;
}

bool Expression::uses(int index) const {
  for (const auto& n : nodes_)
    if (n.op == Op::Variable && n.variable == index) return true;
  return false;
}

double Expression::evaluate(const double* values) const { return eval(root_, values); }

double Expression::eval(int i, const double* v) const {
  const Node& n = nodes_[i];
  auto arg = [&](int k) { return eval(args_[n.first + k], v); };
  switch (n.op) {
    case Op::Number: return n.value;
    case Op::Variable: return v[n.variable];
    case Op::Negate: return -arg(0);
    case Op::Add: return arg(0) + arg(1);
    case Op::Subtract: return arg(0) - arg(1);
    case Op::Multiply: return arg(0) * arg(1);
    case Op::Divide: return arg(0) / arg(1);
    case Op::Power: return std::pow(arg(0), arg(1));
    case Op::Min: {
      double r = arg(0);
      for (int k = 1; k < n.count; ++k) r = std::min(r, arg(k));
      return r;
    }
    case Op::Max: {
      double r = arg(0);
      for (int k = 1; k < n.count; ++k) r = std::max(r, arg(k));
      return r;
    }
    case Op::Abs: return std::abs(arg(0));
    case Op::Sqrt: return std::sqrt(arg(0));
    case Op::Sin: return std::sin(arg(0));
    case Op::Cos: return std::cos(arg(0));
    case Op::Tan: return std::tan(arg(0));
    case Op::Asin: return std::asin(arg(0));
    case Op::Acos: return std::acos(arg(0));
    case Op::Atan: return std::atan(arg(0));
    case Op::Atan2: return std::atan2(arg(0), arg(1));
    case Op::Deg: return arg(0) * (180.0 / M_PI);
    case Op::Rad: return arg(0) * (M_PI / 180.0);
    case Op::Clamp: return std::clamp(arg(0), arg(1), std::max(arg(1), arg(2)));
    case Op::Sign: {
      const double x = arg(0);
      return x > 0 ? 1.0 : x < 0 ? -1.0 : 0.0;
    }
  }
  return 0;
}

}  // namespace trueseams
