#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "apps/cli_runner.h"
#include "trueseams/util/content_hash.h"

using namespace trueseams;

TEST_CASE("FNV-1a 64 matches its published test vectors, hashFile reads the bytes", "[batch]") {
  CHECK(fnv1a64("") == 0xcbf29ce484222325ull);
  CHECK(fnv1a64("a") == 0xaf63dc4c8601ec8cull);
  CHECK(fnv1a64("foobar") == 0x85944171f73967e8ull);
  CHECK(hex64(0x00ab) == "00000000000000ab");
  const std::string dir = test::tempFolder("hash");
  test::writeText(dir + "/f", "foobar");
  std::string h;
  REQUIRE(hashFile(dir + "/f", h).ok());
  CHECK(h == "fnv1a64:85944171f73967e8");
  std::string untouched = "x";
  const Status st = hashFile(dir + "/none", untouched);
  CHECK(st.code == ExitCode::BadInput);
  CHECK(st.message.find(dir + "/none") != std::string::npos);
  CHECK(untouched == "x");
}

TEST_CASE("checksum64 changes with any one byte, wherever it is, and with the length", "[batch][cache]") {
  std::string bytes(1 << 20, '\0');
  for (size_t i = 0; i < bytes.size(); ++i) bytes[i] = static_cast<char>((i * 2654435761u) >> 13);
  const uint64_t base = checksum64(bytes);
  CHECK(checksum64(bytes) == base);  // deterministic
  // Every byte of the first and last 100 (the tail past the last whole 32-byte block
  // included), and a stride through the middle, each flipped in one bit and in all.
  std::vector<size_t> at;
  for (size_t i = 0; i < 100; ++i) at.push_back(i), at.push_back(bytes.size() - 1 - i);
  for (size_t i = 100; i < bytes.size() - 100; i += 4099) at.push_back(i);
  int same = 0;
  for (size_t i : at)
    for (unsigned char mask : {0x01, 0x80, 0xff}) {
      bytes[i] = static_cast<char>(bytes[i] ^ mask);
      same += checksum64(bytes) == base;
      bytes[i] = static_cast<char>(bytes[i] ^ mask);
    }
  CHECK(same == 0);
  // Lengths not a multiple of 32, and zero padding.
  const std::string odd = bytes.substr(0, 1000003);
  CHECK(checksum64(odd) != checksum64(odd + std::string(1, '\0')));
  CHECK(checksum64("") != checksum64(std::string(1, '\0')));
  CHECK(checksum64(std::string(32, '\0')) != checksum64(std::string(64, '\0')));
}
