#pragma once
// Two kinds of failure, kept apart on purpose:
//  - ContractError: a broken internal precondition (a bug). Thrown with file and line.
//  - InputError: bad user input (a malformed file, a plan naming a missing piece).
//    Thrown only inside readers and parsers, and turned into a result with a message
//    at the public API boundary, so callers never see it escape.
#include <stdexcept>
#include <string>

namespace trueseams {

/// Process exit codes shared by every TrueSeams command line tool.
enum class ExitCode : int {
  Ok = 0,           ///< success, nothing found
  Findings = 1,     ///< the tool ran and found problems (e.g. self-intersections)
  BadInput = 2,     ///< an input file or argument is malformed; nothing was written
  WriteFailed = 3,  ///< an output could not be written; no partial file is left
  Internal = 4,     ///< a broken internal contract (a bug in TrueSeams)
  NotConverged = 5  ///< an optimiser did not reach its tolerance
};

/// A broken internal contract. `what()` reads "file:line: message".
class ContractError : public std::logic_error {
 public:
  ContractError(const char* file, int line, const std::string& message);
};

/// Bad input, located. `where` is a line ("line 12"), a JSON path ("/operations/3/type"),
/// or empty when the whole file is at fault.
class InputError : public std::runtime_error {
 public:
  InputError(std::string file, std::string where, const std::string& message);
  const std::string& file() const { return file_; }
  const std::string& where() const { return where_; }
  const std::string& message() const { return message_; }

 private:
  std::string file_, where_, message_;
};

/// "file: where: message" (parts that are empty are left out), the one-line form every
/// error takes on the command line.
std::string formatLocated(const std::string& file, const std::string& where,
                          const std::string& message);

}  // namespace trueseams

/// Checks an internal precondition; throws ContractError naming this file and line.
#define TRUESEAMS_ASSERT(cond, msg)                                          \
  do {                                                                       \
    if (!(cond)) throw ::trueseams::ContractError(__FILE__, __LINE__, (msg)); \
  } while (0)
