#include "trueseams/util/content_hash.h"

#include "trueseams/util/atomic_file.h"

namespace trueseams {

uint64_t fnv1a64(std::string_view bytes) {
  uint64_t h = 14695981039346656037ull;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

std::string hex64(uint64_t value) {
  static const char* digits = "0123456789abcdef";
  std::string s(16, '0');
  for (int i = 15; i >= 0; --i, value >>= 4) s[i] = digits[value & 15];
  return s;
}

Status hashFile(const std::string& path, std::string& out) {
  std::string bytes;
  Status st = readFileToString(path, bytes);
  if (!st.ok()) return st;
  out = "fnv1a64:" + hex64(fnv1a64(bytes));
  return Status::success();
}

}  // namespace trueseams
