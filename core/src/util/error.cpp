#include "trueseams/util/error.h"

namespace trueseams {

ContractError::ContractError(const char* file, int line, const std::string& message)
    : std::logic_error(std::string(file) + ":" + std::to_string(line) + ": " + message) {}

InputError::InputError(std::string file, std::string where, const std::string& message)
    : std::runtime_error(formatLocated(file, where, message)),
      file_(std::move(file)),
      where_(std::move(where)),
      message_(message) {}

std::string formatLocated(const std::string& file, const std::string& where,
                          const std::string& message) {
  std::string out;
  if (!file.empty()) out += file + ": ";
  if (!where.empty()) out += where + ": ";
  out += message;
  return out;
}

}  // namespace trueseams
