#include "trueseams/util/atomic_file.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <random>
#include <sys/stat.h>
#include <unistd.h>

namespace trueseams {

Status writeFileAtomic(const std::string& path, const std::string& content) {
  std::random_device rd;
  const std::string tmp = path + ".tmp" + std::to_string(::getpid()) + "_" + std::to_string(rd());
  FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f)
    return Status::failure(ExitCode::WriteFailed,
                           formatLocated(path, "", std::string("cannot write: ") + std::strerror(errno)));
  const size_t n = content.empty() ? 0 : std::fwrite(content.data(), 1, content.size(), f);
  const bool flushed = std::fflush(f) == 0 && ::fsync(::fileno(f)) == 0;
  const bool closed = std::fclose(f) == 0;
  if (n != content.size() || !flushed || !closed) {
    const std::string why = std::strerror(errno);
    std::remove(tmp.c_str());
    return Status::failure(ExitCode::WriteFailed, formatLocated(path, "", "write failed: " + why));
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    std::remove(tmp.c_str());
    return Status::failure(ExitCode::WriteFailed, formatLocated(path, "", "cannot rename into place: " + why));
  }
  return Status::success();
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
