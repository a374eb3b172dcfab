#pragma once
#include <string>
#include <vector>

#include "trueseams/util/error.h"

namespace trueseams {

/// Outcome of an operation that can fail on expected grounds (bad input, no convergence).
/// Results of TrueSeams functions carry one of these; on failure the function's other
/// outputs are left as they were before the call.
struct Status {
  ExitCode code = ExitCode::Ok;  ///< Ok on success; the exit code a CLI should use otherwise
  std::string message;           ///< one line, "file: where: what was expected"; empty on success

  bool ok() const { return code == ExitCode::Ok; }
  static Status success() { return {}; }
  static Status failure(ExitCode code, std::string message) { return {code, std::move(message)}; }
  static Status fromInputError(const InputError& e) { return {ExitCode::BadInput, e.what()}; }
};

}  // namespace trueseams
