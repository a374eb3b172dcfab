#include "trueseams/util/content_hash.h"

#include <cstring>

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

uint64_t checksum64(std::string_view bytes) {
  constexpr uint64_t kPrime = 1099511628211ull;
  uint64_t h[4] = {14695981039346656037ull, 14695981039346656037ull ^ 1, 14695981039346656037ull ^ 2,
                   14695981039346656037ull ^ 3};
  const char* p = bytes.data();
  const size_t n = bytes.size();
  size_t i = 0;
  for (; i + 32 <= n; i += 32)
    for (int k = 0; k < 4; ++k) {
      uint64_t w;
      std::memcpy(&w, p + i + 8 * k, 8);
      h[k] = (h[k] ^ w) * kPrime;
    }
  uint64_t r = h[0];
  for (int k = 1; k < 4; ++k) r = (r ^ h[k]) * kPrime;
  for (; i < n; ++i) r = (r ^ static_cast<unsigned char>(p[i])) * kPrime;
  r = (r ^ static_cast<uint64_t>(n)) * kPrime;
  // Spread the high bits down (the multiplies only carry upwards).
  r ^= r >> 33;
  r *= 0xff51afd7ed558ccdull;
  r ^= r >> 33;
  return r;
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
