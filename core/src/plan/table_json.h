#pragma once
// Private to the table readers (seam profiles, stitch patterns): the JSON fields every
// declarative table shares, each failure an InputError naming the file and JSON path.
#include <cmath>
#include <initializer_list>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "trueseams/util/error.h"
#include "trueseams/util/expression.h"

namespace trueseams {

/// An expression field: a finite number or a string over `variables`.
inline Expression tableExpression(const nlohmann::ordered_json& j, const std::vector<std::string>& variables,
                                  const std::string& file, const std::string& path) {
  if (j.is_number()) {
    const double v = j.get<double>();
    if (!std::isfinite(v)) throw InputError(file, path, "expected a finite number");
    return Expression::constant(v);
  }
  if (!j.is_string()) throw InputError(file, path, "expected an expression (a string or a number)");
  const std::string text = j.get<std::string>();
  Expression e;
  std::string error;
  if (!Expression::parse(text, variables, e, error)) throw InputError(file, path, "\"" + text + "\": " + error);
  return e;
}

/// `j` is an object with no keys but `keys`.
inline void checkTableKeys(const nlohmann::ordered_json& j, const std::string& file, const std::string& path,
                           std::initializer_list<const char*> keys) {
  if (!j.is_object()) throw InputError(file, path, "expected an object");
  for (auto it = j.begin(); it != j.end(); ++it) {
    bool known = false;
    for (const char* k : keys) known = known || it.key() == k;
    if (!known) {
      std::string list;
      for (const char* k : keys) list += (list.empty() ? "" : ", ") + std::string(k);
      throw InputError(file, path + "/" + it.key(), "unknown key (expected one of: " + list + ")");
    }
  }
}

}  // namespace trueseams
