#include "trueseams/util/atomic_file.h"

#include "trueseams/util/error.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <random>
#include <sys/stat.h>
#include <unistd.h>

namespace trueseams {

AtomicFileWriter::AtomicFileWriter(std::string path) : path_(std::move(path)) {
  std::random_device rd;
  tmp_ = path_ + ".tmp" + std::to_string(::getpid()) + "_" + std::to_string(rd());
  file_ = std::fopen(tmp_.c_str(), "wb");
  if (!file_)
    status_ = Status::failure(ExitCode::WriteFailed,
                              formatLocated(path_, "", std::string("cannot write: ") + std::strerror(errno)));
}

AtomicFileWriter::~AtomicFileWriter() {
  if (done_ || !file_) return;
  std::fclose(file_);
  std::remove(tmp_.c_str());
}

void AtomicFileWriter::put(const char* data, std::size_t n) {
  if (!status_.ok() || n == 0) return;
  if (std::fwrite(data, 1, n, file_) != n)
    status_ = Status::failure(ExitCode::WriteFailed, formatLocated(path_, "", std::string("write failed: ") + std::strerror(errno)));
}

void AtomicFileWriter::flush() {
  put(buffer_.data(), buffer_.size());
  buffer_.clear();
}

void AtomicFileWriter::append(const char* data, std::size_t n) {
  if (buffer_.size() + n < kFlushBytes) {
    buffer_.append(data, n);
    return;
  }
  flush();
  put(data, n);
}

Status AtomicFileWriter::commit() {
  TRUESEAMS_ASSERT(!done_, "AtomicFileWriter committed twice");
  done_ = true;
  if (!file_) return status_;
  flush();
  bool ok = status_.ok();
  const bool flushed = ok && std::fflush(file_) == 0 && ::fsync(::fileno(file_)) == 0;
  const std::string why = std::strerror(errno);
  const bool closed = std::fclose(file_) == 0;
  file_ = nullptr;
  if (ok && (!flushed || !closed))
    status_ = Status::failure(ExitCode::WriteFailed, formatLocated(path_, "", "write failed: " + why));
  if (status_.ok() && std::rename(tmp_.c_str(), path_.c_str()) != 0)
    status_ = Status::failure(ExitCode::WriteFailed,
                              formatLocated(path_, "", std::string("cannot rename into place: ") + std::strerror(errno)));
  if (!status_.ok()) std::remove(tmp_.c_str());
  return status_;
}

Status writeFileAtomic(const std::string& path, const std::string& content) {
  AtomicFileWriter w(path);
  w.append(content.data(), content.size());
  return w.commit();
}

Status readFileToString(const std::string& path, std::string& out) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0)
    return Status::failure(ExitCode::BadInput, formatLocated(path, "", std::string("cannot open: ") + std::strerror(errno)));
  if (S_ISDIR(st.st_mode))
    return Status::failure(ExitCode::BadInput, formatLocated(path, "", "is a directory, expected a file"));
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::failure(ExitCode::BadInput, formatLocated(path, "", "cannot open for reading"));
  std::string data;
  data.resize(static_cast<size_t>(st.st_size));
  if (st.st_size > 0) in.read(&data[0], st.st_size);
  if (st.st_size > 0 && in.gcount() != st.st_size)
    return Status::failure(ExitCode::BadInput, formatLocated(path, "", "read error"));
  out.swap(data);
  return Status::success();
}

}  // namespace trueseams
