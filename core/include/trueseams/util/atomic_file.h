#pragma once
// Outputs are written to a temporary file beside the target and renamed into place only
// when complete, so a failure never leaves a half-written file (or destroys the old one).
#include <cstddef>
#include <cstdio>
#include <sstream>
#include <string>

#include "trueseams/util/status.h"

namespace trueseams {

/// Writes `content` to `path` atomically (temp file in the same folder + rename).
/// On failure `path` is untouched and the Status names the file.
Status writeFileAtomic(const std::string& path, const std::string& content);

/// Writes a file piece by piece, atomically: the pieces go to a temporary file beside
/// `path`, renamed into place by commit(). A large output (a garment's fabric.obj is over
/// 100 MB) is formatted into a small buffer and written as it fills, never held whole.
/// Destroyed uncommitted, it removes the temporary file; `path` is untouched on failure.
class AtomicFileWriter {
 public:
  /// Buffered bytes past which flushIfFull() writes them out.
  static constexpr std::size_t kFlushBytes = std::size_t(1) << 20;

  explicit AtomicFileWriter(std::string path);
  ~AtomicFileWriter();
  AtomicFileWriter(const AtomicFileWriter&) = delete;
  AtomicFileWriter& operator=(const AtomicFileWriter&) = delete;

  /// Append output here, then call flushIfFull().
  std::string& buffer() { return buffer_; }
  /// Writes the buffer out once it holds kFlushBytes or more.
  void flushIfFull() {
    if (buffer_.size() >= kFlushBytes) flush();
  }
  /// Appends `n` bytes at `data` (written at once when large).
  void append(const char* data, std::size_t n);
  /// Writes what is left, syncs and renames into place. The first failure of any write
  /// (naming the file) is returned; then nothing is left behind. Call once.
  Status commit();
  const std::string& path() const { return path_; }

 private:
  void flush();
  void put(const char* data, std::size_t n);  // to the file, unless a write failed before
  std::string path_, tmp_;
  std::string buffer_;
  std::FILE* file_ = nullptr;
  Status status_;
  bool done_ = false;
};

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
