#pragma once
// Outputs are written to a temporary file beside the target and renamed into place only
// when complete, so a failure never leaves a half-written file (or destroys the old one).
#include <sstream>
#include <string>

#include "trueseams/util/status.h"

namespace trueseams {

/// Writes `content` to `path` atomically (temp file in the same folder + rename).
/// On failure `path` is untouched and the Status names the file.
Status writeFileAtomic(const std::string& path, const std::string& content);

/// Collects output in memory; commit() writes it atomically. Destroying an uncommitted
/// AtomicOutput writes nothing.
class AtomicOutput {
 public:
  explicit AtomicOutput(std::string path) : path_(std::move(path)) {}
  std::ostream& stream() { return buffer_; }
  Status commit() { return writeFileAtomic(path_, buffer_.str()); }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::ostringstream buffer_;
};

/// Reads a whole file. On failure returns BadInput naming the file.
Status readFileToString(const std::string& path, std::string& out);

}  // namespace trueseams
